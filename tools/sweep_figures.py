#!/usr/bin/python3
"""The summary of a sweep: DIR/sweep.json and a figure of each scalar measure
against each varied key, from the runs that DIR/study.json lists.

    /usr/bin/python3 tools/sweep_figures.py DIR [--no-figures]

`demix sweep` runs it when its runs have ended (docs/analysis.md, "Sweeps").
sweep.json lists every run (its values, seed, folder, exit code, whether it
is complete and the scalar measures of its summary.json) and gives each grid
point's mean, 95 % Student-t interval and n over its complete runs; a run
that failed is listed and counts in no interval. Exit status 0 when
sweep.json was written, 1 when a complete run's summary.json could not be
read, 2 without DIR/study.json.
"""

import argparse
import os
import sys

from paper.sweep import write_sweep


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("outdir", help="the sweep's folder (holding study.json)")
    ap.add_argument("--no-figures", action="store_true", help="sweep.json only")
    args = ap.parse_args(argv)
    if not os.path.isfile(os.path.join(args.outdir, "study.json")):
        print(f"sweep_figures: no study.json in {args.outdir}", file=sys.stderr)
        return 2
    problems = []
    drawn = write_sweep(args.outdir, problems, figures=not args.no_figures)
    for p in problems:
        print(f"sweep_figures: {p}", file=sys.stderr)
    print(f"sweep_figures: {os.path.join(args.outdir, 'sweep.json')}, {len(drawn)} figures")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
