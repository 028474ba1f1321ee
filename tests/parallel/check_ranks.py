#!/usr/bin/python3
"""Runs over MPI ranks give the bytes of a serial run.

usage: check_ranks.py DEMIX MPIRUN WORKDIR serial
       check_ranks.py DEMIX MPIRUN WORKDIR identical RANKS THREADS

serial      the reference: scenarios/paper.toml for 0.3 s, serially, one
            thread (WORKDIR/serial), and again with two threads, which must
            give the same bytes
identical   the same run under mpirun -np RANKS with THREADS threads per
            rank: particles_final.csv and timeseries.csv byte-identical to the
            reference; summary.json reports the ranks and threads
resume      the run under 2 ranks, killed (SIGKILL, every process) once it
            has written a checkpoint of the production, resumed under 3
            ranks: byte-identical to the reference
"""
import filecmp
import json
import os
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "..", "..", "scenarios", "paper.toml")
SETS = ["--set", "simulation.duration=0.3"]
COMPARED = ["particles_final.csv", "timeseries.csv"]


def fail(msg):
    print("FAILED: " + msg)
    sys.exit(1)


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=1700)
    if r.returncode != 0:
        fail(f"{' '.join(cmd)} exited {r.returncode}:\n{r.stdout}\n{r.stderr}")
    return r


def demix_run(out, threads, ranks=None):
    shutil.rmtree(out, ignore_errors=True)
    cmd = [DEMIX, "run", SCENARIO, *SETS, "--out", out, "--quiet", "--threads", str(threads)]
    if ranks is not None:
        cmd = [MPIRUN, "--oversubscribe", "-np", str(ranks), *cmd]
    run(cmd)


def same(a, b, what):
    for f in COMPARED:
        if not filecmp.cmp(os.path.join(a, f), os.path.join(b, f), shallow=False):
            fail(f"{what}: {f} differs from the serial run's ({a}, {b})")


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
        print("serial reference written; 2 threads identical")
        return
    if mode == "resume":
        return kill_and_resume(work, ref)
    ranks, threads = int(sys.argv[5]), int(sys.argv[6])
    out = os.path.join(work, f"ranks{ranks}-threads{threads}")
    demix_run(out, threads, ranks)
    same(ref, out, f"{ranks} ranks x {threads} threads")
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    if s.get("ranks") != ranks or s.get("threads_per_rank") != threads:
        fail(f"summary.json reports ranks {s.get('ranks')}, threads_per_rank "
             f"{s.get('threads_per_rank')}; expected {ranks}, {threads}")
    print(f"{ranks} ranks x {threads} threads: identical to the serial run")


def kill_and_resume(work, ref):
    out = os.path.join(work, "killed")
    shutil.rmtree(out, ignore_errors=True)
    cmd = [MPIRUN, "--oversubscribe", "-np", "2", DEMIX, "run", SCENARIO, *SETS,
           "--set", "output.checkpoint_interval=0.05", "--out", out, "--quiet", "--threads", "1"]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         start_new_session=True)
    series = os.path.join(out, "timeseries.csv.part")
    checkpoint = os.path.join(out, "checkpoint.bin")
    deadline = time.time() + 1500
    # Killed after a checkpoint of the production: one written after the
    # series has its first rows.
    def rows():
        try:
            with open(series) as f:
                return sum(1 for _ in f)
        except OSError:
            return 0
    seen = None
    while time.time() < deadline and p.poll() is None:
        if seen is None and rows() >= 3:
            seen = os.path.getmtime(checkpoint)
        if seen is not None and os.path.getmtime(checkpoint) != seen:
            break
        time.sleep(0.02)
    if p.poll() is not None:
        fail(f"the run ended (exit {p.returncode}) before it could be killed")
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
