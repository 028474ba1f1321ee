#!/usr/bin/python3
"""`demix sweep` through the real binary, on tests/sweep/small.toml (120
spheres, 0.3 s of stirring).

Usage: check_sweep.py DEMIX_BINARY WORKDIR SOURCE_DIR

1. Bad grids exit 2 with a message naming the key, and run nothing: no
   folder is left behind (an empty list, no '=', an unknown key, a wrong type,
   a value out of range, a key varied twice, a key both varied and --set,
   simulation.seed varied with --seeds 2, no --vary, no scenario).
2. Two friction values × 2 seeds: four runs in DIR/material.friction=<μ>/
   seed<k>/ with simulation.seed 7 + k; sweep.json lists them (values, seed,
   folder, the scalar measures of their summary.json) and gives each point's
   mean, ci95 and n = 2 of every measure, checked here against the runs'
   summaries with t(0.975, 1) = 12.7062047361747; a figure of each measure.
3. The same sweep one run at a time (--jobs 1), killed (SIGKILL to its
   process group) when a run is complete and another under way, continued by
   `demix sweep --out DIR --resume`: the complete runs are kept (their
   summary.json untouched), the others resumed or started; every run's
   particles_final.csv and timeseries.csv are byte-identical to those of the
   uninterrupted sweep. Typed again, it says the sweep is complete.
"""
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time

T_975_1 = 12.706204736174707  # Student's t, 97.5 % quantile, 1 degree of freedom
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def sweep(*args, timeout=600):
    return subprocess.run([DEMIX, "sweep", *args], capture_output=True, text=True,
                          timeout=timeout)


def read_bytes(path):
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError:
        return None


def check_bad_grids():
    out = os.path.join(WORK, "bad")
    cases = [
        (["--vary", "material.friction="], "empty value"),
        (["--vary", "material.friction"], "expected section.key=v1,v2"),
        (["--vary", "material.nosuch=1,2"], "material.nosuch"),
        (["--vary", "material.friction=0.2,abc"], "must be a number"),
        (["--vary", "material.friction=0.2,-1"], "material.friction"),
        (["--vary", "material.friction=0.2", "--vary", "material.friction=0.5"], "varied twice"),
        (["--vary", "material.friction=0.2,0.5", "--set", "material.friction=0.3"],
         "also varied"),
        (["--vary", "simulation.seed=1,2", "--seeds", "2"], "--seeds"),
        ([], "nothing to vary"),
    ]
    for args, needle in cases:
        r = sweep(SCENARIO, *args, "--out", out)
        err = r.stderr.strip()
        check(r.returncode == 2 and needle in err and len(err.splitlines()) <= 2,
              f"bad grid {args}: exit {r.returncode}, {err!r} (expected exit 2 naming {needle!r})")
        check(not os.path.exists(out), f"bad grid {args}: {out} was created")
        print(f"bad grid {' '.join(args)}: {err}")
    r = sweep("--vary", "material.friction=0.2,0.5", "--out", out)
    check(r.returncode == 2 and "no scenario" in r.stderr, f"no scenario: {r.stderr}")


GRID = ["--vary", "material.friction=0.2,0.8", "--seeds", "2", "--quiet"]
RUNS = [f"material.friction={mu}/seed{k}" for mu in ("0.2", "0.8") for k in (0, 1)]


def check_sweep_json(out):
    with open(os.path.join(out, "sweep.json")) as f:
        sw = json.load(f)
    check(sorted(r["folder"] for r in sw["runs"]) == sorted(RUNS),
          f"sweep.json runs: {[r['folder'] for r in sw['runs']]}")
    check(sw["vary"] == [{"key": "material.friction", "values": [0.2, 0.8]}],
          f"sweep.json vary: {sw['vary']}")
    summaries = {}
    for r in sw["runs"]:
        with open(os.path.join(out, r["folder"], "summary.json")) as f:
            s = json.load(f)
        summaries[r["folder"]] = s
        k = int(r["folder"][-1])
        check(r["seed"] == 7 + k and s["scenario"]["simulation"]["seed"] == 7 + k,
              f"{r['folder']}: seed {r['seed']}, not 7 + {k}")
        check(r["complete"] and r["exit_code"] == 0, f"{r['folder']}: {r}")
        check(r["summary"]["P_B"] == s["P_B"] and r["summary"]["preparation.time"]
              == s["preparation"]["time"], f"{r['folder']}: measures differ from summary.json")
        check(abs(r["values"]["material.friction"] - s["scenario"]["material"]["friction"])
              < 1e-12, f"{r['folder']}: values {r['values']}")
    check(len(sw["points"]) == 2, f"sweep.json: {len(sw['points'])} points")
    for p in sw["points"]:
        mu = p["values"]["material.friction"]
        for m in ("P_B", "max_relative_overlap", "final_kinetic_energy", "neighbor_rebuilds"):
            xs = [summaries[f"material.friction={mu:g}/seed{k}"][m] for k in (0, 1)]
            mean = (xs[0] + xs[1]) / 2
            half = T_975_1 * abs(xs[0] - xs[1]) / math.sqrt(2) / math.sqrt(2)
            got = p["measures"][m]
            check(got["n"] == 2 and math.isclose(got["mean"], mean, rel_tol=1e-12)
                  and math.isclose(got["ci95"][0], mean - half, rel_tol=1e-9, abs_tol=1e-300)
                  and math.isclose(got["ci95"][1], mean + half, rel_tol=1e-9, abs_tol=1e-300),
                  f"point {mu}, {m}: {got}, expected mean {mean} ± {half}")
    for m in sw["measures"]:
        name = f"sweep_{m}_vs_material.friction.png"
        path = os.path.join(out, "figures", name)
        check(os.path.isfile(path) and os.path.getsize(path) > 1000, f"figure {name} missing")
    return sw


def kill_while_under_way(out):
    """The sweep one run at a time, SIGKILLed when a run is complete and the
    next has a checkpoint; returns the complete runs' summary.json times."""
    for attempt in range(5):
        shutil.rmtree(out, ignore_errors=True)
        p = subprocess.Popen([DEMIX, "sweep", SCENARIO, *GRID, "--jobs", "1", "--out", out],
                             start_new_session=True)
        deadline = time.monotonic() + 300
        done = lambda: [r for r in RUNS  # noqa: E731
                        if os.path.exists(os.path.join(out, r, "summary.json"))]
        under_way = lambda: [r for r in RUNS  # noqa: E731
                             if os.path.exists(os.path.join(out, r, "checkpoint.bin"))]
        while time.monotonic() < deadline and p.poll() is None and not (done() and under_way()):
            time.sleep(0.01)
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        complete = {r: os.stat(os.path.join(out, r, "summary.json")).st_mtime_ns
                    for r in done()}
        if complete and len(complete) < len(RUNS) and under_way():
            return complete, under_way()
    return None, None


def check_kill_and_resume(reference):
    out = os.path.join(WORK, "killed")
    complete, under_way = kill_while_under_way(out)
    check(complete is not None, "kill: no moment with a run complete and one under way")
    if complete is None:
        return
    with open(os.path.join(out, "study.json")) as f:
        study = json.load(f)
    check(study["status"] == "running" and study["schedule"]["jobs"] == 1,
          f"killed: study.json {study['status']}, {study['schedule']}")
    r = sweep("--out", out, "--resume", "--quiet")
    check(r.returncode == 0, f"--resume: exit {r.returncode}: {r.stderr}")
    for run, mtime in complete.items():
        check(os.stat(os.path.join(out, run, "summary.json")).st_mtime_ns == mtime,
              f"resume: the complete run {run} was run again")
    for run in RUNS:
        for f in ("particles_final.csv", "timeseries.csv"):
            a = read_bytes(os.path.join(reference, run, f))
            b = read_bytes(os.path.join(out, run, f))
            check(a is not None and a == b, f"kill/resume: {run}/{f} differs from the "
                                            "uninterrupted sweep")
    with open(os.path.join(out, "study.json")) as f:
        study = json.load(f)
    check(study["status"] == "complete" and study["sessions"] == 2,
          f"resumed: study.json {study['status']}, {study['sessions']} sessions")
    check_sweep_json(out)
    r = sweep(SCENARIO, *GRID, "--out", out)
    check(r.returncode == 0 and "complete" in r.stdout, f"complete sweep again: {r.stdout}")
    r = sweep(SCENARIO, "--vary", "material.friction=0.2,0.5", "--out", out)
    check(r.returncode == 2 and "--vary material.friction=0.2,0.5" in r.stderr
          and "--resume" in r.stderr, f"another grid in the folder: {r.stderr}")
    print(f"kill/resume: {sorted(complete)} complete at the kill and kept, {under_way} under "
          "way, resumed: identical")


def main():
    global DEMIX, WORK, SCENARIO
    DEMIX, WORK, source = (os.path.abspath(a) for a in sys.argv[1:4])
    SCENARIO = os.path.join(source, "tests", "sweep", "small.toml")
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    check_bad_grids()
    reference = os.path.join(WORK, "reference")
    t0 = time.monotonic()
    r = sweep(SCENARIO, *GRID, "--out", reference)
    print(f"sweep of 4 runs: {time.monotonic() - t0:.1f} s")
    check(r.returncode == 0, f"demix sweep: exit {r.returncode}: {r.stderr}")
    if not failures:
        check_sweep_json(reference)
    if not failures:
        check_kill_and_resume(reference)
    if failures:
        print(f"{len(failures)} failure(s)")
        return 1
    print("sweep ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
