#!/usr/bin/python3
"""Tests of runs that are stopped, killed, blow up or cannot write, through the
real demix binary.

usage: run_safety.py DEMIX WORKDIR TEST

TEST is one of:
  kill      SIGKILL at random moments (the run, then each resume), resume until
            done: outputs byte-identical to an uninterrupted run; every trial
            is interrupted (a run that ends first is tried again, earlier)
  sigint    SIGINT mid-run: exit 130, a resume hint, the checkpoint and the
            series synced so far, then resume: identical; every trial
            interrupted
  sigterm   the same with SIGTERM: exit 143
  damaged   a damaged or foreign checkpoint.bin is refused (exit 2); a folder
            without one says so
  blowup    a huge forced dt: exit 3 naming a particle and the time, the last
            good checkpoint kept, no summary.json
  existing  a folder holding a run is refused without --overwrite; other files
            in it survive --overwrite
  busy      while a run writes its folder, a second run there (--overwrite
            included) and a resume are refused (exit 2) and the first ends
            unharmed, identical to an uninterrupted run
  devfull   outputs that cannot be written (ENOSPC through /dev/full): a clear
            message, non-zero exit, no file under a final name
  tinyfs    a 64 KiB tmpfs fills up mid-run, and a read-only one (skipped, exit
            77, where mounting is not allowed)
  mesh      kill and sigterm on small_drum.toml, a rotating mesh body (the
            drum turning, its pose in the ParaView files, the radial measure):
            resumed runs byte-identical to an uninterrupted one (4 kill trials)
"""
import json
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "small.toml")
# summary.json keys that time the run rather than measure it (thread_choice:
# the steps each thread count ran in the last session), and the output folder
# (the resolved scenario's output.dir)
TIMING = {"wall_seconds", "production_wall_seconds", "particle_steps_per_second", "threads",
          "thread_choice", "threads_per_rank", "dir"}
OUTPUTS = ["particles_initial.csv", "particles_final.csv", "particles_t0.4.csv", "timeseries.csv",
           "trajectories.csv", "radius_histogram.csv", "velocity_field_xy.csv",
           "velocity_field_xz.csv", "velocity_field_yz.csv"]


def fail(msg):
    print("FAILED: " + msg)
    sys.exit(1)


def demix(*args, **kw):
    return subprocess.run([DEMIX, *args], capture_output=True, text=True, timeout=600, **kw)


def start(*args):
    return subprocess.Popen([DEMIX, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)


def measures(path):
    def strip(v):
        if isinstance(v, dict):
            return {k: strip(x) for k, x in v.items() if k not in TIMING}
        return v
    with open(path) as f:
        return strip(json.load(f))


def reference():
    """The uninterrupted run, and its wall time in s."""
    ref = os.path.join(WORK, "reference")
    t0 = time.time()
    p = demix("run", SCENARIO, "--out", ref, "--quiet", "--overwrite", "--threads", "1")
    if p.returncode != 0:
        fail(f"reference run: exit {p.returncode}: {p.stderr}")
    return ref, time.time() - t0


def same_as_reference(ref, out):
    vtk = [os.path.join("vtk", f) for f in sorted(os.listdir(os.path.join(ref, "vtk")))]
    for f in OUTPUTS + ["paraview.pvd"] + vtk:
        a, b = os.path.join(ref, f), os.path.join(out, f)
        if not os.path.exists(b):
            fail(f"{b} is missing")
        with open(a, "rb") as x, open(b, "rb") as y:
            if x.read() != y.read():
                fail(f"{b} differs from the uninterrupted run's")
    if measures(os.path.join(ref, "summary.json")) != measures(os.path.join(out, "summary.json")):
        fail(f"{out}/summary.json: the measures differ from the uninterrupted run's")
    left = [f for f in os.listdir(out) if f.endswith((".tmp", ".part")) or f == "checkpoint.bin"]
    if left:
        fail(f"{out}: left behind: {left}")


def run_killed(out, delay, log):
    """demix run, SIGKILL after `delay` s; returns True if it finished first."""
    p = start("run", SCENARIO, "--out", out, "--quiet", "--overwrite", "--threads", "1")
    return kill_after(p, delay, log, "run")


def kill_after(p, delay, log, what):
    try:
        p.wait(timeout=delay)
    except subprocess.TimeoutExpired:
        p.send_signal(signal.SIGKILL)
        out, _ = p.communicate()
        where = [l for l in out.splitlines() if l.startswith("resuming")]
        at = f" ({where[0].split(' at ', 1)[1]})" if where else ""
        log.append(f"{what}{at} killed after {delay:.3f} s")
        return False
    out, err = p.communicate()
    if p.returncode != 0:
        fail(f"{what} exit {p.returncode}: {err}")
    where = [l for l in out.splitlines() if l.startswith("resuming")]
    at = f" ({where[0].split(' at ', 1)[1]})" if where else ""
    log.append(f"{what}{at} ran to the end")
    return True


# A trial whose run ends before its kill or signal tests nothing: it is tried
# again, earlier, up to this many times.
ATTEMPTS = 6


def killed_run(out, first, log):
    """The run of a kill trial, killed at `first` s or, if it ended before
    (or was killed once its summary.json was written), again earlier, at 0.8
    of how long it ran."""
    for _ in range(ATTEMPTS):
        shutil.rmtree(out, ignore_errors=True)
        t0 = time.time()
        if not run_killed(out, first, log):
            if not os.path.exists(os.path.join(out, "summary.json")):
                return
            log[-1] += " (after its summary.json: not interrupted)"
        first = 0.8 * min(first, time.time() - t0)
        log.append("again, earlier")
    fail(f"{out}: the run ended before every kill ({'; '.join(log)})")


def test_kill():
    ref, seconds = reference()
    rng = random.Random(20240607)
    # Spread over the whole run (set-up, settling, the phase change,
    # production, the final outputs), then random moments.
    firsts = [f * seconds for f in (0.01, 0.1, 0.3, 0.45, 0.6, 0.9, 0.99)]
    firsts += [rng.uniform(0.0, 1.05 * seconds) for _ in range(3)]
    # The sanitizer build (5 times slower) tries fewer: DEMIX_SAFETY_TRIALS.
    trials = int(os.environ.get("DEMIX_SAFETY_TRIALS", len(firsts)))
    firsts = firsts[::max(1, len(firsts) // trials)][:trials]
    interrupted, kills = 0, 0
    for trial, first in enumerate(firsts):
        out = os.path.join(WORK, f"kill{trial}")
        log = []
        killed_run(out, first, log)
        resumes = 0
        done = False
        while not done:
            if not os.path.exists(os.path.join(out, "checkpoint.bin")) and \
                    not os.path.exists(os.path.join(out, "summary.json")):
                # Killed before the first checkpoint: resume says so (exit 2),
                # and the run starts again.
                r = demix("resume", out)
                if r.returncode != 2 or not ("no checkpoint" in r.stderr or "no such" in r.stderr):
                    fail(f"resume without a checkpoint: exit {r.returncode}: {r.stderr}")
                done = run_killed(out, 600, log)
                continue
            p = start("resume", out, "--threads", str(1 + resumes % 2))
            # Resumes are killed too, at random, for the first two.
            delay = rng.uniform(0.05, 0.7) * seconds if resumes < 2 else 600
            done = kill_after(p, delay, log, "resume")
            resumes += 1
        same_as_reference(ref, out)
        interrupted += 1
        kills += sum(" killed after " in e and "not interrupted" not in e for e in log)
        print(f"trial {trial}: " + "; ".join(log) + ": identical")
    if interrupted != len(firsts) or kills < len(firsts):
        fail(f"{interrupted} of {len(firsts)} trials interrupted, {kills} kills")
    print(f"{interrupted} of {len(firsts)} trials interrupted, {kills} kills in all")


SAMPLE_INTERVAL = float(re.search(r"^sample_interval = (\S+)", open(SCENARIO).read(),
                                  re.M).group(1))


def check_stopped(ref, out, err):
    """What a polite stop leaves: the checkpoint and, once the production has
    begun, timeseries.csv.part synced: the uninterrupted run's rows up to the
    stop. Returns the phase it stopped in."""
    if not os.path.exists(os.path.join(out, "checkpoint.bin")):
        fail("a stopped run left no checkpoint")
    part = os.path.join(out, "timeseries.csv.part")
    if not os.path.exists(os.path.join(out, "particles_initial.csv")):
        if os.path.exists(part) or os.path.exists(os.path.join(out, "timeseries.csv")):
            fail("a time series before the production")
        return "preparation"
    with open(part, "rb") as f:
        rows = f.read()
    with open(os.path.join(ref, "timeseries.csv"), "rb") as f:
        full = f.read()
    if not rows.endswith(b"\n") or not full.startswith(rows):
        fail("timeseries.csv.part is not the uninterrupted run's series up to the stop")
    t_stop = float(re.search(r" at t = (\S+) s", err).group(1))
    last = float(rows.splitlines()[-1].split(b",")[0])
    if not t_stop - SAMPLE_INTERVAL - 1e-9 < last <= t_stop * (1 + 1e-5):
        fail(f"stopped at t = {t_stop} s, but the last row synced is of t = {last} s")
    return "production"


def signalled_run(out, sig, frac, seconds):
    """demix run, `sig` at `frac` of the run after its first checkpoint or, if
    it ended before, again earlier. Returns its stderr."""
    for _ in range(ATTEMPTS):
        shutil.rmtree(out, ignore_errors=True)
        p = start("run", SCENARIO, "--out", out, "--quiet", "--threads", "1")
        # Once the run has started (its first checkpoint exists), a signal.
        t0 = time.time()
        while not os.path.exists(os.path.join(out, "checkpoint.bin")):
            if p.poll() is not None or time.time() - t0 > 60:
                fail("the run did not start")
            time.sleep(0.005)
        time.sleep(frac * seconds)
        p.send_signal(sig)
        _, err = p.communicate(timeout=600)
        # Killed by the signal itself with its work done (summary.json is
        # the run's last output): the signal came after the run had
        # restored the default handlers, while the process exited (the
        # sanitizer build's leak check at exit takes a while).
        late = p.returncode == -sig and os.path.exists(os.path.join(out, "summary.json"))
        if p.returncode != 0 and not late:
            return p.returncode, err
        print(f"finished before the signal at {frac:.3f} of the run: again, earlier")
        frac /= 2
    fail(f"{out}: the run ended before every signal")


def test_signal(sig, code):
    ref, seconds = reference()
    rng = random.Random(sig)
    fracs = (0.2, 0.5, rng.uniform(0.3, 0.9))
    phases = []
    for trial, frac in enumerate(fracs):
        out = os.path.join(WORK, f"{signal.Signals(sig).name}{trial}")
        returncode, err = signalled_run(out, sig, frac, seconds)
        if returncode != code:
            fail(f"exit {returncode}, expected {code}: {err}")
        if f"demix resume {out}" not in err or len(err.strip().splitlines()) > 3:
            fail(f"no short resume hint: {err}")
        if os.path.exists(os.path.join(out, "summary.json")):
            fail("an interrupted run wrote summary.json")
        phases.append(check_stopped(ref, out, err))
        r = demix("resume", out, "--threads", "2")
        if r.returncode != 0:
            fail(f"resume: exit {r.returncode}: {r.stderr}")
        same_as_reference(ref, out)
        print(f"trial {trial}: {err.strip()} -> {r.stdout.splitlines()[0]}: identical")
    if len(phases) != len(fracs):
        fail(f"{len(phases)} of {len(fracs)} trials interrupted")
    print(f"{len(phases)} of {len(fracs)} trials interrupted (in the {', '.join(phases)})")


def test_damaged():
    _, seconds = reference()
    out = os.path.join(WORK, "damaged")
    shutil.rmtree(out, ignore_errors=True)
    p = start("run", SCENARIO, "--out", out, "--quiet", "--threads", "1")
    time.sleep(0.5 * seconds)
    p.send_signal(signal.SIGTERM)
    p.communicate(timeout=600)
    ckpt = os.path.join(out, "checkpoint.bin")
    good = open(ckpt, "rb").read()
    cases = {
        "flipped byte": good[:len(good) // 2] + bytes([good[len(good) // 2] ^ 1]) + good[len(good) // 2 + 1:],
        "truncated": good[:len(good) // 3],
        "foreign": b"PK\x03\x04 not a checkpoint at all" * 10,
        "empty": b"",
    }
    expect = {"flipped byte": "corrupt", "truncated": "truncated", "foreign": "not a demix checkpoint",
              "empty": "not a demix checkpoint"}
    for name, data in cases.items():
        with open(ckpt, "wb") as f:
            f.write(data)
        r = demix("resume", out, "--threads", "1")
        if r.returncode != 2 or expect[name] not in r.stderr or "checkpoint.bin" not in r.stderr:
            fail(f"{name}: exit {r.returncode}: {r.stderr}")
        print(f"{name}: {r.stderr.strip()}")
    os.remove(ckpt)
    r = demix("resume", out)
    if r.returncode != 2 or "no checkpoint" not in r.stderr:
        fail(f"no checkpoint: exit {r.returncode}: {r.stderr}")
    r = demix("resume", os.path.join(WORK, "no-such-folder"))
    if r.returncode != 2 or "no such run folder" not in r.stderr:
        fail(f"no folder: exit {r.returncode}: {r.stderr}")
    print("refused: " + r.stderr.strip())


def test_blowup():
    out = os.path.join(WORK, "blowup")
    shutil.rmtree(out, ignore_errors=True)
    # 100 times the automatic dt, forced: contacts are resolved in a fraction
    # of a step and the bed explodes once the bar pushes.
    r = demix("run", SCENARIO, "--out", out, "--quiet", "--threads", "1",
              "--set", "simulation.dt=2.6e-3",
              "--set", "simulation.force_dt=true", "--set", "preparation.settle=false")
    err = r.stderr.strip()
    print(err)
    if r.returncode != 3:
        fail(f"exit {r.returncode}, expected 3")
    for needle in ("blow-up at t = ", "time step too large", "last good checkpoint",
                   "checkpoint.bin"):
        if needle not in err:
            fail(f"message lacks: {needle}")
    if not re.search(r"particles? \d+ ", err):
        fail("the message names no particle")
    if os.path.exists(os.path.join(out, "summary.json")) or \
            os.path.exists(os.path.join(out, "timeseries.csv")):
        fail("a blown-up run presents outputs as complete")
    # The checkpoint kept is good: it reads, and resuming repeats the blow-up.
    r2 = demix("resume", out, "--quiet", "--threads", "1")
    if r2.returncode != 3:
        fail(f"resume of the kept checkpoint: exit {r2.returncode}: {r2.stderr}")


def test_existing():
    out = os.path.join(WORK, "existing")
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    with open(os.path.join(out, "notes.txt"), "w") as f:
        f.write("mine\n")
    args = ["run", SCENARIO, "--out", out, "--quiet", "--threads", "1",
            "--set", "simulation.duration=0.05",
            "--set", "preparation.settle=false"]
    if demix(*args).returncode != 0:
        fail("first run")
    before = open(os.path.join(out, "particles_final.csv")).read()
    r = demix(*args)
    if r.returncode != 2 or "already holds a run" not in r.stderr or "--overwrite" not in r.stderr:
        fail(f"second run not refused: exit {r.returncode}: {r.stderr}")
    if open(os.path.join(out, "particles_final.csv")).read() != before:
        fail("a refused run changed the earlier outputs")
    if demix(*args, "--overwrite").returncode != 0:
        fail("--overwrite")
    if open(os.path.join(out, "notes.txt")).read() != "mine\n":
        fail("--overwrite destroyed a file that is not an output")
    print("refused: " + r.stderr.strip())


def test_busy():
    ref, _ = reference()
    out = os.path.join(WORK, "busy")
    shutil.rmtree(out, ignore_errors=True)
    p = start("run", SCENARIO, "--out", out, "--quiet", "--threads", "1")
    checkpoint = os.path.join(out, "checkpoint.bin")
    t0 = time.monotonic()
    while not os.path.exists(checkpoint) and p.poll() is None and time.monotonic() - t0 < 120:
        time.sleep(0.005)
    if p.poll() is not None:
        fail(f"the run ended before its first checkpoint: exit {p.returncode}")
    # Held still (a stopped process keeps its claim), so that the run cannot
    # end before the two others have tried.
    p.send_signal(signal.SIGSTOP)
    try:
        tries = {"a second run with --overwrite": demix("run", SCENARIO, "--out", out, "--quiet",
                                                         "--overwrite", "--threads", "1"),
                 "a resume": demix("resume", out, "--quiet", "--threads", "1")}
    finally:
        p.send_signal(signal.SIGCONT)
    for what, r in tries.items():
        if r.returncode != 2 or "another demix process is working in this folder" not in r.stderr \
                or out not in r.stderr:
            fail(f"{what} in a busy folder: exit {r.returncode}: {r.stderr}")
    _, err = p.communicate(timeout=600)
    if p.returncode != 0:
        fail(f"the first run, after the refused ones: exit {p.returncode}: {err}")
    same_as_reference(ref, out)
    print("refused: " + tries["a resume"].stderr.strip())


def test_devfull():
    ref, _ = reference()
    for victim in ("summary.json.tmp", "timeseries.csv.part", "checkpoint.bin.tmp",
                   "particles_initial.csv.tmp"):
        out = os.path.join(WORK, "devfull-" + victim)
        shutil.rmtree(out, ignore_errors=True)
        os.makedirs(out)
        os.symlink("/dev/full", os.path.join(out, victim))
        r = demix("run", SCENARIO, "--out", out, "--quiet", "--overwrite", "--threads", "1")
        err = r.stderr.strip()
        if r.returncode == 0 or "No space left on device" not in err or len(err.splitlines()) > 3:
            fail(f"{victim}: exit {r.returncode}: {err}")
        final = victim.rsplit(".", 1)[0]
        if os.path.exists(os.path.join(out, final)):
            fail(f"{victim}: {final} exists after a failed write")
        if os.path.exists(os.path.join(out, "summary.json")):
            fail(f"{victim}: summary.json exists after a failed run")
        print(f"{victim}: exit {r.returncode}: {err}")


def test_tinyfs():
    ref, _ = reference()
    mnt = os.path.join(WORK, "tinyfs")
    os.makedirs(mnt, exist_ok=True)
    subprocess.run(["umount", mnt], capture_output=True)
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", mnt],
                      capture_output=True).returncode != 0:
        print("cannot mount a tmpfs here: skipped")
        sys.exit(77)
    subprocess.run(["umount", mnt])
    # File systems of several sizes: each run either fails at some write with a
    # clear message, leaving only complete files under final names, or (big
    # enough) succeeds with the reference's outputs.
    for kib in (64, 128, 192, 256, 320, 1024):
        if subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={kib}k", "tmpfs", mnt],
                          capture_output=True).returncode != 0:
            fail("cannot mount a tmpfs")
        try:
            out = os.path.join(mnt, "run")
            r = demix("run", SCENARIO, "--out", out, "--quiet", "--threads", "1")
            err = r.stderr.strip()
            if r.returncode == 0:
                same_as_reference(ref, out)
                print(f"{kib} KiB: complete and identical")
                continue
            if "No space left on device" not in err or len(err.splitlines()) > 3:
                fail(f"{kib} KiB: exit {r.returncode}: {err}")
            for f in os.listdir(out):
                if f in OUTPUTS or f == "summary.json":
                    with open(os.path.join(out, f), "rb") as x, \
                            open(os.path.join(ref, f), "rb") as y:
                        if x.read() != y.read():
                            fail(f"{kib} KiB: {f} is under its final name but incomplete")
            if os.path.exists(os.path.join(out, "summary.json")):
                fail(f"{kib} KiB: summary.json on a full file system")
            print(f"{kib} KiB: exit {r.returncode}: {err}; present: "
                  + ", ".join(sorted(os.listdir(out))))
        finally:
            subprocess.run(["umount", mnt])
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m,ro", "tmpfs", mnt],
                      capture_output=True).returncode != 0:
        fail("cannot mount a read-only tmpfs")
    try:
        r = demix("run", SCENARIO, "--out", mnt, "--quiet", "--threads", "1")
        err = r.stderr.strip()
        print(f"read-only: exit {r.returncode}: {err}")
        if r.returncode == 0 or "Read-only file system" not in err:
            fail("a read-only folder went unnoticed")
    finally:
        subprocess.run(["umount", mnt])
    r = demix("run", SCENARIO, "--out", "/proc/version/run", "--quiet", "--threads", "1")
    print(f"not a folder: exit {r.returncode}: {r.stderr.strip()}")
    if r.returncode == 0 or "cannot create the output folder" not in r.stderr:
        fail("an output folder that cannot be created went unnoticed")


def test_mesh():
    global SCENARIO
    SCENARIO = os.path.join(HERE, "small_drum.toml")  # the same outputs as small.toml's
    os.environ.setdefault("DEMIX_SAFETY_TRIALS", "4")
    test_kill()
    test_signal(signal.SIGTERM, 143)


TESTS = {"kill": test_kill, "sigint": lambda: test_signal(signal.SIGINT, 130),
         "sigterm": lambda: test_signal(signal.SIGTERM, 143), "damaged": test_damaged,
         "blowup": test_blowup, "existing": test_existing, "busy": test_busy, "devfull": test_devfull,
         "tinyfs": test_tinyfs, "mesh": test_mesh}

if __name__ == "__main__":
    DEMIX, WORK, name = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]), sys.argv[3]
    WORK = os.path.join(WORK, name)
    os.makedirs(WORK, exist_ok=True)
    TESTS[name]()
    print("passed")
