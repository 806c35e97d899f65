#!/usr/bin/env python3
"""Compares the MPC chain with the tuned classical chain on the motion set.

For each motion of the set and each perception file, runs `cybercue cue` (no
actuator model) with the classical chain and with the MPC chain, and prints
per axis the perceived RMS error / perceived correlation (cue.json's
`perceived_rms_difference` and `perceived_correlation`), the combined error
(the RMS over the six axes of error / threshold, cue.json's `threshold`), the
peak stroke (the largest `legs.stroke_used`), the limiter's ticks
(`limited_ticks`) and the leg violations (ticks of cue.csv whose leg setpoint
is outside [leg_min, leg_max] or moves faster than leg_speed_max). A third
chain, no motion at all by default (--reference), is shown for scale.

Equal stroke (the default): the MPC chain is also run at the scale s of its
limits whose peak stroke equals the classical chain's within --stroke-tol
(bisection on s; s scales limits.position, limits.velocity,
limits.tilt_angle and the legs' usable excursion, i.e. leg_margin becomes
h - s (h - leg_margin) with h the smallest distance from a neutral leg to a
stroke end). The scaled chains are written (as JSON, which the YAML loader
reads) to the work folder. The MPC's cost keeps its own perception file; the
perception file of the table is the one cue evaluates with.

  scripts/compare_cueing.py [--cybercue build/bin/cybercue] [--mpc config/washout/mpc.yaml]
                            [--classical config/washout/classical-tuned.yaml]
                            [--motion NAME=FILE ...] [--perception FILE ...] [--no-equal-stroke]
                            [--work DIR] [--json OUT]
  scripts/compare_cueing.py --make-roll-task config/tune/roll-task.csv
  scripts/compare_cueing.py --self-test
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
AXES = ["fx", "fy", "fz", "p", "q", "r"]
DEFAULT_MOTIONS = [
    ("roll task", "config/tune/roll-task.csv"),
    ("bank-to-bank", "config/tune/bank-to-bank.csv"),
    ("surge-steps", "config/tune/surge-steps.csv"),
    ("jsbsim c172", "config/tune/jsbsim-c172-manoeuvres.csv"),
]
DEFAULT_PERCEPTION = ["config/perception/telban-cardullo-2005.yaml", "config/perception/hosman-1996.yaml"]
# A per-axis comparison counts where either chain's error reaches this fraction
# of the axis' threshold; below it both are far below what the pilot notices.
NEGLIGIBLE = 0.1


# --- arithmetic (tested by --self-test) -------------------------------------

def combined_error(errors, thresholds):
    """RMS over the axes of error / threshold."""
    return math.sqrt(sum((e / t) ** 2 for e, t in zip(errors, thresholds)) / len(errors))


def reduction(classical, mpc):
    """Relative reduction of the error by the MPC (0.15 = 15 % lower)."""
    return (classical - mpc) / classical if classical > 0 else 0.0


def bisect_scale(f, target, lo, hi, tol, max_evals=14):
    """The s in [lo, hi] with f(s) within tol (relative) of target, f increasing.

    Returns (s, f(s), evaluations); the closest point seen when none is within
    tol after max_evals."""
    best = None
    flo, fhi = f(lo), f(hi)
    evals = [(lo, flo), (hi, fhi)]
    for s, v in evals:
        if abs(v - target) <= tol * target:
            return s, v, evals
    if not flo < target < fhi:
        best = min(evals, key=lambda sv: abs(sv[1] - target))
        return best[0], best[1], evals
    for _ in range(max_evals):
        mid = 0.5 * (lo + hi)
        v = f(mid)
        evals.append((mid, v))
        if abs(v - target) <= tol * target:
            return mid, v, evals
        if v < target:
            lo = mid
        else:
            hi = mid
    best = min(evals, key=lambda sv: abs(sv[1] - target))
    return best[0], best[1], evals


def count_leg_violations(rows, leg_min, leg_max, speed_max, dt):
    """Ticks whose leg setpoints leave [leg_min, leg_max] or move faster than speed_max."""
    bad, prev = 0, None
    for legs in rows:
        out = any(l < leg_min or l > leg_max for l in legs)
        fast = prev is not None and any(abs(a - b) / dt > speed_max for a, b in zip(legs, prev))
        bad += 1 if out or fast else 0
        prev = legs
    return bad


def self_test():
    # The classical-tuned bank-to-bank row published before this script
    # (errors fx..r, thresholds of the perception files: 0.06, 0.06, 0.15 m/s^2,
    # 2.0, 2.0, 1.6 deg/s) had combined 5.01.
    thr = [0.06, 0.06, 0.15] + [math.radians(x) for x in (2.0, 2.0, 1.6)]
    c = combined_error([0.034, 0.715, 0.353, 0.050, 0.006, 0.018], thr)
    assert abs(c - 5.01) < 0.01, c
    assert abs(combined_error([0.06] * 6, [0.06] * 6) - 1.0) < 1e-12
    assert abs(reduction(2.0, 1.7) - 0.15) < 1e-12
    s, v, ev = bisect_scale(lambda s: s * s, 0.49, 0.0, 1.0, 0.02)
    assert abs(v - 0.49) <= 0.02 * 0.49 and abs(s - 0.7) < 0.02, (s, v)
    s, v, ev = bisect_scale(lambda s: 0.5 * s, 0.8, 0.1, 1.0, 0.02)  # out of reach: the closest end
    assert s == 1.0 and v == 0.5
    # infinite past 0.6 (the limiter acts): the largest finite scale below the target
    s, v, ev = bisect_scale(lambda s: s if s < 0.6 else math.inf, 0.8, 0.05, 1.2, 0.02)
    assert 0.59 < s < 0.6 and v == s, (s, v)
    legs = [[1.0] * 6, [1.0] * 5 + [1.02], [1.0] * 5 + [1.2], [0.5] * 6]
    assert count_leg_violations(legs, 0.8, 1.15, 3.0, 0.01) == 2  # 1.2 out; the drop to 0.5 too fast
    print("compare_cueing self-test: 8 passed, 0 failed")


# --- files ------------------------------------------------------------------

def read_csv(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    reader = csv.reader(lines)
    header = next(reader)
    cols = {h: [] for h in header}
    for row in reader:
        for h, v in zip(header, row):
            cols[h].append(float(v))
    return cols


def declared_specific_force(path):
    with open(path) as f:
        for line in f:
            if not line.startswith("#"):
                break
            if "specific_force:" in line:
                return line.split("specific_force:")[1].strip().split()[0]
    return None


def make_roll_task(cybercue, out):
    """The seed's roll task: a closed-loop one-to-one run's phi, p its central difference."""
    work = tempfile.mkdtemp(prefix="rolltask-")
    run = os.path.join(work, "run.csv")
    subprocess.run([cybercue, "simulate", "--condition", "one-to-one", "--out", run], check=True,
                   stdout=subprocess.DEVNULL)
    cols = read_csv(run)
    t, phi = cols["t"], [math.radians(v) for v in cols["phi"]]  # the run CSV's angles are in degrees
    n = len(t)
    dt = (t[-1] - t[0]) / (n - 1)
    p = [(phi[min(k + 1, n - 1)] - phi[max(k - 1, 0)]) / ((min(k + 1, n - 1) - max(k - 1, 0)) * dt) for k in range(n)]
    with open(out, "w") as f:
        f.write("# The seed's roll task: the aircraft roll of a closed-loop one-to-one run, p its central\n")
        f.write("# difference (one-sided at the ends), made by\n")
        f.write("#   scripts/compare_cueing.py --make-roll-task " + os.path.relpath(out, ROOT) + "\n")
        f.write("# (cybercue simulate --condition one-to-one --out run.csv: its t and phi)\n")
        f.write("# specific_force: incremental\n")
        f.write("t,fx,fy,fz,p,q,r,phi,theta,psi\n")
        for k in range(n):
            f.write("%s,0,0,0,%r,0,0,%r,0,0\n" % (repr(t[k]), p[k], phi[k]))


def scaled_mpc_chain(mpc_file, scale, half_stroke, out):
    """Writes mpc_file with its limits scaled by `scale` (JSON) and paths made absolute."""
    import yaml  # python3-yaml (scripts/install-deps.sh)

    with open(mpc_file) as f:
        spec = yaml.safe_load(f)
    base = os.path.dirname(os.path.abspath(mpc_file))
    for key in ("platform", "perception"):
        spec[key] = os.path.normpath(os.path.join(base, spec[key]))
    ref = spec.get("reference", {})
    if "file" in ref:
        ref["file"] = os.path.normpath(os.path.join(base, ref["file"]))
    lim = spec.setdefault("limits", {})
    defaults = {"position": {"x": 0.4, "y": 0.4, "z": 0.3, "roll": 0.3, "pitch": 0.3, "yaw": 0.4},
                "velocity": {"x": 0.8, "y": 0.8, "z": 0.6, "roll": 0.5, "pitch": 0.5, "yaw": 0.5}}
    for key in ("position", "velocity"):
        lim[key] = {k: v * scale for k, v in {**defaults[key], **lim.get(key, {})}.items()}
    lim["tilt_angle"] = lim.get("tilt_angle", 0.3) * scale
    margin = lim.get("leg_margin", 0.05)
    lim["leg_margin"] = max(0.0, half_stroke - scale * (half_stroke - margin))
    with open(out, "w") as f:
        json.dump(spec, f, indent=1)
    return out


# --- cue --------------------------------------------------------------------

class Cue:
    def __init__(self, cybercue, work):
        self.cybercue, self.work, self.count = cybercue, work, 0

    def run(self, motion, washout, perception):
        self.count += 1
        out = os.path.join(self.work, "cue-%03d" % self.count)
        cmd = [self.cybercue, "cue", "--motion", motion, "--washout", washout, "--no-actuator", "--no-figures",
               "--perception", perception, "--out", out]
        if declared_specific_force(motion) is None:
            cmd[4:4] = ["--specific-force", "incremental"]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "cue.json")) as f:
            js = json.load(f)
        legs = js["legs"]
        cols = read_csv(os.path.join(out, "cue.csv"))
        rows = list(zip(*(cols["l%d" % i] for i in range(1, 7))))
        ax = js["axes"]
        res = {
            "error": [ax[a]["perceived_rms_difference"] for a in AXES],
            "correlation": [ax[a]["perceived_correlation"] for a in AXES],
            "threshold": [ax[a]["threshold"] for a in AXES],
            "stroke": max(legs["stroke_used"]),
            "limited": js["limited_ticks"],
            "violations": count_leg_violations(rows, legs["leg_min"], legs["leg_max"], legs["leg_speed_max"],
                                               js["settings"]["dt_s"]),
            "half_stroke": min(min(n - legs["leg_min"], legs["leg_max"] - n) for n in legs["neutral"]),
        }
        res["combined"] = combined_error(res["error"], res["threshold"])
        return res


def fmt_axis(e, c):
    cs = "–" if c is None else ("%.2f" % c).replace("-", "−")
    return "%.3f / %s" % (e, cs) if e >= 0.0005 else "0 / %s" % cs


def table_row(motion, perc, chain, r):
    cells = [fmt_axis(e, c) for e, c in zip(r["error"], r["correlation"])]
    return "| %s | %s | %s | %s | %.2f | %.2f | %d | %d |" % (motion, perc, chain, " | ".join(cells), r["combined"],
                                                            r["stroke"], r["limited"], r["violations"])


def verdict(motion, perc, c, m):
    """Per axis: the MPC's reduction of the error, or why the axis is not counted."""
    parts, fails = [], []
    for i, a in enumerate(AXES):
        e_c, e_m, thr = c["error"][i], m["error"][i], c["threshold"][i]
        if max(e_c, e_m) < NEGLIGIBLE * thr:
            parts.append("%s negl." % a)
            continue
        red = reduction(e_c, e_m)
        parts.append("%s %+.0f %%" % (a, -100 * red))
        if red < 0.15:
            fails.append(a)
    red = reduction(c["combined"], m["combined"])
    parts.append("combined %+.0f %%" % (-100 * red))
    if red < 0.15:
        fails.append("combined")
    for key, what in (("limited", "limiter ticks"), ("violations", "leg violations")):
        if m[key] > 0:
            fails.append("%d %s" % (m[key], what))
    stroke = "stroke %.2f against %.2f" % (m["stroke"], c["stroke"])
    return "%s, %s (%s): %s; %s" % (motion, perc, stroke, ", ".join(parts),
                                    "meets" if not fails else "not met: " + ", ".join(fails))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cybercue", default=os.path.join(ROOT, "build/bin/cybercue"))
    ap.add_argument("--mpc", default=os.path.join(ROOT, "config/washout/mpc.yaml"))
    ap.add_argument("--classical", default=os.path.join(ROOT, "config/washout/classical-tuned.yaml"))
    ap.add_argument("--motion", action="append", help="NAME=FILE (default: the motion set)")
    ap.add_argument("--perception", action="append", help="perception file (default: both shipped)")
    ap.add_argument("--reference", default=os.path.join(ROOT, "config/washout/eq1-no-motion.yaml"),
                    help="a third chain shown for scale (default: no motion at all; '' for none)")
    ap.add_argument("--no-equal-stroke", action="store_true", help="skip the equal-stroke MPC variant")
    ap.add_argument("--stroke-tol", type=float, default=0.02, help="relative (default 0.02)")
    ap.add_argument("--work", help="folder for cue's outputs and the scaled chains (default: a temp folder)")
    ap.add_argument("--json", help="also write every number to this JSON file")
    ap.add_argument("--make-roll-task", metavar="OUT", help="write the roll task's motion CSV and exit")
    ap.add_argument("--self-test", action="store_true", help="check this script's arithmetic and exit")
    args = ap.parse_args()
    if args.self_test:
        self_test()
        return
    if args.make_roll_task:
        make_roll_task(args.cybercue, args.make_roll_task)
        return
    motions = [tuple(m.split("=", 1)) for m in args.motion] if args.motion else DEFAULT_MOTIONS
    motions = [(n, f if os.path.isabs(f) else os.path.join(ROOT, f)) for n, f in motions]
    percs = args.perception or DEFAULT_PERCEPTION
    percs = [p if os.path.isabs(p) else os.path.join(ROOT, p) for p in percs]
    work = args.work or tempfile.mkdtemp(prefix="compare-cueing-")
    os.makedirs(work, exist_ok=True)
    cue = Cue(args.cybercue, work)
    header = ("| motion | perception | chain | fx | fy | fz | p | q | r | combined | stroke | limited | leg violations |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    lines, verdicts, record = [header], [], []
    for name, mfile in motions:
        # The poses do not depend on the perception file cue evaluates with:
        # the equal-stroke scale is found once per motion, with the first.
        c0 = cue.run(mfile, args.classical, percs[0])
        scaled = None
        if not args.no_equal_stroke:
            h = c0["half_stroke"]
            cache = {}

            def stroke(s):
                # A scale whose run drives the limiter is past what the MPC
                # may use (its target is 0 limiter ticks): beyond any stroke.
                path = os.path.join(work, "mpc-%s-s%.4f.yaml" % (name.replace(" ", "_"), s))
                cache[s] = cue.run(mfile, scaled_mpc_chain(args.mpc, s, h, path), percs[0])
                return cache[s]["stroke"] if cache[s]["limited"] == 0 else math.inf

            s, v, evals = bisect_scale(stroke, c0["stroke"], 0.05, 1.2, args.stroke_tol)
            scaled = (s, os.path.join(work, "mpc-%s-s%.4f.yaml" % (name.replace(" ", "_"), s)), evals)
        for perc in percs:
            pname = os.path.basename(perc).split("-")[0]
            c = c0 if perc == percs[0] else cue.run(mfile, args.classical, perc)
            m = cue.run(mfile, args.mpc, perc)
            rec = {"motion": name, "perception": pname, "classical": c, "mpc": m}
            if args.reference:
                z = cue.run(mfile, args.reference, perc)
                lines.append(table_row(name, pname, os.path.splitext(os.path.basename(args.reference))[0], z))
                rec["reference"] = z
            lines.append(table_row(name, pname, "classical-tuned", c))
            lines.append(table_row(name, pname, "mpc", m))
            if scaled:
                ms = cue.run(mfile, scaled[1], perc)
                lines.append(table_row(name, pname, "mpc × %.3f" % scaled[0], ms))
                rec["mpc_equal_stroke"] = dict(ms, scale=scaled[0], bisection=scaled[2])
                verdicts.append(verdict(name, pname, c, ms))
            else:
                verdicts.append(verdict(name, pname, c, m))
            record.append(rec)
    print("\n".join(lines))
    print()
    print("Per axis, the MPC%s against classical-tuned (negative: lower error; target -15 %%):" %
          ("" if args.no_equal_stroke else " at equal peak stroke"))
    for v in verdicts:
        print("- " + v)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(record, f, indent=1)


if __name__ == "__main__":
    main()
