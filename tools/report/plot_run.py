#!/usr/bin/python3
"""Figures of one run directory, called by dnmpc-report (which writes report_data/ first).

    /usr/bin/python3 tools/report/plot_run.py RUN_DIR [--no-replay]

Reads RUN_DIR/{trajectories,steps,packets}.csv, RUN_DIR/report_data/{series.csv,plot_info.json,
small_gain_cycles.csv}
and RUN_DIR/metrics.json; writes RUN_DIR/figures/*.png:
  fig1_trajectories.png  paper Fig. 1: x-y paths, markers every 5 s, waypoints, topology inset
  fig2_states.png        paper Fig. 2: x, vx, y, vy, theta, omega of every agent against time
  fig3_small_gain.png    paper Fig. 3: V_i and max_j gamma_ij(V_j) per agent against time, the
                         offset c_i (the pointwise check)
  fig3_small_gain_cycles.png  one panel per cycle of a block: the composed gain against the
                         identity, Remark 1's gains and the corrected ones (the cycle check;
                         from report_data/small_gain_cycles.csv); not drawn without a cycle
  separation.png         minimum separation (with R_min) and formation error against time
  delays.png             delays of accepted packets: histogram by hop and over time
  codec_error.png        position error of the own encoded plan against time
  solve_times.png        solve times against time and their distribution
  replay.gif             the run animated (tools/report/replay.py; replay.mp4 too when ffmpeg
                         is installed), unless --no-replay
Needs Debian's python3-matplotlib and python3-numpy (the python3 on PATH may lack them).
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import FancyArrowPatch  # noqa: E402

MARKER_EVERY_S = 5.0
SNAPSHOT_EVERY_S = 10.0
DPI = 130


def read_csv(path):
    """Columns by header name: numeric columns as float arrays (empty fields NaN)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise SystemExit(f"{path}: empty file")
    header, body = rows[0], rows[1:]
    columns = {}
    for c, name in enumerate(header):
        values = [r[c] if c < len(r) else "" for r in body]
        try:
            columns[name] = np.array([float(v) if v != "" else math.nan for v in values])
        except ValueError:
            columns[name] = np.array(values, dtype=object)
    return columns


def agent_colours(ids):
    cmap = plt.get_cmap("tab10")
    return {a: cmap(k % 10) for k, a in enumerate(ids)}


def by_agent(columns, agent):
    mask = columns["agent"] == agent
    return {name: values[mask] for name, values in columns.items()}


def label(info, agent):
    role = next((a["role"] for a in info["agents"] if a["id"] == agent), "")
    return f"A{agent}" + (" (leader)" if role == "leader" else "")


def draw_topology(ax, info, colours):
    """The directed information graph: node j -> i when i receives j's plan."""
    agents = info["agents"]
    offsets = np.array([a["formation_offset_m"] for a in agents], dtype=float)
    if np.ptp(offsets[:, 0]) + np.ptp(offsets[:, 1]) < 1e-9:
        angles = np.linspace(0.0, 2.0 * math.pi, len(agents), endpoint=False) + math.pi / 2
        positions = np.column_stack([np.cos(angles), np.sin(angles)])
    else:
        # Body frame x forward drawn upwards, y (left) drawn to the left: the formation as seen
        # from behind, leader at the top.
        positions = np.column_stack([-offsets[:, 1], offsets[:, 0]])
        positions /= max(np.abs(positions).max(), 1e-9)
    where = {a["id"]: positions[k] for k, a in enumerate(agents)}
    for source, target in info["edges"]:
        p, q = where[source], where[target]
        both = [source, target] in info["edges"] and [target, source] in info["edges"]
        arrow = FancyArrowPatch(p, q, arrowstyle="-|>", mutation_scale=9, lw=0.9,
                                color="0.25", shrinkA=9, shrinkB=9,
                                connectionstyle="arc3,rad=0.18" if both else "arc3,rad=0.0")
        ax.add_patch(arrow)
    for a in agents:
        x, y = where[a["id"]]
        ax.scatter([x], [y], s=210, color=colours[a["id"]], zorder=3, edgecolors="k", lw=0.6)
        ax.text(x, y, str(a["id"]), ha="center", va="center", fontsize=7, zorder=4,
                color="white", fontweight="bold")
    ax.set_xlim(-1.35, 1.35)
    ax.set_ylim(-1.35, 1.35)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    kind = "strongly connected" if info["strongly_connected"] else "not strongly connected"
    blocks = " ".join("{" + ",".join(str(i) for i in b) + "}" for b in info["blocks"])
    ax.set_title(f"topology ({kind})\nblocks {blocks}", fontsize=6.5)


def figure_trajectories(run, info, traj, colours, out):
    fig = plt.figure(figsize=(10.5, 7.2))
    ax = fig.add_axes([0.07, 0.08, 0.66, 0.84])
    ids = [a["id"] for a in info["agents"]]
    t_all = traj["t_s"]
    marker_times = np.arange(0.0, t_all.max() + 1e-9, MARKER_EVERY_S)
    waypoints = np.array(info["mission_waypoints_m"], dtype=float).reshape(-1, 2)
    handles = []
    if len(waypoints):
        handles += ax.plot(waypoints[:, 0], waypoints[:, 1], "k--", lw=0.8, alpha=0.5,
                           label="leader's waypoints")
        ax.scatter(waypoints[:, 0], waypoints[:, 1], marker="s", s=40, facecolors="none",
                   edgecolors="k", zorder=3)
    for a in info["agents"]:
        w = np.array(a["waypoints_m"], dtype=float).reshape(-1, 2)
        if len(w):
            ax.plot(w[:, 0], w[:, 1], ":", color=colours[a["id"]], lw=0.8, alpha=0.6)
            ax.scatter(w[:, 0], w[:, 1], marker="s", s=25, facecolors="none",
                       edgecolors=colours[a["id"]])
    # Formation snapshots: the information graph's links drawn between the agents' positions
    # every SNAPSHOT_EVERY_S, so the triangle (and its distortion at the corners) is visible.
    snapshot_times = np.arange(0.0, t_all.max() + 1e-9, SNAPSHOT_EVERY_S)
    tracks = {agent: by_agent(traj, agent) for agent in ids}
    for tm in snapshot_times:
        where = {}
        for agent, d in tracks.items():
            k = int(np.argmin(np.abs(d["t_s"] - tm)))
            if abs(d["t_s"][k] - tm) < 0.51 * info["sample_time_s"]:
                where[agent] = (d["x_m"][k], d["y_m"][k])
        for source, target in info["edges"]:
            if source in where and target in where:
                (x0, y0), (x1, y1) = where[source], where[target]
                ax.plot([x0, x1], [y0, y1], color="0.55", lw=0.6, alpha=0.6, zorder=1)
    for agent in ids:
        d = tracks[agent]
        handles += ax.plot(d["x_m"], d["y_m"], color=colours[agent], lw=1.4,
                           label=label(info, agent), zorder=2)
        idx = [int(np.argmin(np.abs(d["t_s"] - tm))) for tm in marker_times]
        ax.scatter(d["x_m"][idx], d["y_m"][idx], color=colours[agent], s=14, zorder=3)
        ax.scatter(d["x_m"][:1], d["y_m"][:1], marker="o", s=40, facecolors="white",
                   edgecolors=colours[agent], zorder=4)
    handles += ax.plot([], [], color="0.55", lw=0.6,
                       label=f"links every {SNAPSHOT_EVERY_S:g} s")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.set_title(f"{info['scenario']}: trajectories (dots every {MARKER_EVERY_S:g} s, "
                 f"open circles at t = 0)")
    inset = fig.add_axes([0.755, 0.52, 0.23, 0.34])
    draw_topology(inset, info, colours)
    fig.legend(handles=handles, loc="upper left", bbox_to_anchor=(0.75, 0.46), fontsize=8,
               frameon=False)
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def figure_states(info, traj, colours, out):
    names = [("x_m", "x [m]"), ("vx_mps", "vx [m/s]"), ("y_m", "y [m]"),
             ("vy_mps", "vy [m/s]"), ("theta_rad", "theta [rad]"),
             ("omega_radps", "omega [rad/s]")]
    fig, axes = plt.subplots(3, 2, figsize=(11, 8.5), sharex=True)
    for k, (column, title) in enumerate(names):
        ax = axes[k // 2][k % 2]
        for a in info["agents"]:
            d = by_agent(traj, a["id"])
            ax.plot(d["t_s"], d[column], color=colours[a["id"]], lw=1.1,
                    label=label(info, a["id"]))
        if column == "omega_radps":
            limit = info["max_yaw_rate_radps"]
            ax.axhline(limit, color="r", lw=0.7, ls="--")
            ax.axhline(-limit, color="r", lw=0.7, ls="--")
        for corner in info["corner_times_s"]:
            if corner <= traj["t_s"].max():
                ax.axvline(corner, color="0.5", lw=0.6, ls=":")
        ax.set_ylabel(title)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    axes[0][0].legend(fontsize=7, ncol=2)
    fig.suptitle(f"{info['scenario']}: states of the agents (dotted: corners of the leader's "
                 f"path)")
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def figure_small_gain(info, series, metrics, colours, out):
    ids = [a["id"] for a in info["agents"]]
    cols = 2 if len(ids) > 1 else 1
    rows = int(math.ceil(len(ids) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(11, 2.6 * rows + 0.6), squeeze=False,
                             sharex=True)
    per_agent = {a["id"]: a for a in metrics["agents"]}
    for k, agent in enumerate(ids):
        ax = axes[k // cols][k % cols]
        d = by_agent(series, agent)
        t = d["t_s"]
        v = d["small_gain_value"]
        g = d["small_gain_max_gain"]
        ax.semilogy(t, v, color=colours[agent], lw=1.3, label=f"V_{agent} (cost J)")
        if np.isfinite(g).any():
            ax.semilogy(t, g, color="k", lw=1.0, ls="--", label="max_j gamma_ij(V_j)")
            fails = np.isfinite(g) & (v <= g)
            if fails.any():
                ax.scatter(t[fails], v[fails], color="r", s=8, zorder=3, label="violated")
        am = per_agent.get(agent, {})
        ball = am.get("small_gain_offset")
        if ball is not None and ball > 0:
            ax.axhline(ball, color="0.5", ls=":", lw=1.0, label="offset c_i")
            ax.legend(fontsize=7, loc="upper right")
        lemma = am.get("small_gain_pointwise_lemma2_fraction")
        full = am.get("small_gain_pointwise_all_fraction")
        block = next((b for b in info["blocks"] if agent in b), [agent])
        where = "{" + ",".join(str(i) for i in block) + "}"
        text = f"A{agent} in block {where}"
        if lemma is not None and full is not None:
            text += (f": pointwise, Lemma 2 holds {100 * lemma:.1f} %, "
                     f"all neighbours {100 * full:.1f} %")
        if len(block) == 1:
            text += "\n(alone in its block: Lemma 2 needs V > 0; dashed: gain from upstream)"
        ax.set_title(text, fontsize=8.5)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, loc="upper right")
    for k in range(len(ids), rows * cols):
        axes[k // cols][k % cols].axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.suptitle(f"{info['scenario']}: pointwise small-gain condition (Theorem 4, eq. "
                 f"SGC_expanded, Remark 1 gains, k = {info['small_gain_k']:g})")
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def figure_small_gain_cycles(info, curves, metrics, out):
    """One panel per cycle: composed gain of both gain sets against the identity, log-log."""
    cycles = []
    for c in curves["cycle"]:
        if c not in cycles:
            cycles.append(c)
    if not cycles:
        return
    verdicts = {}
    for key, gains in (("small_gain_cycles", "remark_1"),
                       ("small_gain_cycles_corrected", "corrected")):
        check = metrics.get(key) or {}
        for c in check.get("cycles", []):
            verdicts[(gains, "-".join(str(a) for a in c["agents"]))] = c
    cols = min(3, len(cycles))
    rows = int(math.ceil(len(cycles) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows + 0.6), squeeze=False)
    styles = {"remark_1": ("tab:blue", "Remark 1"), "corrected": ("tab:red", "corrected")}
    for k, cycle in enumerate(cycles):
        ax = axes[k // cols][k % cols]
        title = [f"cycle {cycle}"]
        for gains, (colour, name) in styles.items():
            mask = (curves["cycle"] == cycle) & (curves["gains"] == gains)
            if not mask.any():
                continue
            r = curves["r"][mask].astype(float)
            ax.loglog(r, curves["composed"][mask].astype(float), color=colour, lw=1.4,
                      label=f"{name} composition")
            v = verdicts.get((gains, cycle))
            if v is not None:
                verdict = "holds above" if v["holds"] else "fails, r*"
                offset = v["offset"]
                title.append(f"{name}: {verdict} {offset:.3g}" if offset is not None
                             else f"{name}: {verdict}")
                if offset:
                    ax.axvline(offset, color=colour, ls=":", lw=0.9)
        every_r = curves["r"][curves["cycle"] == cycle].astype(float)
        ident = np.array([every_r.min(), every_r.max()])
        ax.loglog(ident, ident, color="k", lw=1.0, ls="--", label="identity")
        ax.set_title("\n".join(title), fontsize=8)
        ax.set_xlabel("r (a value of V)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, loc="upper left")
    for k in range(len(cycles), rows * cols):
        axes[k // cols][k % cols].axis("off")
    total = len((metrics.get("small_gain_cycles") or {}).get("cycles", []))
    shown = f" ({len(cycles)} of {total} cycles: the largest offsets)" if total > len(cycles) else ""
    fig.suptitle(f"{info['scenario']}: the cycle condition (composed gain below the identity "
                 f"on (r*, max V]){shown}")
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def figure_separation(info, series, colours, out):
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    ids = [a["id"] for a in info["agents"]]
    first = by_agent(series, ids[0])
    for agent in ids:
        d = by_agent(series, agent)
        ax1.plot(d["t_s"], d["nearest_separation_m"], color=colours[agent], lw=0.9,
                 alpha=0.8, label=f"A{agent} to nearest")
    ax1.plot(first["t_s"], first["min_separation_m"], "k", lw=1.6, label="minimum over pairs")
    ax1.axhline(info["safety_radius_m"], color="r", ls="--", lw=1.0, label="R_min")
    ax1.set_ylabel("separation [m]")
    ax1.set_ylim(bottom=0.0)
    ax1.grid(alpha=0.3)
    ax1.legend(fontsize=7, ncol=3, loc="best")
    window = first["formation_window"] > 0.5
    has_followers = False
    for agent in ids:
        d = by_agent(series, agent)
        if np.isfinite(d["formation_error_m"]).any():
            has_followers = True
            ax2.semilogy(d["t_s"], d["formation_error_m"], color=colours[agent], lw=1.0,
                         label=f"A{agent}")
    if has_followers:
        t = first["t_s"]
        ax2.fill_between(t, 0, 1, where=window, color="g", alpha=0.08,
                         transform=ax2.get_xaxis_transform(),
                         label="settled and straight (counted)")
        ax2.set_ylabel("formation error [m]")
        ax2.legend(fontsize=7, ncol=3, loc="best")
    else:
        ax2.text(0.5, 0.5, "no followers: no formation error", ha="center",
                 transform=ax2.transAxes)
    ax2.grid(alpha=0.3, which="both")
    ax2.set_xlabel("t [s]")
    fig.suptitle(f"{info['scenario']}: separation and formation error")
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def figure_delays(info, packets, out):
    accepted = packets["event"] == "accepted"
    age = packets["age_s"][accepted].astype(float)
    hop = packets["hop"][accepted].astype(float)
    t = packets["t_s"][accepted].astype(float)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    if len(age):
        # Packets are released at the receiver's steps, so ages are multiples of T: one bar each.
        step = info["sample_time_s"]
        bins = np.arange(-step / 2, age.max() + step, step)
        for h in sorted(set(hop.astype(int))):
            ax1.hist(age[hop == h], bins=bins, alpha=0.6,
                     label=f"{h} relay hop{'s' if h != 1 else ''} (n = {(hop == h).sum()})")
            ax2.scatter(t[hop == h], age[hop == h], s=3, alpha=0.5, label=f"hop {h}")
        ax1.legend(fontsize=8)
        ax2.legend(fontsize=8, markerscale=3)
    ax1.set_xlabel("age of the plan on acceptance [s]")
    ax1.set_ylabel("packets")
    ax1.set_title("delay distribution of accepted packets")
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("age [s]")
    ax2.set_title("delays over time")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
    fig.suptitle(f"{info['scenario']}: network delays")
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def figure_codec(info, steps, colours, metrics, out):
    fig, ax = plt.subplots(figsize=(10, 4))
    for a in info["agents"]:
        d = by_agent(steps, a["id"])
        ax.semilogy(d["t_s"], np.maximum(d["codec_rms_m"], 1e-6), color=colours[a["id"]], lw=0.9,
                    label=f"A{a['id']} RMS")
        ax.semilogy(d["t_s"], np.maximum(d["codec_max_error_m"], 1e-6), color=colours[a["id"]],
                    lw=0.6, ls=":", alpha=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("position error of the encoded plan [m]")
    ax.set_title(f"{info['scenario']}: codec {metrics['codec']}, {metrics['payload_floats']} + "
                 f"{metrics['overhead_floats']} floats (solid RMS, dotted max over the plan)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, ncol=5)
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def figure_solve_times(info, steps, colours, out):
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4), gridspec_kw={"width_ratios": [2, 1]})
    all_ms = []
    for a in info["agents"]:
        d = by_agent(steps, a["id"])
        ms = np.maximum(d["solve_ms"], 1e-3)
        all_ms.append(ms)
        ax1.semilogy(d["t_s"], ms, color=colours[a["id"]], lw=0.7, label=f"A{a['id']}")
        fallback = d["fallback"] > 0.5
        if fallback.any():
            ax1.scatter(d["t_s"][fallback], ms[fallback], color=colours[a["id"]], marker="x",
                        s=14)
    ax1.set_xlabel("t [s]")
    ax1.set_ylabel("solve time [ms]")
    ax1.set_title("solve time per step (x: fallback applied)")
    ax1.grid(alpha=0.3, which="both")
    ax1.legend(fontsize=7, ncol=5)
    joined = np.concatenate(all_ms)
    bins = np.logspace(np.log10(joined.min()), np.log10(joined.max() * 1.01), 40)
    ax2.hist(joined, bins=bins, color="0.4")
    ax2.set_xscale("log")
    ax2.set_xlabel("solve time [ms]")
    ax2.set_ylabel("agent-steps")
    for q, ls in ((50, "-"), (99, "--")):
        ax2.axvline(np.percentile(joined, q), color="r", ls=ls, lw=0.9, label=f"p{q}")
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3)
    fig.suptitle(f"{info['scenario']}: solver")
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def main(argv):
    args = argv[1:]
    replay = "--no-replay" not in args
    args = [a for a in args if a != "--no-replay"]
    if len(args) != 1:
        raise SystemExit("usage: plot_run.py RUN_DIR [--no-replay]")
    run = args[0]
    with open(os.path.join(run, "report_data", "plot_info.json")) as f:
        info = json.load(f)
    with open(os.path.join(run, "metrics.json")) as f:
        metrics = json.load(f)
    traj = read_csv(os.path.join(run, "trajectories.csv"))
    steps = read_csv(os.path.join(run, "steps.csv"))
    packets = read_csv(os.path.join(run, "packets.csv"))
    series = read_csv(os.path.join(run, "report_data", "series.csv"))
    colours = agent_colours([a["id"] for a in info["agents"]])
    figures = os.path.join(run, "figures")
    os.makedirs(figures, exist_ok=True)
    figure_trajectories(run, info, traj, colours, os.path.join(figures, "fig1_trajectories.png"))
    figure_states(info, traj, colours, os.path.join(figures, "fig2_states.png"))
    figure_small_gain(info, series, metrics, colours, os.path.join(figures, "fig3_small_gain.png"))
    cycles_path = os.path.join(run, "report_data", "small_gain_cycles.csv")
    if os.path.isfile(cycles_path):
        figure_small_gain_cycles(info, read_csv(cycles_path), metrics,
                                 os.path.join(figures, "fig3_small_gain_cycles.png"))
    figure_separation(info, series, colours, os.path.join(figures, "separation.png"))
    figure_delays(info, packets, os.path.join(figures, "delays.png"))
    figure_codec(info, steps, colours, metrics, os.path.join(figures, "codec_error.png"))
    figure_solve_times(info, steps, colours, os.path.join(figures, "solve_times.png"))
    if replay:
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        from replay import write_replay

        plans_path = os.path.join(run, "plans.csv")
        plans = read_csv(plans_path) if os.path.isfile(plans_path) else None
        beliefs_path = os.path.join(run, "neighbour_plans.csv")
        beliefs = read_csv(beliefs_path) if os.path.isfile(beliefs_path) else None
        write_replay(run, info, traj, plans, packets, figures, beliefs=beliefs)


if __name__ == "__main__":
    main(sys.argv)
