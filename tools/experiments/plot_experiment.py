#!/usr/bin/python3
"""Plot of one dnmpc-experiment result, called by dnmpc-experiment after its tables.

    /usr/bin/python3 tools/experiments/plot_experiment.py NAME OUT_DIR

NAME is filters, codecs, delays, wire, disturbances or latency; reads OUT_DIR/NAME*.csv and writes OUT_DIR/NAME.png.
Needs Debian's python3-matplotlib (the python3 on PATH may lack it).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DPI = 120
R_MIN_M = 5.0


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def plot_filters(out):
    table = rows(os.path.join(out, "filters.csv"))
    series = rows(os.path.join(out, "filters_series.csv"))
    scenarios = list(dict.fromkeys(r["scenario"] for r in table))
    filters = list(dict.fromkeys(r["filter"] for r in table))
    colours = {f: plt.get_cmap("tab10")(k) for k, f in enumerate(filters)}
    fig, axes = plt.subplots(2, len(scenarios), figsize=(6.0 * len(scenarios), 7.5),
                             squeeze=False)
    for c, scenario in enumerate(scenarios):
        ax = axes[0][c]
        for f in filters:
            s = [r for r in series if r["scenario"] == scenario and r["filter"] == f]
            t = np.array([number(r["t_s"]) for r in s])
            d = np.array([number(r["min_separation_m"]) for r in s])
            rep = np.array([number(r["repelling_agents"]) for r in s])
            ax.plot(t, d, color=colours[f], lw=1.3, label=f)
            first = np.nonzero(rep > 0)[0]
            if len(first):
                k = first[0]
                ax.scatter([t[k]], [d[k]], color=colours[f], marker="v", s=50, zorder=4,
                           edgecolors="k", lw=0.5)
            row = next(r for r in table if r["scenario"] == scenario and r["filter"] == f)
            evasion = number(row.get("evasion_s"))
            if not math.isnan(evasion) and len(t):
                k = int(np.argmin(np.abs(t - evasion)))
                ax.scatter([t[k]], [d[k]], facecolors="none", edgecolors=colours[f],
                           marker="o", s=70, lw=1.5, zorder=4)
        ax.axhline(R_MIN_M, color="r", ls="--", lw=1.0, label="R_min")
        ax.set_ylim(bottom=0.0)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("minimum separation [m]")
        ax.set_title(f"{scenario}: closest pair\n(triangle: collision term on; circle: evasion "
                     f"> 1 m off the goal)", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        ax = axes[1][c]
        sub = [r for r in table if r["scenario"] == scenario]
        x = np.arange(len(sub))
        ax.bar(x - 0.2, [number(r["min_separation_m"]) for r in sub], width=0.4,
               color=[colours[r["filter"]] for r in sub], label="minimum separation")
        evasion = [number(r.get("separation_at_evasion_m")) for r in sub]
        ax.bar(x + 0.2, [0 if math.isnan(e) else e for e in evasion], width=0.4,
               color=[colours[r["filter"]] for r in sub], alpha=0.45, hatch="//",
               label="separation when evasion starts")
        top = max([number(r["min_separation_m"]) for r in sub] +
                  [e for e in evasion if not math.isnan(e)] + [R_MIN_M])
        for k, r in enumerate(sub):
            t = number(r.get("evasion_s"))
            e = evasion[k]
            ax.text(k + 0.2, (0 if math.isnan(e) else e) + 0.02 * top,
                    "no evasion" if math.isnan(t) else f"t={t:.1f} s", ha="center",
                    fontsize=7)
        ax.axhline(R_MIN_M, color="r", ls="--", lw=1.0, label="R_min")
        ax.set_ylim(0, top * 1.25)
        ax.set_xticks(x)
        ax.set_xticklabels([r["filter"] for r in sub])
        ax.set_ylabel("separation [m]")
        ax.legend(fontsize=7, loc="upper right", ncol=3)
        ax.grid(alpha=0.3, axis="y")
    fig.suptitle("Collision filters: spatial vs average vs forgetting")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "filters.png"), dpi=DPI)
    plt.close(fig)


def plot_codecs(out):
    rd = rows(os.path.join(out, "codecs_rd.csv"))
    loop_path = os.path.join(out, "codecs_closed_loop.csv")
    loop = rows(loop_path) if os.path.exists(loop_path) else []
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.8),
                                   gridspec_kw={"width_ratios": [3, 2]})
    for kind, marker in (("nn", "o"), ("chebyshev", "s"), ("raw", "*")):
        sub = [r for r in rd if r["codec"] == kind]
        if not sub:
            continue
        floats = [number(r["floats"]) for r in sub]
        rms = [max(number(r["position_rms_m"]), 1e-7) for r in sub]
        p95 = [max(number(r["plan_max_error_p95_m"]), 1e-7) for r in sub]
        line, = ax1.semilogy(floats, rms, marker=marker, label=f"{kind}: RMS")
        ax1.semilogy(floats, p95, marker=marker, ls=":", color=line.get_color(), alpha=0.7,
                     label=f"{kind}: p95 of plan max")
        for r, f, e in zip(sub, floats, rms):
            if r["size"] != "-":
                ax1.annotate(r["size"], (f, e), textcoords="offset points", xytext=(3, 4),
                             fontsize=7)
    ax1.axvline(84, color="0.4", ls="--", lw=0.8)
    ax1.text(86, ax1.get_ylim()[1] * 0.5, "paper: 84", fontsize=8, color="0.3")
    ax1.set_xlabel("floats per packet (payload + overhead)")
    ax1.set_ylabel("position error at the samples [m]")
    ax1.set_title("rate-distortion on recorded closed-loop plans")
    ax1.grid(alpha=0.3, which="both")
    ax1.legend(fontsize=7)
    if loop:
        x = np.arange(len(loop))
        ax2.bar(x - 0.2, [1e3 * number(r["formation_error_rms_m"]) for r in loop], width=0.4,
                color="C0", label="formation error RMS, settled straight [mm]")
        ax2.set_ylabel("formation error RMS [mm]", color="C0")
        right = ax2.twinx()
        right.bar(x + 0.2, [number(r["min_separation_m"]) for r in loop], width=0.4,
                  color="C1", label="minimum separation [m]")
        right.axhline(R_MIN_M, color="r", ls="--", lw=1.0, label="R_min")
        right.set_ylabel("minimum separation [m]", color="C1")
        right.set_ylim(0, max([number(r["min_separation_m"]) for r in loop] + [R_MIN_M]) * 1.3)
        ax2.set_ylim(0, max(1e3 * number(r["formation_error_rms_m"]) for r in loop) * 1.3)
        ax2.set_xticks(x)
        ax2.set_xticklabels([r["codec"] for r in loop], fontsize=8)
        ax2.set_title("closed loop")
        lines = ax2.get_legend_handles_labels()
        more = right.get_legend_handles_labels()
        ax2.legend(lines[0] + more[0], lines[1] + more[1], fontsize=7, loc="upper center")
        ax2.grid(alpha=0.3, axis="y")
    fig.suptitle("Trajectory codecs")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "codecs.png"), dpi=DPI)
    plt.close(fig)


def plot_delays(out):
    table = rows(os.path.join(out, "delays.csv"))
    x = [number(r["max_delay_T"]) for r in table]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    axes[0].plot(x, [number(r["formation_error_rms_m"]) for r in table], "o-",
                 label="settled, straight")
    axes[0].plot(x, [number(r["formation_error_rms_after_settle_m"]) for r in table], "s--",
                 label="after settling")
    axes[0].set_yscale("log")
    axes[0].set_ylabel("formation error RMS [m]")
    axes[0].legend(fontsize=8)
    axes[1].plot(x, [number(r["min_separation_m"]) for r in table], "o-")
    axes[1].axhline(R_MIN_M, color="r", ls="--", lw=1.0, label="R_min")
    axes[1].set_ylabel("minimum separation [m]")
    axes[1].set_ylim(bottom=0.0)
    axes[1].legend(fontsize=8)
    late = np.array([number(r["dropped_late"]) for r in table])
    stale = np.array([number(r["dropped_stale"]) for r in table])
    other = np.array([number(r["dropped"]) for r in table]) - late - stale
    axes[2].bar(x, late, width=0.8, label="late (older than the loss threshold)")
    axes[2].bar(x, stale, width=0.8, bottom=late, label="stale (overtaken)")
    axes[2].bar(x, other, width=0.8, bottom=late + stale, label="other (duplicates of relayed copies)")
    axes[2].set_ylabel("packets dropped")
    axes[2].legend(fontsize=7)
    for ax in axes:
        ax.set_xlabel("maximum delay [T]")
        ax.grid(alpha=0.3)
    fig.suptitle("Delay sweep")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "delays.png"), dpi=DPI)
    plt.close(fig)


def plot_disturbances(out):
    table = [r for r in rows(os.path.join(out, "disturbances.csv"))
             if number(r["disturbance_gain"]) == 0.0]  # the paper's controller
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    sweeps = [("gust_force_n", "gust std. dev. per component [N]",
               lambda r: number(r["mass_factor"]) == 1.0 and number(r["position_noise_m"]) == 0.0),
              ("mass_factor", "plant mass / model mass",
               lambda r: number(r["gust_force_n"]) == 0.0 and number(r["position_noise_m"]) == 0.0),
              ("position_noise_m", "position noise std. dev. [m]",
               lambda r: number(r["gust_force_n"]) == 0.0 and number(r["mass_factor"]) == 1.0)]
    for ax, (column, label, alone) in zip(axes, sweeps):
        chosen = sorted((r for r in table if alone(r)), key=lambda r: number(r[column]))
        x = [number(r[column]) for r in chosen]
        ax.plot(x, [number(r["formation_error_rms_m"]) for r in chosen], "o-",
                label="formation error RMS [m]")
        ax2 = ax.twinx()
        ax2.plot(x, [number(r["min_separation_m"]) for r in chosen], "s--", color="tab:green",
                 label="min separation [m]")
        ax2.axhline(R_MIN_M, color="r", ls=":", lw=1.0)
        ax2.set_ylim(bottom=0.0)
        ax2.set_ylabel("minimum separation [m] (R_min dotted)")
        ax.set_xlabel(label)
        ax.set_ylabel("formation error RMS, settled straight [m]")
        ax.grid(alpha=0.3)
    fig.suptitle("The plant off the model, one disturbance at a time")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "disturbances.png"), dpi=DPI)
    plt.close(fig)


def plot_latency(out):
    table = rows(os.path.join(out, "latency.csv"))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for compensation, style in (("off", "o-"), ("on", "s--")):
        chosen = sorted((r for r in table if r["compensation"] == compensation),
                        key=lambda r: number(r["added_delay_ms"]))
        delay = [number(r["command_delay_mean_ms"]) for r in chosen]
        axes[0].plot(delay, [number(r["formation_error_rms_m"]) for r in chosen], style,
                     label=f"compensation {compensation}")
        axes[1].plot(delay, [number(r["min_separation_m"]) for r in chosen], style,
                     label=f"compensation {compensation}")
    axes[0].set_ylabel("formation error RMS, settled straight [m]")
    axes[1].set_ylabel("minimum separation [m] (R_min dotted)")
    axes[1].axhline(R_MIN_M, color="r", ls=":", lw=1.0)
    axes[1].set_ylim(bottom=0.0)
    for ax in axes:
        ax.set_xlabel("mean command delay after the tick [ms]")
        ax.grid(alpha=0.3)
        ax.legend()
    fig.suptitle("Real time with dnmpc-sim: computing delay, with and without compensation")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "latency.png"), dpi=DPI)
    plt.close(fig)


def plot_wire(out):
    sizes = rows(os.path.join(out, "wire_sizes.csv"))
    loop = rows(os.path.join(out, "wire.csv"))
    fig, ax = plt.subplots(figsize=(10, 4.2))
    labels = [r["codec"] for r in sizes]
    values = [number(r["wire_bytes"]) for r in sizes]
    colours = ["C0" if l.startswith("nn") else "C1" if l.startswith("cheb") else "C3"
               for l in labels]
    ax.bar(np.arange(len(sizes)), values, color=colours)
    for k, (v, r) in enumerate(zip(values, sizes)):
        ax.text(k, v + 15, f"{100 * number(r['vs_raw']):.0f} %", ha="center", fontsize=7)
    measured = {r["codec"]: number(r["wire_bytes_per_packet"]) for r in loop}
    for k, l in enumerate(labels):
        if l in measured:
            ax.scatter([k], [measured[l]], color="k", marker="x", zorder=4)
    ax.set_xticks(np.arange(len(sizes)))
    ax.set_xticklabels(labels, rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("bytes per packet")
    ax.set_title("Bytes per packet against raw (labels: share of raw; x: measured in closed loop)")
    ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "wire.png"), dpi=DPI)
    plt.close(fig)


def main(argv):
    if len(argv) != 3:
        raise SystemExit("usage: plot_experiment.py NAME OUT_DIR")
    plots = {"filters": plot_filters, "codecs": plot_codecs, "delays": plot_delays,
             "disturbances": plot_disturbances, "latency": plot_latency,
             "wire": plot_wire}
    if argv[1] not in plots:
        raise SystemExit(f"unknown experiment {argv[1]!r}; expected one of {sorted(plots)}")
    plots[argv[1]](argv[2])


if __name__ == "__main__":
    main(sys.argv)
