#!/usr/bin/python3
"""Runs over MPI ranks give the bytes of a serial run.

usage: check_ranks.py DEMIX MPIRUN WORKDIR serial
       check_ranks.py DEMIX MPIRUN WORKDIR identical RANKS THREADS
       check_ranks.py DEMIX MPIRUN WORKDIR resume
       check_ranks.py DEMIX MPIRUN WORKDIR drum
       check_ranks.py DEMIX MPIRUN WORKDIR validate
       check_ranks.py DEMIX MPIRUN WORKDIR stopped

serial      the reference: scenarios/paper.toml, 0.3 s of stirring (SETS), serially,
            one thread (WORKDIR/serial), and again with two threads, which
            must give the same bytes
identical   the same run under mpirun -np RANKS with THREADS threads per
            rank: every output byte-identical to the reference's, and
            summary.json's measures equal; summary.json reports the ranks and
            threads. 3 ranks balance their particles (neighbor.rebalance_by),
            and report new cuts (particles crossed the boundaries and
            migrated at the rebuilds until the ranks were unbalanced); the
            others balance their measured time, with cuts that differ from
            run to run
resume      the run under 2 ranks, once it has written a checkpoint of the
            production: a resume beside its ranks is refused (exit 2, the
            folder is claimed); then killed (SIGKILL, every process) and
            resumed under 3 ranks: byte-identical to the reference
drum        scenarios/drum.toml (a rotating STL mesh), reduced (DRUM_SETS),
            serially and under 2 ranks: every output byte-identical
refused     under mpirun -np 3, a run whose particles cannot be placed and
            a resume of a folder without a checkpoint exit 2 with the error
            once (rank 0 sets the run up and speaks for it; the others wait
            for its word and stop), and a resume of a complete run says so
            once
validate    demix validate --ranks N (1-4) reports the decomposition of the
            run's start: its counts of particles and ghosts per rank are
            those of the placed particles (particles_initial.csv of a run
            without settling) in the boxes it prints
stopped     runs that stop early under ranks: a blow-up under 3 ranks exits
            3 once, naming a particle, at the serial run's time, with no
            summary.json; a SIGTERM to rank 0 of a run under 2 ranks exits
            143 with the resume hint once, and the run resumed under 3 ranks
            is byte-identical to the reference

The paper's run as issue 12 names it (`--set simulation.duration=0.3`):
its own preparation (1.0 s: the bed falls from its random placement
through every cut and settles) and 0.3 s of stirring, 101 816 steps and
1 936 list rebuilds, each a migration, 33 of them with new cuts on 3 ranks
balancing their particles (100-380 on 2 and 4 oversubscribed ranks
balancing their time), and a sample every 0.05 s of the production (each
gathers the whole system on rank 0). The matrix takes about 3.5 minutes on
two cores.
"""
import csv
import filecmp
import math
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "..", "..", "scenarios", "paper.toml")
DRUM = os.path.join(HERE, "..", "..", "scenarios", "drum.toml")
# Issue 12's check as it is written: the paper's scenario, its own settling,
# then 0.3 s of stirring.
SETS = ["--set", "simulation.duration=0.3"]
# 200 spheres, a short settling, then 0.2 s of a drum spun up within 0.1 s
# to 6 rad/s (about a radian of rotation: the bed slides on the turning mesh
# and crosses the vertical cut of two ranks).
DRUM_SETS = ["--set", "particles.count=200", "--set", "preparation.min_time=0.05",
             "--set", "preparation.max_time=0.05", "--set", "simulation.duration=0.2",
             "--set", "body.0.motion.spin_up=0.1", "--set", "body.0.motion.angular_velocity=6.0",
             "--set", "output.sample_interval=0.02", "--set", "output.vtk_interval=0.1"]
# summary.json's keys that depend on how the run was run, not on its results.
RUN_KEYS = {"wall_seconds", "production_wall_seconds", "particle_steps_per_second", "threads",
            "thread_choice", "ranks", "threads_per_rank", "load_imbalance", "rank_times",
            "output"}


def fail(msg):
    print("FAILED: " + msg)
    sys.exit(1)


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=1700)
    if r.returncode != 0:
        fail(f"{' '.join(cmd)} exited {r.returncode}:\n{r.stdout}\n{r.stderr}")
    return r


def demix_run(out, threads, ranks=None, scenario=None, sets=None):
    shutil.rmtree(out, ignore_errors=True)
    cmd = [DEMIX, "run", scenario or SCENARIO, *(SETS if sets is None else sets), "--out", out,
           "--quiet", "--threads", str(threads)]
    if ranks is not None:
        cmd = [MPIRUN, "--oversubscribe", "-np", str(ranks), *cmd]
    run(cmd)


def outputs(d):
    """Every file of a run folder but summary.json, relative to it."""
    found = []
    for root, _, files in os.walk(d):
        found += [os.path.relpath(os.path.join(root, f), d) for f in files]
    return sorted(f for f in found if f != "summary.json")


def measures(summary):
    """summary.json without the keys of how the run was run."""
    s = {k: v for k, v in summary.items() if k not in RUN_KEYS}
    s["preparation"] = {k: v for k, v in s["preparation"].items()
                        if k not in ("wall_seconds", "particle_steps_per_second")}
    s["scenario"] = {k: v for k, v in s["scenario"].items() if k != "output"}
    s["scenario"]["neighbor"] = {k: v for k, v in s["scenario"]["neighbor"].items()
                                 if not k.startswith("rebalance_")}
    return s


def summary(d):
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)


def same(a, b, what):
    files = outputs(a)
    if "particles_final.csv" not in files or files != outputs(b):
        fail(f"{what}: the run folders hold other files ({a}: {files}, {b}: {outputs(b)})")
    for f in files:
        if not filecmp.cmp(os.path.join(a, f), os.path.join(b, f), shallow=False):
            fail(f"{what}: {f} differs from the serial run's ({a}, {b})")
    if measures(summary(a)) != measures(summary(b)):
        fail(f"{what}: summary.json's measures differ from the serial run's ({a}, {b})")


def main():
    global DEMIX, MPIRUN
    DEMIX, MPIRUN, work, mode = sys.argv[1:5]
    os.makedirs(work, exist_ok=True)
    ref = os.path.join(work, "serial")
    if mode == "serial":
        demix_run(ref, 1)
        two = os.path.join(work, "serial-2-threads")
        demix_run(two, 2)
        same(ref, two, "serial, 2 threads")
        if "rank_times" in summary(ref):
            fail("a serial run's summary.json has rank_times")
        print("serial reference written; 2 threads identical")
        return
    if mode == "resume":
        return kill_and_resume(work, ref)
    if mode == "drum":
        return drum(work)
    if mode == "validate":
        return validate(work)
    if mode == "refused":
        return refused(work, ref)
    if mode == "stopped":
        return stopped(work, ref)
    ranks, threads = int(sys.argv[5]), int(sys.argv[6])
    out = os.path.join(work, f"ranks{ranks}-threads{threads}")
    # 3 ranks balance their particles, the others their measured time (the
    # default): the cuts of the first are the same in every run.
    by_particles = ranks == 3
    demix_run(out, threads, ranks,
              sets=SETS + (["--set", "neighbor.rebalance_by=particles"] if by_particles else []))
    same(ref, out, f"{ranks} ranks x {threads} threads")
    s = summary(out)
    if s.get("ranks") != ranks or s.get("threads_per_rank") != threads:
        fail(f"summary.json reports ranks {s.get('ranks')}, threads_per_rank "
             f"{s.get('threads_per_rank')}; expected {ranks}, {threads}")
    check_rank_times(s, ranks)
    if by_particles and s["load_imbalance"]["rebalances"] < 1:
        fail(f"no new cuts in the run: the particles did not cross the ranks' boundaries enough "
             f"({s['load_imbalance']})")
    print(f"{ranks} ranks x {threads} threads: identical to the serial run "
          f"({s['neighbor_rebuilds']} rebuilds, {s['load_imbalance']['rebalances']} new cuts)")


def check_rank_times(s, ranks):
    """summary.json's rank_times: each rank's compute, waits and time between
    steps, which cannot add up to more than the run's wall time."""
    t = s.get("rank_times")
    if not t or any(len(t[k]) != ranks for k in ("compute_s", "waiting_s", "between_steps_s")):
        fail(f"rank_times of {ranks} ranks: {t}")
    for r in range(ranks):
        parts = [t["compute_s"][r], t["waiting_s"][r], t["between_steps_s"][r]]
        if parts[0] <= 0.0 or min(parts) < 0.0 or sum(parts) > s["wall_seconds"]:
            fail(f"rank {r}'s times {parts} (s): compute not positive, a negative part, or more "
                 f"than the run's wall time {s['wall_seconds']} s")


def drum(work):
    ref = os.path.join(work, "drum-serial")
    out = os.path.join(work, "drum-ranks2")
    demix_run(ref, 1, scenario=DRUM, sets=DRUM_SETS)
    demix_run(out, 1, 2, scenario=DRUM, sets=DRUM_SETS)
    same(ref, out, "the drum on 2 ranks")
    s = summary(out)
    if s["ranks"] != 2 or s["load_imbalance"]["samples"] < 50:
        fail(f"the drum on 2 ranks: {s['ranks']} ranks, {s['load_imbalance']}")
    print(f"the drum on 2 ranks: every output identical to the serial run "
          f"({s['neighbor_rebuilds']} rebuilds)")


RANK_LINE = re.compile(r"rank (\d+)\s+(\d+) particles\s+(\d+) ghosts\s+x \[(\S+), (\S+)\] "
                       r"y \[(\S+), (\S+)\] z \[(\S+), (\S+)\] m")
HEAD_LINE = re.compile(r"decomposition (\d+) ranks, .* max/mean particles (\S+); "
                       r"ghosts within r \+ (\S+) m")


def printed(v):
    """A value printed with 4 significant digits and how far it may be off."""
    x = float(v)
    return x, (0.0 if math.isinf(x) or x == 0.0
               else 0.5 * 10.0 ** (math.floor(math.log10(abs(x))) - 3))


def count_in(xs, lo, hi, grow, rs=None, reach=0.0):
    """Points in the box [lo - grow, hi + grow] (per axis), grown by the
    point's own r + reach where its radii rs are given."""
    n = 0
    for i, p in enumerate(xs):
        extra = rs[i] + reach if rs else 0.0
        n += all(lo[k] - grow[k] - extra <= p[k] <= hi[k] + grow[k] + extra for k in range(3))
    return n


def check_plan(xs, rs, text, n):
    head = HEAD_LINE.search(text)
    rows = RANK_LINE.findall(text)
    if not head or int(head.group(1)) != n or len(rows) != n:
        fail(f"validate --ranks {n}: no decomposition of {n} ranks in\n{text}")
    reach, reach_tol = printed(head.group(3))
    owned = [int(r[1]) for r in rows]
    if sum(owned) != len(xs):
        fail(f"validate --ranks {n}: {sum(owned)} particles over the ranks, {len(xs)} placed")
    ratio = max(owned) / (len(xs) / n)
    if abs(ratio - float(head.group(2))) > 1e-3 * ratio or ratio > 1.1:
        fail(f"validate --ranks {n}: max/mean {head.group(2)}, counts {owned}")
    boxes = []
    for r in rows:
        v = [printed(x) for x in r[3:]]
        lo, hi = [v[0][0], v[2][0], v[4][0]], [v[1][0], v[3][0], v[5][0]]
        tol = [max(v[0][1], v[1][1]), max(v[2][1], v[3][1]), max(v[4][1], v[5][1])]
        boxes.append((lo, hi, tol))
        # The counts of the placed particles, up to the printed rounding.
        # A ghost lies within its own radius + the printed reach of the box.
        shrink, grow = [-t for t in tol], tol
        near_lo = [-reach_tol + t for t in shrink]
        near_hi = [reach_tol + t for t in grow]
        own = (count_in(xs, lo, hi, shrink), count_in(xs, lo, hi, grow))
        ghosts = (count_in(xs, lo, hi, near_lo, rs, reach) - own[1],
                  count_in(xs, lo, hi, near_hi, rs, reach) - own[0])
        if not (own[0] <= int(r[1]) <= own[1] and ghosts[0] <= int(r[2]) <= ghosts[1]):
            fail(f"validate --ranks {n}, rank {r[0]}: {r[1]} particles, {r[2]} ghosts; in its box "
                 f"{own[0]}..{own[1]} particles, {ghosts[0]}..{ghosts[1]} ghosts")
        if n > 1 and int(r[2]) == 0:
            fail(f"validate --ranks {n}, rank {r[0]}: no ghosts in a bed cut {n} ways")
    for a in range(n):
        for b in range(a):
            (la, ha, _), (lb, hb, _) = boxes[a], boxes[b]
            if all(max(la[k], lb[k]) < min(ha[k], hb[k]) for k in range(3)):
                fail(f"validate --ranks {n}: the boxes of ranks {a} and {b} overlap")


def validate(work):
    placed = os.path.join(work, "placed")
    no_settling = ["--set", "preparation.settle=false"]
    demix_run(placed, 1, sets=no_settling + ["--set", "simulation.duration=0.01"])
    with open(os.path.join(placed, "particles_initial.csv")) as f:
        rows = [row for row in csv.reader(f) if row[0] != "id"]
    xs = [tuple(float(v) for v in row[2:5]) for row in rows]
    rs = [float(row[1]) for row in rows]
    for n in (1, 2, 3, 4):
        text = run([DEMIX, "validate", SCENARIO, *no_settling, "--ranks", str(n)]).stdout
        check_plan(xs, rs, text, n)
    # Under mpirun the report is printed once, by rank 0, with the
    # decomposition of the ranks it runs on.
    text = run([MPIRUN, "--oversubscribe", "-np", "2", DEMIX, "validate", SCENARIO,
                *no_settling]).stdout
    if len(HEAD_LINE.findall(text)) != 1:
        fail(f"mpirun -np 2 demix validate: not one report:\n{text}")
    check_plan(xs, rs, text, 2)
    r = subprocess.run([DEMIX, "validate", SCENARIO, "--ranks", "0"], capture_output=True, text=True)
    if r.returncode != 2:
        fail(f"validate --ranks 0 exited {r.returncode}, not 2")
    print("validate --ranks 1-4 and under mpirun -np 2: the decomposition of the placed particles")


def refused(work, ref):
    bad = os.path.join(HERE, "..", "bad_inputs", "count_cannot_fit_closed_box.toml")
    empty = os.path.join(work, "no-checkpoint")
    shutil.rmtree(empty, ignore_errors=True)
    os.makedirs(empty)
    syntax = os.path.join(HERE, "..", "bad_inputs", "toml_syntax_error.toml")
    cases = [(["run", bad, "--out", os.path.join(work, "refused")], 2,
              "cannot place 500 particles"),
             (["run", syntax, "--out", os.path.join(work, "refused")], 2, "toml_syntax_error.toml:4:"),
             (["run", bad, "--set", "material.friction=-1", "--out",
               os.path.join(work, "refused")], 2, "must be >= 0"),
             (["resume", empty], 2, "no checkpoint"),
             (["resume", ref], 0, "nothing to resume")]
    for args, code, text in cases:
        r = subprocess.run([MPIRUN, "--oversubscribe", "-np", "3", DEMIX, *args, "--threads", "1"],
                           capture_output=True, text=True, timeout=300)
        said = (r.stdout + r.stderr).count(text)
        if r.returncode != code or said != 1:
            fail(f"mpirun -np 3 demix {args[0]}: exit {r.returncode} (expected {code}), "
                 f"{said} times {text!r} (expected once):\n{r.stdout}{r.stderr}")
    print("refused under 3 ranks: exit 2 and one message; a complete run said so once")


SMALL = os.path.join(HERE, "..", "resume", "small.toml")
BLOW_UP_DT = 2.6e-3  # s: 100 times small.toml's automatic dt, forced (run_safety.py's blowup)
BLOW_UP = re.compile(r"blow-up at t = (\S+) s: .*particles? \d+ ")


def blown_up(out, ranks):
    shutil.rmtree(out, ignore_errors=True)
    cmd = [DEMIX, "run", SMALL, "--out", out, "--quiet", "--threads", "1",
           "--set", f"simulation.dt={BLOW_UP_DT}", "--set", "simulation.force_dt=true",
           "--set", "preparation.settle=false"]
    if ranks:
        cmd = [MPIRUN, "--oversubscribe", "-np", str(ranks), *cmd]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    said = BLOW_UP.findall(r.stdout + r.stderr)
    if r.returncode != 3 or len(said) != 1:
        fail(f"a blow-up under {ranks or 'no'} ranks: exit {r.returncode} (expected 3), the "
             f"report {len(said)} times (expected once):\n{r.stdout}{r.stderr}")
    if os.path.exists(os.path.join(out, "summary.json")):
        fail(f"a blow-up under {ranks or 'no'} ranks wrote summary.json")
    return float(said[0])


def series_rows(out):
    """The lines of a running run's timeseries.csv.part so far (0 before it exists)."""
    try:
        with open(os.path.join(out, "timeseries.csv.part")) as f:
            return sum(1 for _ in f)
    except OSError:
        return 0


def rank0_of(pids):
    for pid in pids:
        with open(f"/proc/{pid}/environ", "rb") as f:
            if b"OMPI_COMM_WORLD_RANK=0" in f.read().split(b"\0"):
                return pid
    fail(f"no rank 0 among the processes {pids}")


def stopped(work, ref):
    serial = blown_up(os.path.join(work, "blow-up-serial"), 0)
    ranked = blown_up(os.path.join(work, "blow-up-ranks3"), 3)
    if ranked != serial:  # the same steps, the same bits
        fail(f"the blow-up under 3 ranks at t = {ranked} s, serially at {serial} s")
    out = os.path.join(work, "sigterm")
    shutil.rmtree(out, ignore_errors=True)
    cmd = [MPIRUN, "--oversubscribe", "-np", "2", DEMIX, "run", SCENARIO, *SETS, "--out", out,
           "--quiet", "--threads", "1"]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True)
    deadline = time.time() + 1500
    while time.time() < deadline and p.poll() is None and series_rows(out) < 3:
        time.sleep(0.02)
    if p.poll() is not None:
        fail(f"the run ended (exit {p.returncode}) before it could be stopped")
    os.kill(rank0_of(processes_writing(out)), signal.SIGTERM)
    stdout, stderr = p.communicate(timeout=600)
    said = (stdout + stderr).count("the run's state is saved. Continue it with: demix resume")
    if p.returncode != 143 or said != 1:
        fail(f"SIGTERM to rank 0 of 2: exit {p.returncode} (expected 143), the hint {said} times "
             f"(expected once):\n{stdout}{stderr}")
    run([MPIRUN, "--oversubscribe", "-np", "3", DEMIX, "resume", out, "--quiet", "--threads", "1"])
    same(ref, out, "stopped by SIGTERM under 2 ranks, resumed under 3")
    print(f"a blow-up under 3 ranks at t = {ranked} s, as serially; SIGTERM under 2 ranks: exit "
          "143, resumed under 3 identical to the serial run")


def processes_writing(out):
    """The pids of the demix processes whose command line names the folder out."""
    pids = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                args = f.read().split(b"\0")
        except OSError:
            continue
        if args and os.path.basename(args[0]) == b"demix" and out.encode() in args:
            pids.append(int(pid))
    return pids


def signal_all(pids, sig):
    for pid in pids:
        try:
            os.kill(pid, sig)
        except ProcessLookupError:
            pass


def kill_and_wait(pids):
    """SIGKILLs the processes; returns once they are gone."""
    signal_all(pids, signal.SIGKILL)
    def running(pid):  # a killed process reads as an empty command line until reaped
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                return bool(f.read())
        except OSError:
            return False
    deadline = time.time() + 60
    while time.time() < deadline and any(running(pid) for pid in pids):
        time.sleep(0.01)


def kill_and_resume(work, ref):
    out = os.path.join(work, "killed")
    shutil.rmtree(out, ignore_errors=True)
    cmd = [MPIRUN, "--oversubscribe", "-np", "2", DEMIX, "run", SCENARIO, *SETS,
           "--set", "output.checkpoint_interval=0.01", "--out", out, "--quiet", "--threads", "1"]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         start_new_session=True)
    checkpoint = os.path.join(out, "checkpoint.bin")
    deadline = time.time() + 1500
    # Killed after a checkpoint of the production: one written after the
    # series has its first rows.
    seen = None
    while time.time() < deadline and p.poll() is None:
        if seen is None and series_rows(out) >= 3:
            seen = os.path.getmtime(checkpoint)
        if seen is not None and os.path.getmtime(checkpoint) != seen:
            break
        time.sleep(0.02)
    if p.poll() is not None:
        fail(f"the run ended (exit {p.returncode}) before it could be killed")
    ranks = processes_writing(out)
    if len(ranks) < 2:
        fail(f"found {len(ranks)} ranks of the run, not 2")
    # While the ranks go (held still here, so that they cannot end first),
    # rank 0 claims the folder: a resume is refused.
    signal_all(ranks, signal.SIGSTOP)
    try:
        r = subprocess.run([MPIRUN, "--oversubscribe", "-np", "2", DEMIX, "resume", out, "--quiet",
                            "--threads", "1"], capture_output=True, text=True, timeout=300)
    finally:
        signal_all(ranks, signal.SIGCONT)
    if r.returncode != 2 or "another demix process is working in this folder" not in r.stderr:
        fail(f"a resume beside the running ranks: exit {r.returncode}: {r.stderr}")
    # Every process of the run is killed: the ranks first, then mpirun. (Open
    # MPI starts each rank in a session of its own, so killing mpirun's group
    # alone leaves the ranks running to the end of the run.)
    kill_and_wait(ranks)
    os.killpg(p.pid, signal.SIGKILL)
    p.wait()
    if os.path.exists(os.path.join(out, "summary.json")):
        fail("the killed run wrote summary.json")
    run([MPIRUN, "--oversubscribe", "-np", "3", DEMIX, "resume", out, "--quiet", "--threads", "1"])
    same(ref, out, "killed under 2 ranks, resumed under 3")
    with open(os.path.join(out, "summary.json")) as f:
        if json.load(f).get("ranks") != 3:
            fail("the resumed run's summary.json does not report 3 ranks")
    print("killed under 2 ranks, resumed under 3: identical to the serial run")


if __name__ == "__main__":
    main()
