#!/usr/bin/env python3
"""First-fall impulse of the A1 in simulation: the smallest impulse of one
0.1 s push (quadctl_sim --kick MODE DIRECTION IMPULSE) that makes it fall,
per mode and direction, each run a separate process.

  scripts/push_margin.py --sim build/rel/simbody_demo/quadctl_sim \
      [--modes stand,trot,walk] [--dirs left,right,front,back] \
      [--lo 4] [--hi 40] [--step 2] [-j 2] [--out build/push_margin] [-- extra quadctl_sim args]

"Survives" means no fall, no QP failure, no safe-mode tick and no
non-finite command (the estimator's RMS gates of the scenarios are not
applied: they measure the estimate, not survival). Survival is not monotonic in the impulse (in
trot, where in the gait cycle the kick lands matters: a 20 N s side kick
can fell the A1 while 30 N s does not), so this is a scan upwards from
LO in steps of STEP, not a bisection: the first impulse that fails is the
margin. Written to OUT/push_margin.json and printed as a table. Modes:
stand, trot (in place), walk (trot at 0.5 m/s).
"""
import argparse
import concurrent.futures as cf
import json
import os
import subprocess
import sys


def survives(sim, out, mode, direction, impulse, extra):
    d = os.path.join(out, f"{mode}_{direction}_{impulse:.2f}")
    cmd = [sim, "--no-plots", "--quiet", "--kick", mode, direction, f"{impulse:.4f}", "--out", d] + extra
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        with open(os.path.join(d, "metrics.json")) as f:
            m = json.load(f)
        # Survival, not the estimator's accuracy under the kick (the
        # scenario gates also hold the Pipeline's estimate to RMS limits).
        return (not m["fell"] and m["safe_mode_ticks"] == 0 and m["qp_failures"] == 0
                and m["non_finite_commands"] == 0)
    except (OSError, ValueError, KeyError):
        raise RuntimeError(f"no metrics from: {' '.join(cmd)}")


def scan(sim, out, mode, direction, lo, hi, step, extra):
    """(largest impulse survived below the first fall, first fall); None: none."""
    last_ok = None
    x = lo
    while x <= hi + 1e-9:
        if not survives(sim, out, mode, direction, x, extra):
            return (last_ok, x)
        last_ok = x
        x += step
    return (last_ok, None)


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--modes", default="stand,trot,walk")
    ap.add_argument("--dirs", default="left,right,front,back")
    ap.add_argument("--lo", type=float, default=4.0)
    ap.add_argument("--hi", type=float, default=40.0)
    ap.add_argument("--step", type=float, default=2.0)
    ap.add_argument("-j", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--out", default="build/push_margin")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    jobs = [(m, d) for m in a.modes.split(",") for d in a.dirs.split(",")]
    res = {}
    with cf.ThreadPoolExecutor(max_workers=a.j) as ex:
        fut = {ex.submit(scan, a.sim, a.out, m, d, a.lo, a.hi, a.step, extra): (m, d) for m, d in jobs}
        for f in cf.as_completed(fut):
            res[fut[f]] = f.result()
    table = []
    print(f"{'mode':6} {'direction':9} {'survived N s':>12} {'first fall N s':>15}")
    for m, d in jobs:
        s, fl = res[(m, d)]
        table.append({"mode": m, "direction": d, "survived": s, "fell": fl})
        print(f"{m:6} {d:9} {'-' if s is None else f'{s:.1f}':>12} {'-' if fl is None else f'{fl:.1f}':>15}")
    with open(os.path.join(a.out, "push_margin.json"), "w") as f:
        json.dump({"extra_args": extra, "lo": a.lo, "step": a.step, "results": table}, f, indent=1)


if __name__ == "__main__":
    main()
