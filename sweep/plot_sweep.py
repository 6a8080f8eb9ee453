"""Draws the charts of one sweep that iblab computed (sweep/sweep_command.cpp): each chart of
the results as NAME.svg and NAME.png in the output folder. Computes nothing.

Usage: /usr/bin/python3 plot_sweep.py RESULTS.json OUT_DIR
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLES = ["-", "--", ":", "-."]


def draw(chart, out_dir):
    fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    for i, s in enumerate(chart["series"]):
        if not s["x"]:
            continue
        ax.plot(s["x"], s["y"], label=s["label"], linestyle=STYLES[(i // 10) % len(STYLES)], linewidth=1.5,
                marker="." if len(s["x"]) < 40 else None)
    for m in chart["markers"]:
        ax.axvline(m, color="grey", linewidth=0.8, linestyle="-.")
    if chart["markers"] and chart["marker_label"]:
        ax.text(chart["markers"][0], 0.98, " " + chart["marker_label"], color="grey", rotation=90, va="top",
                transform=ax.get_xaxis_transform())
    if chart["log_x"]:
        ax.set_xscale("log")
    if chart["log_y"]:
        # a plain log axis for positive curves; symlog where a curve has signs (or zeros)
        if all(y > 0 for s in chart["series"] for y in s["y"]):
            ax.set_yscale("log")
        else:
            ax.set_yscale("symlog", linthresh=1e-4)
    ax.grid(True, alpha=0.3)
    ax.set_title(chart["title"])
    ax.set_xlabel(chart["xlabel"])
    ax.set_ylabel(chart["ylabel"])
    if any(s["x"] for s in chart["series"]):
        ax.legend(fontsize=8)
    for ext in ("svg", "png"):
        fig.savefig(os.path.join(out_dir, chart["name"] + "." + ext), format=ext, dpi=100)
    plt.close(fig)


def main():
    data_path, out_dir = sys.argv[1], sys.argv[2]
    with open(data_path) as f:
        data = json.load(f)
    for chart in data["charts"]:
        draw(chart, out_dir)


if __name__ == "__main__":
    main()
