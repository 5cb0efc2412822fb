#!/usr/bin/env python3
"""First-fall impulse of the A1 in simulation: bisection over the impulse of
one 0.1 s push (quadctl_sim --kick MODE DIRECTION IMPULSE), per mode and
direction, each run a separate process.

  scripts/push_margin.py --sim build/rel/simbody_demo/quadctl_sim \
      [--modes stand,trot,walk] [--dirs left,right,front,back] \
      [--lo 0] [--hi 40] [--tol 1] [-j 2] [--out build/push_margin] [-- extra quadctl_sim args]

"Survives" means the run's gates pass (no fall, no QP failure, no safe-mode
tick, no non-finite command). The result is the bracket [survived, fell]
after bisection, written to OUT/push_margin.json and printed as a table.
Modes: stand, trot (in place), walk (trot at 0.5 m/s).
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
            return bool(json.load(f)["pass"])
    except (OSError, ValueError, KeyError):
        raise RuntimeError(f"no metrics from: {' '.join(cmd)}")


def bisect(sim, out, mode, direction, lo, hi, tol, extra):
    if not survives(sim, out, mode, direction, lo, extra):
        return (None, lo)
    if survives(sim, out, mode, direction, hi, extra):
        return (hi, None)
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if survives(sim, out, mode, direction, mid, extra):
            lo = mid
        else:
            hi = mid
    return (lo, hi)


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
    ap.add_argument("--lo", type=float, default=0.0)
    ap.add_argument("--hi", type=float, default=40.0)
    ap.add_argument("--tol", type=float, default=1.0)
    ap.add_argument("-j", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--out", default="build/push_margin")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    jobs = [(m, d) for m in a.modes.split(",") for d in a.dirs.split(",")]
    res = {}
    with cf.ThreadPoolExecutor(max_workers=a.j) as ex:
        fut = {ex.submit(bisect, a.sim, a.out, m, d, a.lo, a.hi, a.tol, extra): (m, d) for m, d in jobs}
        for f in cf.as_completed(fut):
            res[fut[f]] = f.result()
    table = []
    print(f"{'mode':6} {'direction':9} {'survived N s':>12} {'fell N s':>9}")
    for m, d in jobs:
        s, fl = res[(m, d)]
        table.append({"mode": m, "direction": d, "survived": s, "fell": fl})
        print(f"{m:6} {d:9} {'-' if s is None else f'{s:.1f}':>12} {'-' if fl is None else f'{fl:.1f}':>9}")
    with open(os.path.join(a.out, "push_margin.json"), "w") as f:
        json.dump({"extra_args": extra, "tol": a.tol, "results": table}, f, indent=1)


if __name__ == "__main__":
    main()
