#!/usr/bin/env python3
"""Envelope sweep of the A1 in simulation (issue 9): the plant's unmodelled
joint damping, Coulomb friction, rotor inertia, trunk mass, payload, ground
friction and command latency, against the default controller.

  scripts/sweep.py --sim build/rel/simbody_demo/quadctl_sim \
      [--design pairs|lhs|factorial|random|corner] [--levels 3] [--samples 50] [--seed 1] \
      [--corners] [--scenarios turn,gaits,push] [--duration S] \
      [--durations turn=8,gaits=12,push=4.6] [-j 2] [--out build/sweep] \
      [-- extra quadctl_sim args]

Designs
  pairs   every pair of axes on a LEVELS x LEVELS grid over the envelope, the
          other axes at the realistic preset's values: gives the survival
          plot over each pair of axes (OUT/pairs.png)
  lhs     SAMPLES points of a Latin hypercube over the whole envelope
          (seeded): every axis moves at every point, each axis's range is
          cut into SAMPLES strata with one point in each, so every pair plot
          shows SAMPLES points spread over that pair's square. The design
          that fits a CPU budget: the sweep in docs/robustness.md.
  factorial  the two-level fractional factorial 2^(7-3) over the box's
          corners, resolution IV: damping, Coulomb, rotor inertia and
          trunk mass in all 16 low/high combinations; payload's sign is
          the product of the first three axes' signs (low = -1, high =
          +1), mu's of the 2nd-4th, latency's of the 1st, 3rd and 4th.
          16 points, every one a corner of the envelope, both extreme
          corners among them, each pair of axes at its 4 corners 4 times
  random  SAMPLES points uniform over the whole envelope (seeded)
  corner  the two extreme corners (everything low, everything high): the
          short CI check
--corners adds those two corners to any design.
Each grid point runs every scenario in its own process; a point passes when
every scenario's gates pass (targets met, no fall, no QP failure, no
safe-mode tick). The pass fraction, a table of failures and OUT/sweep.json
are written (OUT/pairs.png for every design but corner). Runs whose
metrics.json already exists are not run again (--rerun forces them): an
interrupted sweep resumes. A full pairs sweep is hours of CPU on the realistic plant (its
rotor bodies make it ~8x slower than ideal): run it off CI.
"""
import argparse
import concurrent.futures as cf
import itertools
import json
import os
import random
import subprocess
import sys

# name: (quadctl_sim option, low, high, realistic preset value)
AXES = {
    "damping": ("--damping", 0.0, 2.5, 1.5),            # N m s/rad
    "coulomb": ("--coulomb", 0.0, 0.35, 0.25),          # N m
    "rotor_inertia": ("--rotor-inertia", 0.0, 0.015, 0.01),  # kg m^2 (reflected)
    "trunk_mass_scale": ("--trunk-mass-scale", 0.75, 1.20, 0.85),
    "payload": ("--payload", 0.0, 3.0, 0.0),             # kg, 3 cm off centre at the high end
    "mu": ("--mu", 0.5, 1.0, 1.0),                        # ground friction
    "latency": ("--latency", 0, 2, 0),                    # ticks
}


# The gated figures reported with their worst value over the sweep (the
# thresholds are scenarios.hpp's / gates.hpp's, copied for the report only:
# pass / fail is the simulator's).
MARGINS = [
    ("turn", "rms_forward_speed_error_mps", 0.10),
    ("turn", "rms_yaw_rate_error_radps", 0.15),
    ("turn", "est_velocity_rms_error_mps", 0.10),
    ("gaits", "max_height_error_m", 0.04),
    ("gaits", "est_velocity_rms_error_mps", 0.10),
    ("push", "return_distance_m", 0.15),
]


def median(xs):
    xs = sorted(xs)
    n = len(xs)
    return xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])


def args_for(point):
    out = []
    for k, v in point.items():
        opt = AXES[k][0]
        out += [opt, str(int(round(v))) if k == "latency" else f"{v:.6g}"]
        if k == "payload" and v > 0:
            off = 0.03 * v / AXES["payload"][2]
            out += ["--payload-x", f"{off:.4f}", "--payload-y", f"{off:.4f}"]
    return out


def levels(lo, hi, n):
    return [lo + (hi - lo) * i / (n - 1) for i in range(n)] if n > 1 else [lo]


def design(a):
    nominal = {k: v[3] for k, v in AXES.items()}
    pts = []
    if a.design == "corner":
        pts = [{k: v[1] for k, v in AXES.items()}, {k: v[2] for k, v in AXES.items()}]
    elif a.design == "lhs":
        rng = random.Random(a.seed)
        n = a.samples
        cols = {}
        for k, v in AXES.items():
            strata = list(range(n))
            rng.shuffle(strata)
            cols[k] = [v[1] + (v[2] - v[1]) * (s + rng.random()) / n for s in strata]
        pts = [{k: cols[k][i] for k in AXES} for i in range(n)]
    elif a.design == "factorial":
        names = list(AXES)  # damping, coulomb, rotor_inertia, trunk_mass_scale, payload, mu, latency
        for signs in itertools.product((-1, 1), repeat=4):
            a_, b_, c_, d_ = signs
            full = list(signs) + [a_ * b_ * c_, b_ * c_ * d_, a_ * c_ * d_]  # E=ABC, F=BCD, G=ACD
            pts.append({k: AXES[k][1] if x < 0 else AXES[k][2] for k, x in zip(names, full)})
    elif a.design == "random":
        rng = random.Random(a.seed)
        pts = [{k: rng.uniform(v[1], v[2]) for k, v in AXES.items()} for _ in range(a.samples)]
    else:
        seen = set()
        for x, y in itertools.combinations(AXES, 2):
            for vx in levels(AXES[x][1], AXES[x][2], a.levels):
                for vy in levels(AXES[y][1], AXES[y][2], a.levels):
                    p = dict(nominal)
                    p[x], p[y] = vx, vy
                    key = tuple(sorted(p.items()))
                    if key not in seen:
                        seen.add(key)
                        pts.append(p)
    if a.corners and a.design not in ("corner", "factorial"):  # first: the hardest, and the quickest answer
        pts = [{k: v[1] for k, v in AXES.items()}, {k: v[2] for k, v in AXES.items()}] + pts
    for p in pts:  # the plant takes whole ticks of latency
        p["latency"] = float(int(round(p["latency"])))
    return pts


def durations(a):
    """Per-scenario durations: --durations turn=8,gaits=12 (then --duration for the rest)."""
    d = {}
    for item in filter(None, a.durations.split(",")):
        k, v = item.split("=")
        d[k.strip()] = float(v)
    return d


def metric(a, idx, scenario, key):
    try:
        with open(os.path.join(a.out, f"p{idx:04d}_{scenario}", "metrics.json")) as f:
            v = json.load(f).get(key)
        return float(v) if v is not None else None
    except (OSError, ValueError):
        return None


def run_one(a, idx, point, scenario, extra):
    d = os.path.join(a.out, f"p{idx:04d}_{scenario}")
    cmd = [a.sim, "--no-plots", "--quiet", "--plant", "realistic", "--scenario", scenario, "--out", d]
    dur = durations(a).get(scenario, a.duration)
    if dur:
        cmd += ["--duration", str(dur)]
    cmd += args_for(point) + extra
    have = os.path.exists(os.path.join(d, "metrics.json"))
    if a.report_only and not have:
        return None, ["not run"]
    if a.rerun or not have:
        subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        with open(os.path.join(d, "metrics.json")) as f:
            m = json.load(f)
        return bool(m["pass"]), m.get("failures", [])
    except (OSError, ValueError, KeyError):
        return False, [f"no metrics ({' '.join(cmd)})"]


def plot_pairs(a, pts, passed):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no pairs.png")
        return
    names = list(AXES)
    n = len(names)
    fig, axs = plt.subplots(n - 1, n - 1, figsize=(2.2 * (n - 1), 2.2 * (n - 1)), squeeze=False)
    for i in range(1, n):
        for j in range(n - 1):
            ax = axs[i - 1][j]
            if j >= i:
                ax.axis("off")
                continue
            x, y = names[j], names[i]
            # Failures large and on top (zorder): in a factorial design four
            # points share each corner of a pair's square.
            for p, ok in zip(pts, passed):
                ax.scatter(p[x], p[y], c="tab:green" if ok else "tab:red", s=18 if ok else 60,
                           marker="o" if ok else "x", zorder=1 if ok else 3)
            if i == n - 1:
                ax.set_xlabel(x, fontsize=7)
            if j == 0:
                ax.set_ylabel(y, fontsize=7)
            ax.tick_params(labelsize=6)
    fig.suptitle("survival over each pair of plant axes (green: every scenario passed; red x: a point failed)")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "pairs.png"), dpi=90)


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--design", choices=["pairs", "lhs", "factorial", "random", "corner"], default="pairs")
    ap.add_argument("--levels", type=int, default=3)
    ap.add_argument("--samples", type=int, default=50)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--scenarios", default="turn,gaits,push")
    ap.add_argument("--duration", type=float, default=0.0, help="override every scenario's duration (s)")
    ap.add_argument("--durations", default="", help="per scenario, e.g. gaits=12,push=4.6 (s)")
    ap.add_argument("--corners", action="store_true", help="add the two extreme corners to the design")
    ap.add_argument("--rerun", action="store_true", help="run again even where metrics.json exists")
    ap.add_argument("--report-only", action="store_true",
                    help="run nothing: report (and plot) the points whose every scenario has a metrics.json")
    ap.add_argument("-j", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--out", default="build/sweep")
    ap.add_argument("--min-pass", type=float, default=0.0, help="exit 1 below this pass fraction")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    pts = design(a)
    scen = a.scenarios.split(",")
    print(f"{len(pts)} points x {len(scen)} scenarios, -j {a.j}")
    res = {}
    with cf.ThreadPoolExecutor(max_workers=a.j) as ex:
        fut = {ex.submit(run_one, a, i, p, s, extra): (i, s) for i, p in enumerate(pts) for s in scen}
        for n_done, f in enumerate(cf.as_completed(fut), 1):
            res[fut[f]] = f.result()
            i, s = fut[f]
            if res[fut[f]][0] is not None:
                print(f"[{n_done}/{len(fut)}] p{i:04d} {s}: {'pass' if res[fut[f]][0] else 'FAIL ' + '; '.join(res[fut[f]][1])}",
                      flush=True)
    # Points with a scenario not run (--report-only on an interrupted sweep) are left out.
    complete = [i for i in range(len(pts)) if all(res[(i, s)][0] is not None for s in scen)]
    if len(complete) < len(pts):
        print(f"{len(pts) - len(complete)} of {len(pts)} points incomplete: left out")
    idx = {i: k for k, i in enumerate(complete)}
    pts = [pts[i] for i in complete]
    res = {(idx[i], s): v for (i, s), v in res.items() if i in idx}
    passed, rows = [], []
    for i, p in enumerate(pts):
        ok = all(res[(i, s)][0] for s in scen)
        passed.append(ok)
        rows.append({"id": f"p{complete[i]:04d}", "point": p, "pass": ok, "scenarios": {s: {"pass": res[(i, s)][0], "failures": res[(i, s)][1]} for s in scen}})
        if not ok:
            bad = [f"{s}: {'; '.join(res[(i, s)][1]) or 'failed'}" for s in scen if not res[(i, s)][0]]
            print("FAIL " + " ".join(f"{k}={v:.3g}" for k, v in p.items()) + " | " + " | ".join(bad))
    print("worst value over the points (gate):")
    for sc, key, gate in MARGINS:
        if sc not in scen:
            continue
        vals = [(metric(a, complete[i], sc, key), complete[i]) for i in range(len(pts))]
        vals = [(v, i) for v, i in vals if v is not None]
        if vals:
            v, i = max(vals)
            print(f"  {sc} {key}: {v:.4g} at p{i:04d} (gate {gate}); median {median([x for x, _ in vals]):.4g}")
    frac = sum(passed) / len(passed) if passed else 0.0
    print(f"passed {sum(passed)}/{len(passed)} points ({100 * frac:.1f} %)")
    with open(os.path.join(a.out, "sweep.json"), "w") as f:
        json.dump({"design": a.design, "axes": AXES, "extra_args": extra, "pass_fraction": frac, "points": rows}, f, indent=1)
    if a.design != "corner":
        plot_pairs(a, pts, passed)
    return 0 if frac >= a.min_pass else 1


if __name__ == "__main__":
    sys.exit(main())
