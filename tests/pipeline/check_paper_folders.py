#!/usr/bin/python3
"""What `demix paper` does with the folder it is given, checked without running
a study: a complete study is left alone (exit 0, where the report is, nothing
touched); a foreign folder, another study's, one without recorded options,
contradicting options (fewer --seeds among them), a changed scenario, a bad --set
and a `demix sweep` folder are refused (exit 2, a short message naming the
folder, nothing touched); an older demix's study.json (no seeds recorded) is
a one-seed study; and `make paper` never passes --overwrite.

usage: check_paper_folders.py DEMIX WORKDIR SOURCE_DIR
"""
import json
import os
import shutil
import subprocess
import sys

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def paper(*args):
    return subprocess.run([DEMIX, "paper", *args], capture_output=True, text=True, timeout=120)


def tree(folder):
    """Every file and folder under `folder` with its size and modification time."""
    if not os.path.exists(folder):
        return None
    seen = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            p = os.path.join(root, name)
            st = os.stat(p)
            seen[os.path.relpath(p, folder)] = (st.st_size, st.st_mtime_ns)
    return seen


def refused(folder, args, needles, what):
    """`demix paper --out folder args` exits 2 with a short message holding
    every needle, and changes nothing in the folder."""
    before = tree(folder)
    r = paper("--out", folder, *args)
    err = r.stderr.strip()
    check(r.returncode == 2, f"{what}: exit {r.returncode}, expected 2: {err or r.stdout}")
    for n in needles:
        check(n in err, f"{what}: the message lacks {n!r}: {err}")
    check(len(err.splitlines()) <= 3, f"{what}: a long message: {err}")
    check(tree(folder) == before, f"{what}: the folder changed")
    print(f"{what}: {err}")


def fnv1a64(data):
    h = 0xcbf29ce484222325
    for b in data:
        h = ((h ^ b) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


def complete_study(folder, scenario, quick, sets, fingerprint=None, more=None):
    """A study folder as `demix paper` leaves it when complete (runs elided);
    without `more` its options are those an older demix recorded (no command,
    no seeds)."""
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    with open(scenario, "rb") as f:
        fp = fingerprint or fnv1a64(f.read())
    study = {"demix_version": "0.1.0", "status": "complete",
             "options": {"scenario": scenario, "scenario_fnv1a64": fp, "quick": quick,
                         "set": sets, **(more or {})},
             "sessions": 1, "runs": [], "wall_seconds": 1.0}
    with open(os.path.join(folder, "study.json"), "w") as f:
        json.dump(study, f)
    name = "sweep.json" if (more or {}).get("command") == "sweep" else "report.html"
    with open(os.path.join(folder, name), "w") as f:
        f.write("{}\n")


def check_seeds(scenario):
    """A complete two-seed study: the same options are complete; fewer
    --seeds (none is --seeds 1) are refused (more grow it: the pipeline
    test); a sweep's folder is not a paper's and the other way round."""
    folder = os.path.join(WORK, "seeds")
    sets = ["particles.count=300"]
    complete_study(folder, scenario, True, sets, more={"command": "paper", "seeds": 2, "vary": []})
    before = tree(folder)
    for args in (["--scenario", scenario, "--quick", "--set", sets[0], "--seeds", "2"],
                 ["--resume"], ["--resume", "--seeds", "2"]):
        r = paper("--out", folder, *args)
        check(r.returncode == 0 and "the study is complete" in r.stdout,
              f"complete two-seed study, {args}: exit {r.returncode}: {r.stdout} {r.stderr}")
        check(tree(folder) == before, f"complete two-seed study, {args}: the folder changed")
    refused(folder, ["--scenario", scenario, "--quick", "--set", sets[0]],
            [folder, "--seeds 1 (the study's: --seeds 2)"], "no --seeds on a two-seed study")
    refused(folder, ["--resume", "--seeds", "1"], [folder, "--seeds 1 (the study's: --seeds 2)"],
            "--resume --seeds 1 on a two-seed study")
    before = tree(folder)
    r = subprocess.run([DEMIX, "sweep", "--out", folder, "--resume"], capture_output=True,
                       text=True, timeout=120)
    check(r.returncode == 2 and "demix paper" in r.stderr and tree(folder) == before,
          f"demix sweep --resume in a paper folder: exit {r.returncode}: {r.stderr}")
    sweep = os.path.join(WORK, "a-sweep")
    complete_study(sweep, scenario, False, [], more={
        "command": "sweep", "seeds": 2,
        "vary": [{"key": "material.friction", "values": ["0.2", "0.8"]}]})
    refused(sweep, ["--resume"], [sweep, "demix sweep"], "demix paper in a sweep's folder")
    r = subprocess.run([DEMIX, "sweep", "--out", sweep, "--resume"], capture_output=True,
                       text=True, timeout=120)
    check(r.returncode == 0 and "the study is complete" in r.stdout
          and os.path.join(sweep, "sweep.json") in r.stdout,
          f"demix sweep --resume on a complete sweep: exit {r.returncode}: {r.stdout} {r.stderr}")


def check_complete(scenario):
    folder = os.path.join(WORK, "complete")
    sets = ["particles.count=300"]
    complete_study(folder, scenario, True, sets)
    before = tree(folder)
    for args in (["--scenario", scenario, "--quick", "--set", sets[0]], ["--resume"],
                 ["--resume", "--quick"], ["--resume", "--set", sets[0]]):
        r = paper("--out", folder, *args)
        check(r.returncode == 0 and "the study is complete" in r.stdout
              and os.path.join(folder, "report.html") in r.stdout,
              f"complete study, {args}: exit {r.returncode}: {r.stdout} {r.stderr}")
        check(tree(folder) == before, f"complete study, {args}: the folder changed")
    print(f"complete: {r.stdout.strip()}")
    refused(folder, ["--scenario", scenario], [folder, "other options", "--quick", "--resume"],
            "another study's options")
    refused(folder, ["--resume", "--set", "particles.count=301"],
            [folder, "--set particles.count=301", "--set particles.count=300"],
            "--resume with a contradicting --set")
    refused(folder, ["--resume", "--scenario", os.path.join(SOURCE, "scenarios", "paper.toml")],
            [folder, "--scenario"], "--resume with a contradicting --scenario")
    complete_study(folder, scenario, True, sets, fingerprint="0123456789abcdef")
    refused(folder, ["--resume"], [folder, "changed since the study was started"],
            "a changed scenario")


def main():
    global DEMIX, WORK, SOURCE
    DEMIX, WORK, SOURCE = (os.path.abspath(a) for a in sys.argv[1:4])
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    scenario = os.path.join(WORK, "paper.toml")
    shutil.copy(os.path.join(SOURCE, "scenarios", "paper.toml"), scenario)

    foreign = os.path.join(WORK, "foreign")
    os.makedirs(foreign)
    with open(os.path.join(foreign, "notes.txt"), "w") as f:
        f.write("mine\n")
    refused(foreign, [], [foreign, "holds no study", "--overwrite"], "a foreign folder")
    refused(foreign, ["--resume"], [foreign, "holds no study"], "--resume in a foreign folder")

    missing = os.path.join(WORK, "missing")
    refused(missing, ["--resume"], [missing, "no study to resume"], "--resume, no folder")
    check(not os.path.exists(missing), "--resume created the folder")
    empty = os.path.join(WORK, "empty")
    os.makedirs(empty)
    refused(empty, ["--resume"], [empty, "no study to resume"], "--resume in an empty folder")

    older = os.path.join(WORK, "older")  # runs, but no study.json (an older demix's)
    os.makedirs(os.path.join(older, "mu0.5"))
    open(os.path.join(older, "mu0.5", "summary.json"), "w").close()
    refused(older, [], [older, "not recorded", "--resume"], "a study without study.json")
    with open(os.path.join(older, "study.json"), "w") as f:
        json.dump({"scenario": scenario, "quick": False, "runs": [], "wall_seconds": 1.0}, f)
    refused(older, [], [older, "not recorded", "--resume"], "an older demix's study.json")

    check_complete(scenario)
    check_seeds(scenario)

    bad = os.path.join(WORK, "bad-set")
    refused(bad, ["--quick", "--set", "nosuch.key=1"], ["nosuch"], "a bad --set")
    check(not os.path.exists(os.path.join(bad, "study.json")), "a bad --set started a study")

    r = paper("--out", empty, "--resume", "--overwrite")
    check(r.returncode == 2, f"--resume with --overwrite: exit {r.returncode}")

    make = subprocess.run(["make", "-n", "-C", SOURCE, "paper"], capture_output=True, text=True)
    line = [l for l in make.stdout.splitlines() if " paper " in l + " " and "demix" in l]
    check(make.returncode == 0 and len(line) == 1 and "--overwrite" not in line[0],
          f"make paper: {line or make.stdout + make.stderr}")
    if failures:
        print("\n".join(failures))
        print(f"{len(failures)} failure(s)")
        return 1
    print("paper folders ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
