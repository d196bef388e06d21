#!/usr/bin/python3
"""Figures of several runs side by side, called by dnmpc-report --compare.

    /usr/bin/python3 tools/report/plot_compare.py COMPARE_INFO_JSON

COMPARE_INFO_JSON (written by dnmpc-report --compare) names the runs (label, directory,
scenario, series.csv written by the report's analysis, R_min) and the figures directory; writes
there:
  compare_trajectories.png  every run's x-y paths overlaid (one colour per agent, one line
                            style per run; open circles at t = 0)
  compare_separation.png    the minimum separation over all pairs against time, one line per
                            run, with each run's R_min
Needs Debian's python3-matplotlib and python3-numpy (the python3 on PATH may lack them).
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_run import DPI, agent_colours, by_agent, read_csv  # noqa: E402

LINE_STYLES = ["-", "--", ":", "-."]


def run_title(run):
    return f"{run['label']}: {run['scenario']} ({os.path.basename(os.path.normpath(run['directory']))})"


def figure_trajectories(runs, tracks, out):
    fig, ax = plt.subplots(figsize=(9.5, 7.5))
    ids = sorted({int(a) for traj in tracks for a in np.unique(traj["agent"])})
    colours = agent_colours(ids)
    for r, (run, traj) in enumerate(zip(runs, tracks)):
        style = LINE_STYLES[r % len(LINE_STYLES)]
        for agent in ids:
            d = by_agent(traj, agent)
            if len(d["t_s"]) == 0:
                continue
            ax.plot(d["x_m"], d["y_m"], style, color=colours[agent], lw=1.2, alpha=0.85)
            ax.scatter(d["x_m"][:1], d["y_m"][:1], marker="o", s=30, facecolors="white",
                       edgecolors=colours[agent], zorder=4)
        ax.plot([], [], style, color="k", lw=1.2, label=run_title(run))
    for agent in ids:
        ax.plot([], [], "-", color=colours[agent], lw=3, label=f"A{agent}")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2, loc="best")
    ax.set_title("trajectories of the compared runs (line style: run, colour: agent)")
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def figure_separation(runs, series, out):
    fig, ax = plt.subplots(figsize=(10, 4.8))
    radii = set()
    for r, (run, s) in enumerate(zip(runs, series)):
        first = by_agent(s, s["agent"][0]) if len(s["agent"]) else s
        ax.plot(first["t_s"], first["min_separation_m"], LINE_STYLES[r % len(LINE_STYLES)],
                lw=1.4, label=run_title(run))
        radii.add(run["safety_radius_m"])
    for radius in sorted(radii):
        ax.axhline(radius, color="r", ls="--", lw=1.0, label=f"R_min = {radius:g} m")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("minimum separation over pairs [m]")
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    ax.set_title("separation of the compared runs")
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def main(argv):
    if len(argv) != 2:
        raise SystemExit("usage: plot_compare.py COMPARE_INFO_JSON")
    with open(argv[1]) as f:
        info = json.load(f)
    runs = info["runs"]
    tracks = [read_csv(os.path.join(run["directory"], "trajectories.csv")) for run in runs]
    series = [read_csv(run["series"]) for run in runs]
    figures = info["figures_directory"]
    os.makedirs(figures, exist_ok=True)
    figure_trajectories(runs, tracks, os.path.join(figures, "compare_trajectories.png"))
    figure_separation(runs, series, os.path.join(figures, "compare_separation.png"))


if __name__ == "__main__":
    main(sys.argv)
