#!/usr/bin/python3
"""The paper's measures through the real binary, for every size distribution
(issue 9): equal spheres, two radii, three radii, a uniform distribution, a
particle file with one particle and one with two. Each case runs `demix run`
with the analysis on (the default) and checks:

- the run succeeds and summary.json's "analysis" names the size-class rule,
  the classes and their particle counts, and every undefined measure;
- a measure named undefined is NaN in every row of timeseries.csv, every other
  one is finite;
- ⟨y_small⟩, ⟨y_large⟩ and ⟨y_all⟩ of the first row are the means over
  particles_initial.csv of the particles of each class (the same state);
- P_B_x, P_B_y, P_B_z and P_B of summary.json are the square roots of the time
  means of Π_x², Π_y², Π_z² and Π² in timeseries.csv, the trapezoid rule over
  the sample times (docs/analysis.md, Eqs. 8-9);
- radius_histogram.csv counts every particle, and trajectories.csv follows
  min(3, N) particles.

    run_distributions.py --list
    run_distributions.py --demix BUILD/demix --work DIR --case NAME
"""

import argparse
import csv
import json
import math
import os
import subprocess
import sys

BOX = (0.06, 0.1, 0.06)
BASE = f"""[simulation]
duration = 0.2
seed = 3
[domain]
size = [{BOX[0]}, {BOX[1]}, {BOX[2]}]
walls = ["x-", "x+", "y-", "z-", "z+"]
[output]
sample_interval = 0.01
"""


def grid_particles(radii):
    """Spheres of the given radii (at most 6 mm) on a grid in the box, 15 mm
    apart horizontally and 20 mm between layers (no overlaps), falling."""
    per_row, spacing, layer_height = 4, 0.015, 0.02
    rows = []
    for k, r in enumerate(radii):
        i, j, layer = k % per_row, (k // per_row) % per_row, k // (per_row * per_row)
        x = spacing * (i + 0.5)
        z = spacing * (j + 0.5)
        y = 0.01 + layer_height * layer + 0.002 * (k % 3)
        rows.append((k + 1, r, x, y, z, 0.01 * ((k % 5) - 2), 0.0, 0.01 * ((k % 7) - 3)))
    return rows


# name: (particles section, particle file rows or None, expected rule,
#        expected (small, large) counts or None)
def cases():
    binary = [0.003 if k % 3 else 0.005 for k in range(36)]
    # 3, 3.5 and 6 mm: the middle species lies in the lowest 20 % of the range
    # ([3, 3.6] mm), so the paper's rule would call it small; by species it is not.
    ternary = [(0.003, 0.0035, 0.006)[k % 3] for k in range(36)]
    return {
        "one_radius": ("count = 40\nradius = 0.005\n", None, "none", None),
        "two_radii": ('file = "particles.csv"\n', grid_particles(binary), "species",
                      (24, 12)),
        "three_radii": ('file = "particles.csv"\n', grid_particles(ternary), "species",
                        (12, 12)),
        "uniform": ('count = 60\nradius = { distribution = "uniform", min = 0.003, '
                    'max = 0.006 }\n', None, "range_fraction", None),
        "one_particle": ('file = "particles.csv"\n', grid_particles([0.005]), "none", None),
        "two_particles": ('file = "particles.csv"\n', grid_particles([0.006, 0.004]), "species",
                          (1, 1)),
    }


failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [{k: float(v) for k, v in r.items()} for r in rows]


def trapezoid_mean(t, y):
    """(1/(t_N - t_0)) ∫ y dt by the trapezoid rule; one sample: y_0."""
    if len(t) == 1:
        return y[0]
    area = sum(0.5 * (t[k + 1] - t[k]) * (y[k] + y[k + 1]) for k in range(len(t) - 1))
    return area / (t[-1] - t[0])


def close(a, b, rel):
    return a == b or abs(a - b) <= rel * max(abs(a), abs(b))


def run_case(name, demix, work):
    section, rows, rule, counts = cases()[name]
    out = os.path.join(work, name)
    os.makedirs(out, exist_ok=True)
    if rows is not None:
        with open(os.path.join(out, "particles.csv"), "w") as f:
            f.write("id,radius,x,y,z,vx,vy,vz,wx,wy,wz\n")
            for r in rows:
                f.write(",".join(repr(v) for v in r) + ",0,0,0\n")
    scenario = os.path.join(out, "case.toml")
    with open(scenario, "w") as f:
        f.write(BASE + "[particles]\n" + section)
    run_dir = os.path.join(out, "run")
    res = subprocess.run([demix, "run", scenario, "--out", run_dir, "--overwrite", "--quiet"],
                         capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    check(res.returncode == 0, f"{name}: demix run exits 0 (got {res.returncode}): {res.stderr}")
    if res.returncode != 0:
        return
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    initial = read_csv(os.path.join(run_dir, "particles_initial.csv"))
    series = read_csv(os.path.join(run_dir, "timeseries.csv"))
    check_classes(name, summary, initial, series, rule, counts)
    check_pb(name, summary, series)
    check_files(name, run_dir, initial)


def check_classes(name, summary, initial, series, rule, counts):
    a = summary.get("analysis", {})
    classes = a.get("size_classes", {})
    check(classes.get("rule") == rule, f"{name}: rule {rule} (got {classes})")
    radii = sorted({p["radius"] for p in initial})
    check(classes.get("distinct_radii") == len(radii),
          f"{name}: {len(radii)} distinct radii (got {classes.get('distinct_radii')})")
    undefined = a.get("undefined", {})
    members = {}
    for cls in ("small", "large"):
        c = classes.get(cls)
        if rule == "none":
            check(c is None, f"{name}: no {cls} class (got {c})")
            members[cls] = []
            continue
        members[cls] = [p for p in initial if c["r_min"] <= p["radius"] <= c["r_max"]]
        check(c["particles"] == len(members[cls]),
              f"{name}: {cls} class counts {len(members[cls])} particles (got {c['particles']})")
        if rule == "species":
            want = radii[0] if cls == "small" else radii[-1]
            check(c["r_min"] == c["r_max"] == want, f"{name}: {cls} class is r = {want} ({c})")
    if counts:
        check((len(members["small"]), len(members["large"])) == counts,
              f"{name}: small and large classes of {counts} particles")
    first = series[0]
    for cls in ("small", "large", "all"):
        group = initial if cls == "all" else members[cls]
        cols = (f"y_{cls}", f"Y_{cls}")
        if not group:
            for col in cols:
                check(col in undefined, f"{name}: summary.json names {col} undefined ({undefined})")
                check(all(math.isnan(r[col]) for r in series), f"{name}: {col} is NaN in every row")
            continue
        for col in cols:
            check(col not in undefined, f"{name}: {col} is not named undefined")
            check(all(math.isfinite(r[col]) for r in series), f"{name}: {col} finite in every row")
        mean = sum(p["y"] for p in group) / len(group)
        # Sums of at most 60 terms in another order: 1e-12 is a wide bound.
        check(close(first[f"y_{cls}"], mean, 1e-12),
              f"{name}: y_{cls} at t = 0 is the mean over particles_initial.csv "
              f"({first[f'y_{cls}']} vs {mean})")
    for col in ("Pi", "H_PB", "Y_all"):
        check(all(math.isfinite(r[col]) for r in series), f"{name}: {col} finite in every row")


def check_pb(name, summary, series):
    # t is written with 12 significant digits: the sample intervals (0.01 s)
    # are known to ~1e-13 s, a relative 1e-11; 1e-9 leaves a wide margin and
    # is far below the difference between the trapezoid rule and a plain mean
    # of the samples (~1e-2 for these runs, whose Π changes as the bed falls).
    t = [r["t"] for r in series]
    total = 0.0
    for k in ("x", "y", "z"):
        mean_sq = trapezoid_mean(t, [r[f"Pi_{k}"] ** 2 for r in series])
        total += summary[f"P_B_{k}"] ** 2
        check(close(summary[f"P_B_{k}"] ** 2, mean_sq, 1e-9),
              f"{name}: P_B_{k}^2 = time mean of Pi_{k}^2 "
              f"({summary[f'P_B_{k}'] ** 2} vs {mean_sq})")
    mean_sq = trapezoid_mean(t, [r["Pi"] ** 2 for r in series])
    check(close(summary["P_B"] ** 2, mean_sq, 1e-9),
          f"{name}: P_B^2 = time mean of Pi^2 ({summary['P_B'] ** 2} vs {mean_sq})")
    check(close(summary["P_B"] ** 2, total, 1e-12), f"{name}: P_B^2 = sum of P_B_k^2")


def check_files(name, run_dir, initial):
    n = len(initial)
    hist = read_csv(os.path.join(run_dir, "radius_histogram.csv"))
    check(sum(r["count"] for r in hist) == n, f"{name}: the histogram counts all {n} particles")
    radii = {p["radius"] for p in initial}
    if len(radii) == 1:
        r = radii.pop()
        check(len(hist) == 1 and hist[0]["r_lo"] == hist[0]["r_hi"] == r,
              f"{name}: one radius, one histogram bin [{r}, {r}] ({hist})")
    tracks = read_csv(os.path.join(run_dir, "trajectories.csv"))
    followed = {r["id"] for r in tracks}
    check(len(followed) == min(3, n), f"{name}: {min(3, n)} particles followed ({followed})")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--demix")
    ap.add_argument("--work")
    ap.add_argument("--case")
    args = ap.parse_args()
    if args.list:
        print("\n".join(cases()))
        return 0
    run_case(args.case, args.demix, args.work)
    if failures:
        print(f"{args.case}: {len(failures)} check(s) failed")
        return 1
    print(f"{args.case}: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
