#!/usr/bin/python3
"""Runs one row of cases.txt through the real demix binary and checks it.

usage: check_case.py DEMIX CASES_DIR SCRATCH_DIR NAME

The case passes when demix exits with the expected code, its stderr holds the
expected substring (in which \\n stands for a line break: the line of the file
and the caret under it), the message is short (at most 6 lines: the message, the
offending line, the caret) and nothing on stderr looks like a crash, an
uncaught exception or a sanitizer report.
"""
import os
import shlex
import shutil
import subprocess
import sys

CRASH_SIGNS = ("terminate called", "Aborted", "Segmentation fault", "core dumped",
               "AddressSanitizer", "LeakSanitizer", "runtime error:", "std::bad_alloc")


def row(cases_dir, name):
    with open(os.path.join(cases_dir, "cases.txt"), encoding="utf-8") as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            cols = [c.strip() for c in line.rstrip("\n").split(" | ")]
            if cols[0] == name:
                return int(cols[1]), cols[2].replace("\\n", "\n"), cols[3]
    sys.exit(f"no case {name} in cases.txt")


def main():
    demix, cases_dir, scratch = (os.path.abspath(a) for a in sys.argv[1:4])
    name = sys.argv[4]
    code, message, args = row(cases_dir, name)
    out = os.path.join(scratch, name)
    shutil.rmtree(out, ignore_errors=True)
    argv = [demix] + [a.replace("@", os.path.join(cases_dir, name)).replace("OUT", out)
                      for a in shlex.split(args)]
    p = subprocess.run(argv, cwd=cases_dir, capture_output=True, text=True, errors="replace",
                       timeout=60)
    err = p.stderr.strip()
    problems = []
    if p.returncode != code:
        problems.append(f"exit code {p.returncode}, expected {code}")
    if message not in err:
        problems.append(f"message lacks: {message}")
    if len(err.splitlines()) > 6:
        problems.append(f"message of {len(err.splitlines())} lines (at most 6)")
    problems += [f"crash sign: {s}" for s in CRASH_SIGNS if s in err]
    print("$ " + " ".join(shlex.quote(a) for a in argv))
    print(f"exit {p.returncode}\nstderr:\n{err}")
    if problems:
        print("FAILED: " + "; ".join(problems))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
