#!/usr/bin/env python3
"""Records a JSBSim flight as a `cybercue cue` motion CSV (total convention).

JSBSim's c172x (the pip wheel's aircraft) is trimmed in level flight at 100 kt,
4000 ft, then flown headless (no network output, as fast as it runs) by a
simple pilot: PD loops on bank and pitch angle to a fixed schedule of
manoeuvres (a left turn, a reversal into a right turn, a climb at full
throttle, a push-over with the throttle back, a climbing turn, level flight).
Every 0.01 s frame writes what JSBSim's Python API reports
(`accelerations/a-pilot-*-ft_sec2` in m/s^2, `velocities/p,q,r-rad_sec`,
`attitude/phi,theta,psi-rad`, psi unwrapped) as one row of the motion file,
the same properties tests/host/data/jsbsim_fgnetfdm.py records.

  build/pyenv/bin/python scripts/record_jsbsim_flight.py --out config/tune/jsbsim-c172-manoeuvres.csv
"""
import argparse
import math
import os
import sys
import tempfile

import jsbsim

FT = 0.3048
DEG = math.pi / 180.0

# (start s, bank deg, pitch deg relative to trim, throttle 0..1 or None = trim)
SCHEDULE = [
    (0.0, 0.0, 0.0, None),
    (5.0, -30.0, 1.0, None),  # left turn
    (20.0, 30.0, 1.0, None),  # reversal into a right turn
    (35.0, 0.0, 0.0, None),  # wings level
    (45.0, 0.0, 6.0, 1.0),  # climb at full throttle
    (55.0, 0.0, -4.0, 0.35),  # push over, throttle back
    (65.0, 20.0, 3.0, None),  # climbing right turn
    (80.0, 0.0, 0.0, None),  # level
]
SMOOTH_S = 2.5  # s: each change of target is a raised-cosine ramp of this length


def target(t, trim_theta, trim_throttle):
    """Bank (rad), pitch (rad) and throttle at time t: the schedule, ramped."""
    segs = [(start, (bank * DEG, pitch * DEG, trim_throttle if thr is None else thr))
            for start, bank, pitch, thr in SCHEDULE]
    i = max(j for j, (start, _) in enumerate(segs) if start <= t)
    prev = segs[i - 1][1] if i > 0 else segs[0][1]
    s = min(1.0, (t - segs[i][0]) / SMOOTH_S)
    w = 0.5 - 0.5 * math.cos(math.pi * s)
    bank, pitch, thr = (a + w * (b - a) for a, b in zip(prev, segs[i][1]))
    return bank, trim_theta + pitch, thr


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="the motion CSV to write")
    ap.add_argument("--seconds", type=float, default=90.0, help="flight time after trim (default 90)")
    args = ap.parse_args()
    out = os.path.abspath(args.out)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # before the chdir below
    work = tempfile.mkdtemp()
    os.chdir(work)  # JSBSim's own files, if any, land here
    fdm = jsbsim.FGFDMExec(None)
    fdm.set_debug_level(0)
    if not fdm.load_model("c172x"):
        sys.exit("jsbsim: cannot load c172x")
    fdm.set_dt(0.01)
    fdm["ic/vt-kts"] = 100.0
    fdm["ic/h-sl-ft"] = 4000.0
    fdm["ic/psi-true-deg"] = 200.0
    fdm["ic/gamma-deg"] = 0.0
    fdm["propulsion/set-running"] = -1
    fdm.run_ic()
    fdm["fcs/mixture-cmd-norm"] = 1.0
    fdm["fcs/throttle-cmd-norm"] = 0.7
    fdm.do_trim(1)  # full trim, level flight
    trim_theta = fdm["attitude/theta-rad"]
    trim_throttle = fdm["fcs/throttle-cmd-norm"]
    names = ["accelerations/a-pilot-x-ft_sec2", "accelerations/a-pilot-y-ft_sec2", "accelerations/a-pilot-z-ft_sec2",
             "velocities/p-rad_sec", "velocities/q-rad_sec", "velocities/r-rad_sec",
             "attitude/phi-rad", "attitude/theta-rad", "attitude/psi-rad"]
    rows = []
    t0 = fdm.get_sim_time()
    psi_prev, psi_turns = None, 0.0
    n = int(round(args.seconds / 0.01)) + 1
    bank_int = 0.0  # the bank loop's integral (rad s): no standing bank error
    for k in range(n):
        t = k * 0.01
        bank_c, pitch_c, thr = target(t, trim_theta, trim_throttle)
        phi, theta = fdm["attitude/phi-rad"], fdm["attitude/theta-rad"]
        p, q = fdm["velocities/p-rad_sec"], fdm["velocities/q-rad_sec"]
        bank_int += 0.01 * (bank_c - phi)
        fdm["fcs/aileron-cmd-norm"] = max(-1.0, min(1.0, 1.5 * (bank_c - phi) + 0.1 * bank_int - 0.5 * p))
        fdm["fcs/elevator-cmd-norm"] = max(-1.0, min(1.0, -(3.0 * (pitch_c - theta) - 0.8 * q)))
        fdm["fcs/rudder-cmd-norm"] = max(-1.0, min(1.0, -0.5 * fdm["aero/beta-rad"] * 10.0))
        fdm["fcs/throttle-cmd-norm"] = thr
        v = [fdm[name] for name in names]
        psi = v[8]
        if psi_prev is not None:
            d = psi - psi_prev
            psi_turns += -2 * math.pi if d > math.pi else (2 * math.pi if d < -math.pi else 0.0)
        psi_prev = psi
        rows.append([t, v[0] * FT, v[1] * FT, v[2] * FT] + v[3:8] + [psi + psi_turns])
        if not fdm.run():
            sys.exit("jsbsim: the run stopped at t = %.2f s" % (fdm.get_sim_time() - t0))
    with open(out, "w") as f:
        f.write("# A JSBSim 1.3.3 flight (c172x, trimmed at 100 kt, 4000 ft; turns, reversal, climb, push-over,\n")
        f.write("# climbing turn), one row per 0.01 s frame, recorded by\n")
        f.write("#   build/pyenv/bin/python scripts/record_jsbsim_flight.py --out " + os.path.relpath(out, root) + "\n")
        f.write("# specific_force: total\n")
        f.write("t,fx,fy,fz,p,q,r,phi,theta,psi\n")
        for r in rows:
            f.write("%.2f," % r[0] + ",".join("%.6g" % x for x in r[1:]) + "\n")


if __name__ == "__main__":
    main()
