#!/usr/bin/python3
"""`demix validate` refuses whatever `demix run` refuses at its start (issue 9).

usage: check_agreement.py DEMIX CASES_DIR SCENARIOS_DIR SCRATCH_DIR

Inputs: the scenario (and --set options) of every row of cases.txt, every
scenarios/*.toml, and the good scenarios near the edges in agreement/*.toml.
Each is given to `demix validate`. If validate refuses it (exit 2), `demix run`
must refuse it too, with exit 2, before doing anything. If validate accepts it,
both `demix validate` and `demix run` (into a scratch folder) are given it again
with a tiny duration and no settling, and both must accept it (exit 0).
"""
import glob
import os
import shlex
import subprocess
import sys

# Short runs: the first steps only, so that what run checks at its start is reached.
SHORT = ["--set", "simulation.duration=1e-4", "--set", "preparation.settle=false"]

# Inputs on which the two are known to disagree, with the reason. Each passes
# while it still disagrees in the way stated, and also once they agree (then the
# mark is to be removed).
KNOWN = {
    # Issue 9 section 1: the paper's measures refuse equal radii
    # (SegregationMeter: need 0 < r_min < r_max), so run fails with exit 1;
    # validate accepts the scenario, as it should once the analysis accepts them.
    "agreement/one_radius": "SegregationMeter",
}


# Scenarios too large to place twice in a test (validate, then run): checked
# with fewer particles, every other key as written.
FEWER = {
    # 1.6 million spheres take minutes to place, more under the sanitizers.
    "scenarios/bed-1.6M": ["--set", "particles.count=16000"],
}


def case_inputs(cases_dir):
    """(name, scenario, --set options) of each row of cases.txt."""
    with open(os.path.join(cases_dir, "cases.txt"), encoding="utf-8") as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            cols = [c.strip() for c in line.rstrip("\n").split(" | ")]
            name, args = cols[0], shlex.split(cols[3])[1:]  # without the subcommand
            scenario, sets, k = None, [], 0
            while k < len(args):
                a = args[k]
                if a in ("--set", "--out", "--threads"):
                    if a == "--set":
                        sets += ["--set", args[k + 1]]
                    k += 2
                    continue
                if not a.startswith("--"):
                    scenario = a.replace("@", os.path.join(cases_dir, name))
                k += 1
            yield name, scenario, sets


def demix(binary, args, cwd, timeout=120):
    """Exit code and stderr of demix; a run that takes too long counts as accepted."""
    try:
        p = subprocess.run([binary] + args, cwd=cwd, capture_output=True, text=True,
                           errors="replace", timeout=timeout)
        return p.returncode, p.stderr.strip()
    except subprocess.TimeoutExpired:
        return None, "(still running after {} s)".format(timeout)


def check(binary, name, scenario, sets, cwd, scratch):
    """None if validate and run agree on the input, else what differs."""
    out = ["--out", os.path.join(scratch, name.replace("/", "_")), "--quiet", "--overwrite"]
    v, v_err = demix(binary, ["validate", scenario] + sets, cwd)
    if v == 2:
        r, r_err = demix(binary, ["run", scenario] + sets + out, cwd)
        if r == 2:
            return None
        return "validate refuses it ({}), run {}: {}".format(v_err.splitlines()[0], r, r_err)
    if v != 0:
        return "validate exits {}: {}".format(v, v_err)
    v, v_err = demix(binary, ["validate", scenario] + sets + SHORT, cwd)
    r, r_err = demix(binary, ["run", scenario] + sets + SHORT + out, cwd)
    if v == 0 and r == 0:
        return None
    return "validate exits {}{}, run exits {}: {}".format(v, "" if v == 0 else ": " + v_err, r,
                                                         r_err)


def main():
    binary, cases_dir, scenarios_dir, scratch = (os.path.abspath(a) for a in sys.argv[1:5])
    os.makedirs(scratch, exist_ok=True)
    inputs = list(case_inputs(cases_dir))
    for path in sorted(glob.glob(os.path.join(scenarios_dir, "*.toml"))):
        name = "scenarios/" + os.path.basename(path)[:-5]
        inputs.append((name, path, FEWER.get(name, [])))
    for path in sorted(glob.glob(os.path.join(cases_dir, "agreement", "*.toml"))):
        inputs.append(("agreement/" + os.path.basename(path)[:-5], path, []))
    failures = []
    for name, scenario, sets in inputs:
        problem = check(binary, name, scenario, sets, cases_dir, scratch)
        if name in KNOWN:
            if problem is None:
                print("{}: validate and run agree now: remove it from KNOWN".format(name))
            elif KNOWN[name] in problem:
                print("{}: known disagreement ({})".format(name, problem))
                continue
        if problem:
            failures.append("{}: {}".format(name, problem))
    print("{} inputs, {} disagreements".format(len(inputs), len(failures)))
    for f in failures:
        print("DISAGREE " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
