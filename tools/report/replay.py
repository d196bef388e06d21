"""The animated replay of a run (figures/replay.gif, and replay.mp4 when ffmpeg is present).

Drawn from the run's logs only:
  trajectories.csv  every vehicle as an oriented triangle at its true position and heading, with
                    a disc of radius R_min / 2 (two discs overlap exactly when the pair is closer
                    than R_min; such pairs are drawn red, joined by a red line)
  plans.csv         each vehicle's own planned trajectory (every 10th step is logged; the newest
                    one at or before the frame's time is drawn, faint)
  neighbour_plans.csv  what each vehicle took its neighbours' plans to be at the same logged
                    steps (decoded, resampled to its own horizon, as its controller used them):
                    dotted, in the receiving vehicle's colour, the newest at or before the frame
  packets.csv       the links that delivered: a grey line from sender to receiver for every
                    packet accepted since the previous frame

Frames: at most MAX_FRAMES, evenly spaced in simulated time (one per step when the run is
short), at FPS frames per second, FRAME_PX pixels square, so an 80 s run of 50 agents stays a few
megabytes. report_data/replay_frames.csv lists per frame the time and the pairs drawn inside
R_min: the data each frame was drawn from, for tests and for finding a moment in the film.
"""
import csv
import math
import os
import shutil

import numpy as np

MAX_FRAMES = 200
FPS = 10
FRAME_PX = 480
DPI = 80


def _positions_at(tracks, agents, t):
    """(x, y, theta) per agent at the logged time nearest t (logs are per step)."""
    out = {}
    for a in agents:
        d = tracks[a]
        if len(d["t_s"]) == 0:
            continue
        k = int(np.argmin(np.abs(d["t_s"] - t)))
        out[a] = (d["x_m"][k], d["y_m"][k], d["theta_rad"][k])
    return out


def _pairs_inside(where, radius):
    ids = sorted(where)
    pairs = []
    for i, a in enumerate(ids):
        for b in ids[i + 1:]:
            if math.hypot(where[a][0] - where[b][0], where[a][1] - where[b][1]) < radius:
                pairs.append((a, b))
    return pairs


def frame_times(times, sample_time_s):
    """Every logged step time when there are few, else MAX_FRAMES evenly spaced ones."""
    steps = np.unique(times)
    if len(steps) <= MAX_FRAMES:
        return steps
    stride = int(math.ceil(len(steps) / MAX_FRAMES))
    return steps[::stride]


def write_replay(run, info, traj, plans, packets, figures, with_mp4=True, beliefs=None):
    import matplotlib.pyplot as plt
    from matplotlib import animation
    from matplotlib.patches import Circle, Polygon

    agents = [a["id"] for a in info["agents"]]
    radius = float(info["safety_radius_m"])
    tracks = {}
    for a in agents:
        mask = traj["agent"] == a
        tracks[a] = {name: traj[name][mask] for name in ("t_s", "x_m", "y_m", "theta_rad")}
    times = frame_times(traj["t_s"], info["sample_time_s"])
    margin = radius + 2.0
    x_lim = (np.nanmin(traj["x_m"]) - margin, np.nanmax(traj["x_m"]) + margin)
    y_lim = (np.nanmin(traj["y_m"]) - margin, np.nanmax(traj["y_m"]) + margin)
    span = max(x_lim[1] - x_lim[0], y_lim[1] - y_lim[0])
    size = min(span / 35.0, 0.8 * radius)  # the triangle's length
    # Red marks pairs inside R_min, so no vehicle is drawn red.
    palette = [c for k, c in enumerate(plt.get_cmap("tab10").colors) if k != 3]
    colours = {a: palette[k % len(palette)] for k, a in enumerate(agents)}

    plans_by_agent = {}
    if plans is not None and len(plans.get("stamp_s", [])):
        for a in agents:
            mask = plans["agent"] == a
            stamps = plans["stamp_s"][mask]
            plans_by_agent[a] = (stamps, plans["x_m"][mask], plans["y_m"][mask])
    # beliefs_by_agent[a]: (stamps, neighbours, x, y) of what a believed.
    beliefs_by_agent = {}
    if beliefs is not None and len(beliefs.get("stamp_s", [])):
        for a in agents:
            mask = beliefs["agent"] == a
            beliefs_by_agent[a] = (beliefs["stamp_s"][mask], beliefs["neighbour"][mask],
                                   beliefs["x_m"][mask], beliefs["y_m"][mask])
    accepted = None
    if packets is not None and len(packets.get("t_s", [])):
        mask = packets["event"] == "accepted"
        accepted = (packets["t_s"][mask], packets["agent"][mask], packets["sender"][mask])

    fig = plt.figure(figsize=(FRAME_PX / DPI, FRAME_PX / DPI), dpi=DPI)
    ax = fig.add_axes([0.1, 0.08, 0.86, 0.84])
    rows = []

    def draw(frame):
        ax.clear()
        t = times[frame]
        previous = times[frame - 1] if frame > 0 else -math.inf
        ax.set_xlim(*x_lim)
        ax.set_ylim(*y_lim)
        ax.set_aspect("equal", adjustable="box")
        ax.grid(alpha=0.25)
        ax.tick_params(labelsize=7)
        where = _positions_at(tracks, agents, t)
        inside = _pairs_inside(where, radius)
        rows.append((frame, t, ";".join(f"{a}-{b}" for a, b in inside)))
        red = {a for pair in inside for a in pair}
        if accepted is not None:
            pick = (accepted[0] > previous) & (accepted[0] <= t + 1e-9)
            for receiver, sender in set(zip(accepted[1][pick], accepted[2][pick])):
                if receiver in where and sender in where:
                    ax.plot([where[sender][0], where[receiver][0]],
                            [where[sender][1], where[receiver][1]], color="0.6", lw=0.5,
                            alpha=0.7, zorder=1)
        for a, (stamps, xs, ys) in plans_by_agent.items():
            done = np.unique(stamps[stamps <= t + 1e-9])
            if len(done) == 0:
                continue
            mask = stamps == done[-1]
            ax.plot(xs[mask], ys[mask], color=colours[a], lw=0.8, alpha=0.35, zorder=2)
        for a, (stamps, neighbours, xs, ys) in beliefs_by_agent.items():
            done = np.unique(stamps[stamps <= t + 1e-9])
            if len(done) == 0:
                continue
            newest = stamps == done[-1]
            for j in np.unique(neighbours[newest]):
                mask = newest & (neighbours == j)
                ax.plot(xs[mask], ys[mask], color=colours[a], lw=0.7, ls=":", alpha=0.45,
                        zorder=2)
        for a, b in inside:
            ax.plot([where[a][0], where[b][0]], [where[a][1], where[b][1]], color="red", lw=1.8,
                    zorder=5)
        for a, (x, y, theta) in where.items():
            colour = "red" if a in red else colours[a]
            ax.add_patch(Circle((x, y), radius / 2.0, fill=False, lw=1.4 if a in red else 0.6,
                                edgecolor=colour, alpha=0.9, zorder=3))
            c, s = math.cos(theta), math.sin(theta)
            tip = (x + size * c, y + size * s)
            left = (x - 0.5 * size * c - 0.4 * size * s, y - 0.5 * size * s + 0.4 * size * c)
            right = (x - 0.5 * size * c + 0.4 * size * s, y - 0.5 * size * s - 0.4 * size * c)
            ax.add_patch(Polygon([tip, left, right], closed=True, color=colours[a], zorder=4))
            if len(agents) <= 20:
                ax.text(x, y + 0.6 * radius, str(a), fontsize=6, ha="center", zorder=6)
        status = f"{len(inside)} pair(s) inside R_min" if inside else "no pair inside R_min"
        ax.set_title(f"{info['scenario']}   t = {t:5.1f} s   ({status})", fontsize=8,
                     color="red" if inside else "black")
        ax.text(0.01, 0.01, "discs R_min/2 (overlap: inside R_min)   faint: own plan   "
                "dotted: neighbours' plans as received   grey: packet delivered",
                transform=ax.transAxes, fontsize=5.5, color="0.3")
        return []

    movie = animation.FuncAnimation(fig, draw, frames=len(times), blit=False, repeat=False)
    gif = os.path.join(figures, "replay.gif")
    movie.save(gif, writer=animation.PillowWriter(fps=FPS), dpi=DPI)
    written = [gif]
    frames_csv = os.path.join(run, "report_data", "replay_frames.csv")
    with open(frames_csv, "w", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(["frame", "t_s", "pairs_inside_rmin"])
        seen = set()
        for frame, t, pairs in rows:  # the writer may draw frame 0 more than once
            if frame in seen:
                continue
            seen.add(frame)
            out.writerow([frame, f"{t:.6g}", pairs])
    if with_mp4 and shutil.which("ffmpeg"):
        rows.clear()
        mp4 = os.path.join(figures, "replay.mp4")
        movie.save(mp4, writer=animation.FFMpegWriter(fps=FPS), dpi=DPI)
        written.append(mp4)
    plt.close(fig)
    return written
