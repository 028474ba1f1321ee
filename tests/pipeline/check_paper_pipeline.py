#!/usr/bin/python3
"""Runs `demix paper --quick --seeds 2` on a reduced case and checks its
outputs.

Usage: check_paper_pipeline.py DEMIX_BINARY OUTDIR

The reduced case: 300 particles, 0.3 s of settling, 0.6 s of stirring (the
bar moves 6 mm), two seeds: six runs in OUTDIR/mu<μ>/seed<k>/. It checks that
each run folder has every file with every documented column, all values
finite (NaN only where a size class is empty), that summary.json has the
documented keys and the seed 42 + k, that phase_locked.csv's one row (t = 0)
is the time series' first, that the two seeds start from different
packings, and that the study wrote every figure, report.html, claims.json
(every number as mean, ci95, n = 2; every claim with a verdict) and
sweep.json.

Then the same study with one seed (today's layout, OUTDIR_killed/mu<μ>/),
killed (SIGKILL to the whole process group) while its runs are under way,
one run's checkpoint deleted as if it had been killed before its first one;
continued by `demix paper` with the same options (what `make paper` does) and
stopped by a SIGINT; then resumed with `demix paper --resume` and no options:
every run's particles_final.csv and timeseries.csv are byte-identical to
those of seed 0 of the uninterrupted two-seed study (the same seed, 42), and
study.json's wall time is the sum of the three sessions'. Typed again on the
complete study, `demix paper` says so and changes nothing. Grown to two
seeds (`--resume --seeds 2`), it keeps its runs as seed 0, runs seed 1 only,
and is then the two-seed study: the same runs, claims.json and sweep.json.
"""
import csv
import json
import math
import os
import random
import shutil
import signal
import subprocess
import sys
import time

MEASURES = ("Pi_x,Pi_y,Pi_z,Pi,y_small,y_large,y_all,H_PB,Y_small,Y_large,Y_all,"
            "M_lacey,S_y,S_com,Z_pp,Z_pw,phi_bed")
TIMESERIES = ("t,kinetic_energy,rotational_energy,contacts,max_relative_overlap,bar_displacement,"
              + MEASURES).split(",")
PHASE_LOCKED = ("period,t,kinetic_energy,rotational_energy,contacts,bar_displacement,"
                + MEASURES).split(",")
FILES = {
    "particles_initial.csv": "id,radius,x,y,z,vx,vy,vz,wx,wy,wz",
    "particles_final.csv": "id,radius,x,y,z,vx,vy,vz,wx,wy,wz",
    "particles_t0.5.csv": "id,radius,x,y,z,vx,vy,vz,wx,wy,wz",
    "velocity_field_xy.csv": "x,y,vx,vy,count,vx_cg,vy_cg,vx_t,vy_t,occupancy",
    "velocity_field_xz.csv": "x,z,vx,vz,count,vx_cg,vz_cg,vx_t,vz_t,occupancy",
    "velocity_field_yz.csv": "y,z,vy,vz,count,vy_cg,vz_cg,vy_t,vz_t,occupancy",
    "trajectories.csv": "t,id,x,y,z",
    "radius_histogram.csv": "r_lo,r_hi,count",
}
SUMMARY_KEYS = ["scenario", "contact_time", "dt", "steps", "k_n", "k_t", "gamma_n", "gamma_t",
                "wall_seconds", "particle_steps_per_second", "max_relative_overlap",
                "mean_relative_overlap", "final_kinetic_energy", "preparation",
                "P_B", "P_B_x", "P_B_y", "P_B_z", "analysis", "phase_locked"]
FIGURES = ["fig2a_initial.png", "fig2b_trajectories.png", "fig2c_t190.png", "fig2d_final.png",
           "fig3_histogram.png", "fig4a_velocity_xy.png", "fig4b_velocity_xz.png",
           "fig4c_velocity_yz.png", "fig5_mean_height.png", "fig6_bed_height.png",
           "fig7_normalised_height.png", "fig8_mixing.png", "fig9_PB_vs_mu.png"]

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def check_csv(path, header):
    with open(path) as f:
        rows = list(csv.reader(f))
    check(rows and rows[0] == header, f"{path}: header {rows[0] if rows else None} != {header}")
    check(len(rows) > 1, f"{path}: no data rows")
    for n, row in enumerate(rows[1:], start=2):
        check(len(row) == len(header), f"{path}:{n}: {len(row)} fields")
        for name, value in zip(header, row):
            try:
                v = float(value)
            except ValueError:
                failures.append(f"{path}:{n}: {name} = {value!r} is not a number")
                continue
            check(math.isfinite(v), f"{path}:{n}: {name} = {value} is not finite")
    return rows


RUNS = ("mu0.2", "mu0.5", "mu0.8")
SEEDS = 2
VERDICTS = ("holds", "contradicted", "not resolved")
# The reduced case; checkpoints every 0.1 s of simulated time, so that a kill
# finds them in the preparation and in the production.
REDUCED = ["--quick", "--quiet",
           "--set", "particles.count=300", "--set", "simulation.duration=0.6",
           "--set", "output.snapshots=[0.5]", "--set", "preparation.min_time=0.3",
           "--set", "preparation.max_time=0.3", "--set", "output.checkpoint_interval=0.1"]


def read_bytes(path):
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError:
        return None


def demix_processes(folder):
    """Processes whose command line names `folder` (runs left behind)."""
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                if folder.encode() in f.read():
                    found.append(int(pid))
        except OSError:
            pass
    return found


def study_json(out):
    with open(os.path.join(out, "study.json")) as f:
        return json.load(f)


def kill_while_under_way(demix, out):
    """Session 1: a study killed (SIGKILL to the whole process group) while its
    runs are under way. Returns the state at the kill, the run to start again,
    the runs to resume with their particles_initial.csv's time, and how long
    the session ran."""
    rng = random.Random(7)
    state, restarted, initial, seconds = None, None, {}, 0.0
    for attempt in range(5):
        shutil.rmtree(out, ignore_errors=True)
        t0 = time.monotonic()
        p = subprocess.Popen([demix, "paper", "--out", out, *REDUCED], start_new_session=True)
        deadline = time.monotonic() + 120
        # Until every run has a checkpoint and two are in their production.
        while time.monotonic() < deadline and p.poll() is None and not (
                all(os.path.exists(os.path.join(out, m, "checkpoint.bin")) for m in RUNS)
                and sum(os.path.exists(os.path.join(out, m, "particles_initial.csv"))
                        for m in RUNS) >= 2):
            time.sleep(0.01)
        time.sleep(rng.uniform(0.0, 0.3))
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        seconds = time.monotonic() - t0
        state = {m: ("complete" if os.path.exists(os.path.join(out, m, "summary.json"))
                     else "checkpoint" if os.path.exists(os.path.join(out, m, "checkpoint.bin"))
                     else "nothing") for m in RUNS}
        # particles_initial.csv is written once, at the end of the preparation,
        # just before its checkpoint: a run resumed from that checkpoint or a
        # later one leaves it as it was. (A kill between the two resumes from
        # a checkpoint of the preparation, which writes it again.)
        initial = {}
        for m in RUNS:
            f = os.path.join(out, m, "particles_initial.csv")
            c = os.path.join(out, m, "checkpoint.bin")
            try:
                if state[m] == "checkpoint" and os.stat(c).st_mtime_ns >= os.stat(f).st_mtime_ns:
                    initial[m] = os.stat(f).st_mtime_ns
            except OSError:
                pass
        under_way = [m for m in RUNS if state[m] == "checkpoint"]
        # One run as if killed before its first checkpoint (the study starts
        # it again): the least advanced one; the others are resumed.
        if len(under_way) >= 2:
            restarted = min(under_way, key=lambda m: m in initial)
            initial.pop(restarted, None)
            if initial:
                return state, restarted, initial, seconds
    return state, None, {}, seconds


def stop_with_sigint(demix, out, restarted):
    """Session 2: `demix paper` with the study's options (what `make paper`
    does) continues it; a second one in the folder is refused meanwhile; a
    SIGINT to the study alone (not its group) stops it: exit 130, every run at
    a checkpoint, no run left behind. Returns how long the session ran."""
    t0 = time.monotonic()
    p = subprocess.Popen([demix, "paper", "--out", out, *REDUCED], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    checkpoint = os.path.join(out, restarted, "checkpoint.bin")
    while not os.path.exists(checkpoint) and p.poll() is None and time.monotonic() - t0 < 120:
        time.sleep(0.01)
    r = subprocess.run([demix, "paper", "--out", out, "--resume"], capture_output=True, text=True)
    check(r.returncode == 2 and "another demix process" in r.stderr and "demix paper" in r.stderr,
          f"a second demix paper in a busy folder: exit {r.returncode}: {r.stderr}")
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=300)
    seconds = time.monotonic() - t0
    check(p.returncode == 130, f"SIGINT to demix paper: exit {p.returncode}: {err}")
    check(f"demix paper --out {out} --resume" in err, f"SIGINT: no hint how to continue: {err}")
    check(study_json(out)["status"] == "stopped", "SIGINT: study.json does not say stopped")
    for m in RUNS:
        check(any(os.path.exists(os.path.join(out, m, f))
                  for f in ("checkpoint.bin", "summary.json")), f"SIGINT: {m} holds no checkpoint")
    check(not demix_processes(out), f"SIGINT: processes left running: {demix_processes(out)}")
    return seconds


def check_kill_and_resume(demix, reference):
    """A one-seed study killed, continued and stopped, then resumed without
    options: byte-identical to seed 0 of the uninterrupted two-seed one,
    study.json's wall time the sum of the sessions'; complete, it is left
    alone."""
    out = reference + "_killed"
    state, restarted, initial, t1 = kill_while_under_way(demix, out)
    check(restarted is not None, f"kill/resume: no moment found with runs under way ({state})")
    if restarted is None:
        return
    os.remove(os.path.join(out, restarted, "checkpoint.bin"))
    r = subprocess.run([demix, "paper", "--out", out, "--resume", "--set", "particles.count=301"],
                       capture_output=True, text=True)
    check(r.returncode == 2 and "particles.count=301" in r.stderr,
          f"--resume with a contradicting --set: exit {r.returncode}: {r.stderr}")
    t2 = stop_with_sigint(demix, out, restarted)
    t0 = time.monotonic()
    r = subprocess.run([demix, "paper", "--out", out, "--resume", "--quiet"])  # no options
    t3 = time.monotonic() - t0
    check(r.returncode == 0, f"demix paper --resume exited with {r.returncode} (state {state})")
    for m in RUNS:
        for f in ("particles_final.csv", "timeseries.csv"):
            a = read_bytes(os.path.join(reference, m, "seed0", f))
            b = read_bytes(os.path.join(out, m, f))
            check(a is not None and a == b,
                  f"kill/resume: {m}/{f} differs from the uninterrupted study "
                  f"({state[m]} at the kill{', restarted' if m == restarted else ''})")
    for m, mtime in initial.items():
        check(os.stat(os.path.join(out, m, "particles_initial.csv")).st_mtime_ns == mtime,
              f"kill/resume: {m} was started again, not resumed")
    check(os.path.isfile(os.path.join(out, "report.html")), "kill/resume: no report.html")
    study = study_json(out)
    # The killed session counts up to its last record (every 2 s), so up to
    # 2 s and a poll interval less; process start-up is not counted.
    total = t1 + t2 + t3
    check(study["status"] == "complete" and study["sessions"] == 3,
          f"study.json: status {study['status']}, {study['sessions']} sessions")
    check(total - 3.0 <= study["wall_seconds"] <= total + 0.5,
          f"study.json: wall_seconds {study['wall_seconds']:.2f}, sessions took {t1:.2f} + "
          f"{t2:.2f} + {t3:.2f} s")
    with open(os.path.join(out, "study.json"), "rb") as f:
        before = f.read()
    r = subprocess.run([demix, "paper", "--out", out, *REDUCED], capture_output=True, text=True)
    check(r.returncode == 0 and "the study is complete" in r.stdout
          and read_bytes(os.path.join(out, "study.json")) == before,
          f"a complete study again: exit {r.returncode}: {r.stdout} {r.stderr}")
    print(f"kill/resume: state at the kill {state}; {restarted} restarted, {sorted(initial)} "
          f"resumed; sessions {t1:.1f} + {t2:.1f} + {t3:.1f} s, study.json "
          f"{study['wall_seconds']:.1f} s")
    check_grown(demix, reference, out, study)
    shutil.rmtree(out, ignore_errors=True)


def untimed_sweep(out):
    """sweep.json without the measures that time the runs (wall seconds,
    rates, the thread tuner's switches), which differ from run to run."""
    timing = ("wall_seconds", "particle_steps_per_second", "thread_choice.switches")
    def strip(v):
        if isinstance(v, dict):
            return {k: strip(x) for k, x in v.items() if not k.endswith(timing)}
        if isinstance(v, list):
            return [strip(x) for x in v]
        return v
    with open(os.path.join(out, "sweep.json")) as f:
        return strip(json.load(f))


def check_grown(demix, reference, out, one_seed):
    """The complete one-seed study grown to two seeds (--resume --seeds 2):
    its runs move to seed0 untouched and only seed 1's run, and the study is
    then the uninterrupted two-seed one: the same runs, claims.json and
    sweep.json. Fewer seeds than the study's are refused."""
    finals = {m: os.stat(os.path.join(out, m, "particles_final.csv")).st_mtime_ns for m in RUNS}
    r = subprocess.run([demix, "paper", "--out", out, "--resume", "--seeds", str(SEEDS)],
                       capture_output=True, text=True)
    check(r.returncode == 0 and "from --seeds 1 to --seeds 2" in r.stdout
          and "3 of 6 runs to do" in r.stdout,
          f"--resume --seeds {SEEDS} on a one-seed study: exit {r.returncode}: {r.stdout} "
          f"{r.stderr}")
    for m in RUNS:
        check(not os.path.exists(os.path.join(out, m, "summary.json"))
              and not os.path.exists(os.path.join(out, m + ".seeds")),
              f"grown: {m} is not only the seeds' folders")
        check(os.stat(os.path.join(out, m, "seed0", "particles_final.csv")).st_mtime_ns
              == finals[m], f"grown: {m}'s run was run again, not kept")
        for k in range(SEEDS):
            for f in ("particles_final.csv", "timeseries.csv", "phase_locked.csv"):
                a = read_bytes(os.path.join(reference, m, f"seed{k}", f))
                b = read_bytes(os.path.join(out, m, f"seed{k}", f))
                check(a is not None and a == b, f"grown: {m}/seed{k}/{f} differs from the "
                                                f"two-seed study's")
            check(os.path.isfile(os.path.join(out, "logs", f"{m}_seed{k}.log")),
                  f"grown: no log {m}_seed{k}.log")
        with open(os.path.join(out, m, "seed0", "summary.json")) as f:
            moved = json.load(f)["scenario"]["output"]["dir"]
        check(os.path.abspath(moved) == os.path.abspath(os.path.join(out, m, "seed0")),
              f"grown: {m}/seed0/summary.json: output.dir {moved!r}")
    check(read_bytes(os.path.join(out, "claims.json"))
          == read_bytes(os.path.join(reference, "claims.json")),
          "grown: claims.json differs from the two-seed study's")
    check(untimed_sweep(out) == untimed_sweep(reference),
          "grown: sweep.json's runs and measures differ from the two-seed study's")
    study = study_json(out)
    check(study["options"]["seeds"] == SEEDS and study["sessions"] == one_seed["sessions"] + 1
          and len(study["runs"]) == 3 * SEEDS, f"grown: study.json {study['options']}")
    r = subprocess.run([demix, "paper", "--out", out, "--resume", "--seeds", "1"],
                       capture_output=True, text=True)
    check(r.returncode == 2 and "--seeds 1 (the study's: --seeds 2)" in r.stderr,
          f"fewer seeds than the study's: exit {r.returncode}: {r.stderr}")
    print(f"grown to {SEEDS} seeds: the runs kept, seed 1 run, claims.json as the two-seed "
          "study's")


def is_stat(v, n):
    return (isinstance(v, dict) and set(v) == {"mean", "ci95", "n"} and v["n"] == n
            and len(v["ci95"]) == 2 and (v["mean"] is None) == (v["ci95"][0] is None))


def stats_in(v, n):
    """Every number of a claims.json `measured` is {mean, ci95, n}."""
    if isinstance(v, dict) and "mean" in v:
        return is_stat(v, n) or v["n"] == 0
    if isinstance(v, dict):
        return all(stats_in(x, n) for x in v.values())
    if isinstance(v, list):
        return all(stats_in(x, n) for x in v)
    return not isinstance(v, (int, float)) or isinstance(v, bool)


def check_claims(out):
    with open(os.path.join(out, "claims.json")) as f:
        claims = json.load(f)
    check(claims["seeds"] == SEEDS and len(claims["runs"]) == 3 * SEEDS,
          f"claims.json: seeds {claims['seeds']}, {len(claims['runs'])} runs")
    check(len(claims["claims"]) == 9, "claims.json: not nine claims")
    for c in claims["claims"]:
        check(c["verdict"] in VERDICTS, f"{c['id']}: verdict {c['verdict']!r}")
        check(stats_in(c["measured"], SEEDS), f"{c['id']}: a measured number is not "
                                                f"{{mean, ci95, n = {SEEDS}}}: {c['measured']}")
        for t in c["tests"]:
            check(t["verdict"] in VERDICTS and t["n"] in (0, SEEDS),
                  f"{c['id']}: test {t}")
    with open(os.path.join(out, "report.html"), encoding="utf-8") as f:
        report = f.read()
    check("not resolved" in report or "holds" in report, "report.html: no verdicts")
    with open(os.path.join(out, "sweep.json")) as f:
        sweep = json.load(f)
    check(len(sweep["runs"]) == 3 * SEEDS and len(sweep["points"]) == 3
          and all(p["measures"]["P_B"]["n"] == SEEDS for p in sweep["points"]),
          f"sweep.json: {len(sweep['runs'])} runs, {len(sweep['points'])} points")


def check_run(out, mu, k):
    run = os.path.join(out, mu, f"seed{k}")
    rows = check_csv(os.path.join(run, "timeseries.csv"), TIMESERIES)
    check(len(rows) - 1 == 13, f"{run}: {len(rows) - 1} samples, expected 13 (t = 0, 0.05, ..., 0.6)")
    for name, header in FILES.items():
        check_csv(os.path.join(run, name), header.split(","))
    # The bar's period (20 s) is longer than the run: one phase-locked row, at
    # t = 0, the state of the time series' first row.
    locked = check_csv(os.path.join(run, "phase_locked.csv"), PHASE_LOCKED)
    check(len(locked) == 2, f"{run}/phase_locked.csv: {len(locked) - 1} rows, expected 1")
    if len(locked) == 2 and len(rows) > 1:
        first = dict(zip(TIMESERIES, rows[1]))
        differ = [c for c, v in zip(PHASE_LOCKED[1:], locked[1][1:]) if first.get(c) != v]
        check(not differ, f"{run}: phase_locked.csv's t = 0 row differs from timeseries.csv's "
              f"in {differ}")
    with open(os.path.join(run, "summary.json")) as f:
        summary = json.load(f)
    for key in SUMMARY_KEYS:
        check(key in summary, f"{run}/summary.json: no key {key}")
    sc = summary["scenario"]
    check(sc["material"]["friction"] == float(mu[2:]), f"{run}: wrong friction")
    check(sc["simulation"]["seed"] == 42 + k, f"{run}: seed {sc['simulation']['seed']}, not 42 + {k}")
    check(os.path.abspath(sc["output"]["dir"]) == os.path.abspath(run),
          f"{run}/summary.json: output.dir {sc['output']['dir']!r} is not the folder the run wrote")


def main():
    demix, out = sys.argv[1], sys.argv[2]
    shutil.rmtree(out, ignore_errors=True)
    args = [demix, "paper", "--out", out, "--seeds", str(SEEDS), *REDUCED]
    t0 = time.monotonic()
    r = subprocess.run(args)
    print(f"demix paper --seeds {SEEDS}: {time.monotonic() - t0:.1f} s")
    check(r.returncode == 0, f"demix paper exited with {r.returncode}")
    for mu in RUNS:
        check(not os.path.exists(os.path.join(out, mu, "summary.json")),
              f"{mu}: a run beside the seeds' folders")
        for k in range(SEEDS):
            check_run(out, mu, k)
        a, b = (read_bytes(os.path.join(out, mu, f"seed{k}", "particles_initial.csv"))
                for k in (0, 1))
        check(a and b and a != b, f"{mu}: the two seeds start from the same packing")
    for fig in FIGURES:
        p = os.path.join(out, "figures", fig)
        check(os.path.isfile(p) and os.path.getsize(p) > 1000, f"figure {fig} missing or empty")
    for f in ("report.html", "claims.json", "study.json", "sweep.json"):
        check(os.path.isfile(os.path.join(out, f)), f"{f} missing")
    if not failures:
        check_claims(out)
        study = study_json(out)
        check(study["options"]["seeds"] == SEEDS and len(study["runs"]) == 3 * SEEDS,
              f"study.json: {study['options']}")
    if not failures:
        check_kill_and_resume(demix, out)
    if failures:
        print("\n".join(failures[:30]))
        print(f"{len(failures)} failure(s)")
        return 1
    print("pipeline ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
