"""Draws the Fresnel curves that iblab computed (fit/fresnel_plot.cpp): F against the
incident angle on top, each approximation's error (Schlick - exact) beneath. Computes nothing.

Usage: /usr/bin/python3 plot_fresnel.py CURVES.json OUT_PNG
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLES = [  # exact, default Schlick, the lecture's power 10, the fit
    {"color": "black", "linewidth": 2.2},
    {"color": "tab:blue", "linewidth": 1.4, "linestyle": "--"},
    {"color": "tab:orange", "linewidth": 1.4, "linestyle": ":"},
    {"color": "tab:red", "linewidth": 1.6},
]


def main():
    data_path, out_path = sys.argv[1], sys.argv[2]
    with open(data_path) as f:
        data = json.load(f)
    x = data["angle_deg"]
    fig, (top, bottom) = plt.subplots(
        2, 1, sharex=True, figsize=(8, 7.5), gridspec_kw={"height_ratios": [3, 2]}, constrained_layout=True
    )
    for i, curve in enumerate(data["curves"]):
        style = STYLES[i % len(STYLES)]
        top.plot(x, curve["F"], label=curve["label"], **style)
        if curve["error"] is not None:
            bottom.plot(x, curve["error"], label=curve["label"], **style)
    bottom.axhline(0, color="black", linewidth=0.8)
    critical = data.get("critical_angle_deg")
    for ax in (top, bottom):
        if critical is not None:
            ax.axvline(critical, color="grey", linewidth=0.8, linestyle="-.")
        ax.grid(True, alpha=0.3)
        ax.set_xlim(0, 90)
    if critical is not None:
        top.text(critical + 0.8, 0.5, f"critical angle {critical:.2f}\u00b0", color="grey", rotation=90, va="center")
    top.set_ylim(0, 1.02)
    top.set_ylabel("reflectance F")
    top.set_title(data["title"])
    top.legend(loc="upper left", fontsize=9)
    bottom.set_ylabel("error: Schlick \u2212 exact")
    bottom.set_xlabel(data["xlabel"])
    bottom.set_xticks(range(0, 91, 10))
    fig.savefig(out_path, format="png", dpi=110)


if __name__ == "__main__":
    main()
