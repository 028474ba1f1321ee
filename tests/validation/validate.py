#!/usr/bin/python3
"""The validation suite: runs each case of cases.py as a real scenario, with
`demix run` (outputs: particles_final.csv, timeseries.csv) or, where per-step
values are needed (peak overlap and force, contact duration), with
demix_trace, measures, and compares with the expected values.

  validate.py --list
  validate.py --demix DEMIX --trace DEMIX_TRACE --work DIR --case NAME
  validate.py --demix DEMIX --trace DEMIX_TRACE --work DIR --all [--markdown FILE]

--markdown writes docs/validation.md: the table of every case, expected
against measured, the rebound at every contact phase (demix_trace
--restitution-table, against restitution_phases_before.csv) and the Hertz
restitution calibration table (demix_trace --hertz-table). Exit status 1 if
a check fails.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tomllib
from types import SimpleNamespace

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import cases  # noqa: E402

CASE_DIR = os.path.join(HERE, "cases")


# ---- the scenario as the case sees it (file + overrides) ----

def load_scenario(case):
    with open(os.path.join(CASE_DIR, case.scenario), "rb") as f:
        doc = tomllib.load(f)
    for s in case.sets:
        key, value = s.split("=", 1)
        try:
            v = tomllib.loads("v = " + value)["v"]
        except tomllib.TOMLDecodeError:
            v = value
        node = doc
        parts = key.split(".")
        for part in parts[:-1]:
            node = node.setdefault(part, {})
        node[parts[-1]] = v
    particles = []  # from the particle file, if the scenario has one
    if "file" in doc.get("particles", {}):
        with open(os.path.join(CASE_DIR, doc["particles"]["file"])) as f:
            particles = [{k: (int(v) if k == "id" else float(v)) for k, v in row.items()}
                         for row in csv.DictReader(f)]
        particles.sort(key=lambda p: p["id"])
    return SimpleNamespace(material=doc.get("material", {}), contact=doc.get("contact", {}),
                           gravity=doc.get("simulation", {}).get("gravity", [0, -9.81, 0]),
                           particles=particles, doc=doc)


# ---- running ----

def read_csv(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    rows = list(csv.DictReader(lines))
    return [{k: float(v) for k, v in r.items()} for r in rows]


def particle_rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def run_once(case, args, out, extra_sets=()):
    os.makedirs(out, exist_ok=True)
    scenario = os.path.join(CASE_DIR, case.scenario)
    sets = [a for s in list(case.sets) + list(extra_sets) for a in ("--set", s)]
    if case.tool == "run":
        cmd = [args.demix, "run", scenario, "--out", out, "--overwrite", "--quiet"] + sets
    else:
        cmd = [args.trace, scenario, os.path.join(out, "trace.csv")] + sets
    # One sphere or two: one thread (OpenMP's barriers cost more than the work,
    # and far more on a loaded machine).
    env = dict(os.environ, OMP_NUM_THREADS="1")
    res = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if res.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({res.returncode}):\n{res.stderr}")
    if case.tool == "run":
        return SimpleNamespace(
            initial=sorted(read_csv(os.path.join(out, "particles_initial.csv")), key=lambda r: r["id"]),
            final=sorted(read_csv(os.path.join(out, "particles_final.csv")), key=lambda r: r["id"]),
            series=read_csv(os.path.join(out, "timeseries.csv")),
            dt=read_json(os.path.join(out, "summary.json"))["dt"])
    trace = os.path.join(out, "trace.csv")
    with open(trace) as f:
        dt = float(f.readline().split("=")[1].split()[0])
    return SimpleNamespace(trace=read_csv(trace), dt=dt)


def read_json(path):
    import json
    with open(path) as f:
        return json.load(f)


def run_case(case, sc, args):
    """Runs the case; with case.phases = N > 1, N times, the first contact
    delayed by k/N of a time step (k = 0 .. N-1): every particle starts where
    its free flight had it k dt / N earlier."""
    out = os.path.join(args.work, case.name)
    results = [run_once(case, args, out)]
    if case.phases == 1:
        return results
    rows = particle_rows(os.path.join(CASE_DIR, sc.doc["particles"]["file"]))
    for k in range(1, case.phases):
        delay = k * results[0].dt / case.phases
        shifted = os.path.join(out, f"particles_phase{k}.csv")
        with open(shifted, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            for r in rows:
                r = dict(r)
                for c in "xyz":
                    r[c] = repr(float(r[c]) - float(r["v" + c]) * delay)
                w.writerow(r)
        results.append(run_once(case, args, os.path.join(out, f"phase{k}"),
                                [f"particles.file={shifted}"]))
    return results


# ---- measurements ----

def peak(ts, ys):
    """The largest value, refined by the parabola through it and its neighbours."""
    k = max(range(len(ys)), key=lambda i: ys[i])
    if k == 0 or k == len(ys) - 1:
        return ys[k]
    y0, y1, y2 = ys[k - 1], ys[k], ys[k + 1]
    den = y0 - 2.0 * y1 + y2
    return y1 if den == 0 else y1 - 0.125 * (y2 - y0) ** 2 / den


def crossings(ts, ys):
    """Times where ys changes sign, by linear interpolation."""
    out = []
    for k in range(1, len(ys)):
        if (ys[k - 1] <= 0.0) != (ys[k] <= 0.0):
            out.append(ts[k - 1] + (ts[k] - ts[k - 1]) * (0.0 - ys[k - 1]) / (ys[k] - ys[k - 1]))
    return out


def measure(name, result, sc):
    if hasattr(result, "trace"):
        tr = result.trace
        ts = [r["t"] for r in tr]
        if name == "max_overlap":
            return peak(ts, [r["overlap"] for r in tr])
        if name == "max_force":
            return peak(ts, [r["normal_force"] for r in tr])
        if name == "contact_time":
            c = crossings(ts, [r["overlap"] for r in tr])
            if len(c) != 2:
                raise RuntimeError(f"expected one contact, found {len(c)} overlap sign changes")
            return c[1] - c[0]
        if name == "restitution_pair":  # equal spheres, symmetric: from the first one
            return -tr[-1]["vx"] / tr[0]["vx"]
        if name == "restitution_wall":
            return -tr[-1]["vy"] / tr[0]["vy"]
    else:
        i, f = result.initial, result.final
        if name == "restitution_pair":
            return (f[1]["vx"] - f[0]["vx"]) / (i[0]["vx"] - i[1]["vx"])
        if name == "restitution_wall":
            return -f[0]["vy"] / i[0]["vy"]
        if name == "energy_ratio":
            s = result.series
            return (s[-1]["kinetic_energy"] + s[-1]["rotational_energy"]) / (
                s[0]["kinetic_energy"] + s[0]["rotational_energy"])
        if name == "median_speed":
            speeds = sorted(math.sqrt(r["vx"] ** 2 + r["vy"] ** 2 + r["vz"] ** 2) for r in f)
            return speeds[len(speeds) // 2]
        if name.startswith("rolling_"):
            return rolling(result, sc)[name]
    raise KeyError(f"no measurement {name} for this tool")


def rolling(result, sc):
    """Speed from the kinetic energy, v = sqrt(2 KE / m): a straight line while
    sliding, then a plateau. The start of rolling is where they meet."""
    p = sc.particles[0]
    m = cases.sphere_mass(p["radius"], sc.material["density"])
    ts = [r["t"] for r in result.series]
    vs = [math.sqrt(2.0 * r["kinetic_energy"] / m) for r in result.series]
    n = len(vs)
    v_end = sum(vs[int(0.7 * n):]) / len(vs[int(0.7 * n):])
    v0 = vs[0]
    sliding = [(t, v) for t, v in zip(ts, vs) if t > 0.005 and v > v_end + 0.2 * (v0 - v_end)]
    k = len(sliding)
    mt = sum(t for t, _ in sliding) / k
    mv = sum(v for _, v in sliding) / k
    slope = sum((t - mt) * (v - mv) for t, v in sliding) / sum((t - mt) ** 2 for t, _ in sliding)
    intercept = mv - slope * mt
    return {"rolling_deceleration": -slope, "rolling_time": (intercept - v_end) / -slope,
            "rolling_speed_ratio": v_end / p["vx"]}


# ---- checking and reporting ----

def check_case(case, args):
    sc = load_scenario(case)
    results = run_case(case, sc, args)
    rows = []
    for c in case.checks(sc):
        values = [measure(c.measure, r, sc) for r in results]
        if c.aggregate == "mean":
            got = sum(values) / len(values)
        else:  # the worst of the runs
            got = max(values, key=lambda v: abs(v - c.expected))
        err = abs(got - c.expected) if c.absolute else abs(got - c.expected) / abs(c.expected)
        rows.append(SimpleNamespace(check=c, measured=got, error=err, ok=err <= c.tolerance))
    return rows


def fmt(x):
    return f"{x:.6g}"


def phase_markdown(rows, before):
    """The rebound at every contact phase, before and after (issue 9, section 2)."""
    old = {tuple(r[k] for k in KEY): r for r in before}
    out = ["", "## Restitution at every contact phase", "",
           "A head-on pair of 10 mm spheres (rho = 700 kg/m^3, E = 1e7 Pa, nu = 0.3) closing at "
           "1 m/s and one sphere onto a wall at 1 m/s, frictionless, the first touch at 8 positions "
           "within a step ((k + 1/2)/8, k = 0 .. 7), the velocities taken once the contact has been "
           "over for 10 steps. hooke: the peers' k_n = 5000 N/m, gamma_n = 795.776 1/s (e = 0.5 for "
           "the pair, 0.366 on a wall; gamma_n = 0 for e = 1); hertz_mindlin: impact_velocity = 1 "
           "m/s. dt = auto, or t_c/20 of the collision forced, the 8 phases then run at t_c/20, "
           "/20.25, /20.5 and /20.75 (32 collisions) so that the release, too, falls anywhere in a "
           "step (at exactly t_c/20 it falls where the touch did). The error is against the "
           "continuous law's e for this collision; the target is 0.005 for every collision, 1e-4 for "
           "an elastic one (tests/scenario/restitution_phases_test.cpp). Before: main at 9228b44 "
           "(`tests/validation/restitution_phases_before.csv`); after: this build, "
           "`demix_trace --restitution-table 8`.", "",
           "| law | integrator | collision | e | dt | t_c / dt | worst error, before | worst error, "
           "after | mean error, before | mean error, after |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        b = old.get(tuple(r[k] for k in KEY), {})
        out.append(f"| {r['law']} | {r['integrator']} | {r['collision']} | {r['restitution']} | "
                   f"{r['dt']} | {float(r['tc_over_dt']):.1f} | {b.get('worst_error', '')} | "
                   f"{r['worst_error']} | {b.get('mean_error', '')} | {r['mean_error']} |")
    return out


KEY = ("law", "integrator", "collision", "restitution", "dt")


def read_table(text):
    return list(csv.DictReader(l for l in text.splitlines() if not l.startswith("#")))


def markdown(results, hertz_table, phase_table, phase_before):
    out = ["# Validation", "",
           "Generated by `tests/validation/validate.py --all --markdown docs/validation.md` "
           "(the CMake target `validation_doc` runs it); do not edit by hand. Each case is a "
           "scenario in `tests/validation/cases/`, run by `demix run` or, for per-step values "
           "(peak overlap and force, contact duration), by `demix_trace`, which sets the run up "
           "through the same library calls. The expected values and their sources are in "
           "`tests/validation/cases.py`; `make test` runs every case (CTest label `validation`). "
           "Peaks are refined by a parabola through the largest sample and its neighbours, "
           "contact durations by linear interpolation of the overlap's sign changes. Where a case "
           "says \"of N contact phases\", it was run N times with the first contact delayed by "
           "k/N of a time step (k = 0 .. N-1), and the row gives the mean or the worst of the N "
           "values: a contact's force jumps or kinks at first touch and at release, so the result "
           "depends on where these fall between two steps, which the laws' edge corrections take "
           "into account (docs/contact-laws.md, \"The steps in which a contact starts or ends\"). "
           "Error is relative unless the tolerance is marked abs.", "",
           "| Case | Quantity | Expected | Measured | Error | Tolerance | Pass | Source |",
           "|---|---|---|---|---|---|---|---|"]
    for case, rows in results:
        for r in rows:
            c = r.check
            unit = f" {c.unit}" if c.unit else ""
            tol = f"{c.tolerance:g} abs" if c.absolute else f"{100 * c.tolerance:g} %"
            err = f"{r.error:.2g}" if c.absolute else f"{100 * r.error:.2g} %"
            quantity = c.quantity
            if case.phases > 1:
                quantity += f" ({c.aggregate} of {case.phases} contact phases)"
            out.append(f"| {case.title} | {quantity} | {fmt(c.expected)}{unit} | "
                       f"{fmt(r.measured)}{unit} | {err} | {tol} | {'yes' if r.ok else '**NO**'} | "
                       f"{c.source} |")
    out += phase_markdown(phase_table, phase_before)
    out += ["", "## Hertz damping and restitution", "",
            "The hertz_mindlin law sets its damping ratio zeta_n from the requested "
            "restitution by integrating its own dimensionless collision, clamp at zero force "
            "included (`src/demix/contact/hertz_calibration.hpp`). The usual closed form "
            "zeta = sqrt(5/6) |ln e| / sqrt(ln^2 e + pi^2) (Tsuji et al. 1992; LIGGGHTS, EDEM) "
            "is exact for the law without the clamp and gives a larger e with it. "
            "From `demix_trace --hertz-table`:", "",
            "| requested e | zeta_n (demix) | zeta of the closed form | e it gives, clamped "
            "| e it gives, unclamped | t_c / T (demix) |",
            "|---|---|---|---|---|---|"]
    for row in hertz_table:
        out.append("| " + " | ".join(row) + " |")
    out.append("")
    out.append("T = L / v0 with L = (m* v0^2 / K)^(2/5), K = (4/3) E* sqrt(R*); t_c is the time "
               "the force is positive.")
    # The mesh bodies' tests are C++ tests of the suite; their section is kept
    # beside this script, with the figures they print.
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "mesh_bodies.md")) as f:
        out += [""] + f.read().rstrip("\n").split("\n")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--demix")
    ap.add_argument("--trace")
    ap.add_argument("--work", default="validation-work")
    ap.add_argument("--case")
    ap.add_argument("--all", action="store_true")
    ap.add_argument("--markdown")
    args = ap.parse_args()
    if args.list:
        print("\n".join(c.name for c in cases.CASES))
        return 0
    chosen = [c for c in cases.CASES if args.all or c.name == args.case]
    if not chosen:
        print(f"no case {args.case}", file=sys.stderr)
        return 2
    failed = 0
    results = []
    for case in chosen:
        rows = check_case(case, args)
        results.append((case, rows))
        for r in rows:
            c = r.check
            status = "ok  " if r.ok else "FAIL"
            print(f"{status} {case.name}: {c.quantity}: expected {fmt(c.expected)}, measured "
                  f"{fmt(r.measured)} (error {r.error:.3g}, tolerance {c.tolerance:g}"
                  f"{' abs' if c.absolute else ''})")
            failed += not r.ok
    if args.markdown:
        res = subprocess.run([args.trace, "--hertz-table"], capture_output=True, text=True, check=True)
        table = [l.split(",") for l in res.stdout.strip().splitlines()[1:]]
        env = dict(os.environ, OMP_NUM_THREADS="1")
        phases = subprocess.run([args.trace, "--restitution-table", "8"], capture_output=True,
                                text=True, check=True, env=env)
        with open(os.path.join(HERE, "restitution_phases_before.csv")) as f:
            before = read_table(f.read())
        with open(args.markdown, "w") as f:
            f.write(markdown(results, table, read_table(phases.stdout), before))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
