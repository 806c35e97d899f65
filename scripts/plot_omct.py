#!/usr/bin/python3
"""Bode plots of a `cybercue omct` output folder (docs/cueing-design.md).

    /usr/bin/python3 scripts/plot_omct.py DIR

`cybercue omct` runs this at the end (unless --no-plots). Reads DIR/omct.json
and writes DIR/figures/omct-<test>.png: gain (top) and phase (bottom) against
frequency for the test's main output and its cross-coupled outputs, with the
chain's analytic (linearised) response as a thin line and every point where a
limit acted marked with a red cross. Needs matplotlib (python3-matplotlib).
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

plt.rcParams.update({"font.size": 10, "axes.grid": True, "grid.alpha": 0.3, "savefig.dpi": 130})


def main(out):
    with open(os.path.join(out, "omct.json")) as f:
        data = json.load(f)
    tests = {}
    for p in data["points"]:
        t = tests.setdefault(p["test"], {"input": p["input"], "outputs": {}})
        t["outputs"].setdefault(p["output"], {"main": p["main"], "pts": []})["pts"].append(p)
    figdir = os.path.join(out, "figures")
    os.makedirs(figdir, exist_ok=True)
    for name, t in tests.items():
        fig, (ag, ap) = plt.subplots(2, 1, figsize=(6.5, 6), sharex=True)
        for i, (oname, o) in enumerate(t["outputs"].items()):
            pts = sorted(o["pts"], key=lambda p: p["omega"])
            w = [p["omega"] for p in pts]
            g = [p["gain"] for p in pts]
            ph = [p["phase_deg"] for p in pts]
            ga = [p["analytic_gain"] for p in pts]
            pa = [p["analytic_phase_deg"] for p in pts]
            color = "C%d" % i
            label = "%s -> %s%s" % (t["input"], oname, "" if o["main"] else " (cross)")
            style = "o-" if o["main"] else "s--"
            ag.loglog(w, [max(x, 1e-12) for x in g], style, color=color, label=label, ms=4)
            if all(x is not None for x in ga):  # null: a planner, no linear description
                ag.loglog(w, [max(x, 1e-12) for x in ga], "-", color=color, lw=0.6, alpha=0.7)
            ap.semilogx(w, ph, style, color=color, ms=4)
            if all(x is not None for x in pa):
                ap.semilogx(w, pa, "-", color=color, lw=0.6, alpha=0.7)
            lim = [p for p in pts if p["limited"]]
            if lim:
                ag.loglog([p["omega"] for p in lim], [max(p["gain"], 1e-12) for p in lim], "x", color="red", ms=9,
                          mew=2, label="limited" if i == 0 else None)
                ap.semilogx([p["omega"] for p in lim], [p["phase_deg"] for p in lim], "x", color="red", ms=9, mew=2)
        ag.set_ylabel("gain (SI ratio)")
        ap.set_ylabel("phase (deg)")
        ap.set_xlabel("omega (rad/s)")
        ag.set_title("OMCT %s: %s, actuator %s" % (name, os.path.basename(data["washout"]),
                                                   "on" if data["actuator"] else "off"))
        ag.legend(fontsize=8, loc="best")
        fig.tight_layout()
        fig.savefig(os.path.join(figdir, "omct-%s.png" % name))
        plt.close(fig)
    print("plot_omct: wrote %d figures to %s" % (len(tests), figdir))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_omct.py DIR")
    main(sys.argv[1])
