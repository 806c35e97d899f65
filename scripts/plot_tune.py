#!/usr/bin/python3
"""Figures of a `cybercue tune` output folder (docs/cueing-design.md section 5).

    /usr/bin/python3 scripts/plot_tune.py DIR

`cybercue tune` runs this at the end (unless --no-plots). Reads DIR/tune.json
and writes DIR/figures/pareto.png (fidelity cost against stroke used: every
budget of the sweep, the non-dominated front joined, the start chain and the
best marked) and DIR/figures/schroeder.png (the Schroeder points, gain and
phase at the objective frequency, of the front, the start and the best, on the
criterion's regions when the criterion file is readable, with the seed's
Eq. (1) conditions as grey diamonds, as in its Fig. 6). Needs matplotlib
(python3-matplotlib); without it, says so and exits 0 (the CSV, JSON and
report are complete without figures).
"""
import json
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("plot_tune: matplotlib is not installed (apt install python3-matplotlib); no figures written")
    sys.exit(0)

plt.rcParams.update({"font.size": 10, "axes.grid": True, "grid.alpha": 0.3, "savefig.dpi": 130})


def regions(path):
    """Region polygons of a Schroeder criterion file, or [] (no yaml module, no file)."""
    try:
        import yaml

        with open(path) as f:
            data = yaml.safe_load(f)
        return [(r["name"], r["polygon"]) for r in data.get("regions", [])]
    except Exception:  # noqa: BLE001 - the figure is still useful without regions
        return []


def main(out):
    with open(os.path.join(out, "tune.json")) as f:
        d = json.load(f)
    figdir = os.path.join(out, "figures")
    os.makedirs(figdir, exist_ok=True)
    sweep = d["sweep"]
    front = [sweep[i] for i in d["front"]]
    feas = [e for e in sweep if e["feasible"]]

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    ax.plot([e["stroke_used"] for e in feas], [e["fidelity"] for e in feas], "o", color="0.6", label="sweep")
    ax.plot([e["stroke_used"] for e in front], [e["fidelity"] for e in front], "o-", color="C0", label="Pareto front")
    s, b = d["start"], d["best"]
    if s["stroke_used"] is not None and s["fidelity"] is not None:
        ax.plot([s["stroke_used"]], [s["fidelity"]], "s", color="C3", label="start chain")
    ax.plot([b["stroke_used"]], [b["fidelity"]], "*", color="C2", ms=14, label="best")
    ax.axvline(d["stroke_limit"], color="k", ls="--", lw=0.8, label="stroke limit %.2f" % d["stroke_limit"])
    ax.set_xlabel("stroke used (fraction of leg stroke from neutral)")
    ax.set_ylabel("fidelity cost (0 = perfect)")
    ax.set_title("tune: %s" % os.path.basename(d["spec"]))
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(figdir, "pareto.png"))
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for i, (name, poly) in enumerate(regions(d.get("criterion", ""))):
        xs = [p[0] for p in poly] + [poly[0][0]]
        ys = [p[1] for p in poly] + [poly[0][1]]
        ax.fill(xs, ys, alpha=0.15, color="C%d" % (i + 4), label="%s fidelity" % name)
    # The seed's conditions (Eq. (1) at 1 rad/s: gain K/sqrt(1+w^2), phase atan(w)), as in its Fig. 6.
    for name, (k, w) in {"one-to-one": (1.0, 0.0), "k1-w0.5": (1.0, 0.5), "k0.5-w0.5": (0.5, 0.5)}.items():
        g, ph = k / math.sqrt(1 + w * w), math.degrees(math.atan(w))
        ax.plot([g], [ph], "D", color="0.35", ms=5)
        ax.annotate(name, (g, ph), textcoords="offset points", xytext=(4, 4), fontsize=7, color="0.35")
    chans = sorted({p["channel"] for e in front + [b] for p in e["points"]})
    for k, ch in enumerate(chans):
        pts = [p for e in front for p in e["points"] if p["channel"] == ch]
        ax.plot([p["gain"] for p in pts], [abs(p["phase_deg"]) for p in pts], "o-", color="C%d" % k,
                label="front, %s" % ch)
        bp = [p for p in b["points"] if p["channel"] == ch]
        sp = [p for p in s["points"] if p["channel"] == ch]
        if bp:
            ax.plot([bp[0]["gain"]], [abs(bp[0]["phase_deg"])], "*", color="C2", ms=14)
        if sp:
            ax.plot([sp[0]["gain"]], [abs(sp[0]["phase_deg"])], "s", color="C3")
    ax.set_xlabel("gain at the objective frequency")
    ax.set_ylabel("|phase| (deg)")
    ax.set_title("Schroeder points of the front (star: best, square: start, diamonds: seed)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(figdir, "schroeder.png"))
    plt.close(fig)
    print("plot_tune: wrote 2 figures to %s" % figdir)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_tune.py DIR")
    main(sys.argv[1])
