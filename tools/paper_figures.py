#!/usr/bin/python3
"""Figures 2-9 of Dziugys et al. (2005) and a report, from demix run folders.

    /usr/bin/python3 tools/paper_figures.py OUTDIR [--quick]

OUTDIR holds one run folder per friction coefficient (mu0.2/, mu0.5/, mu0.8/),
or one per seed of each (mu0.2/seed0/, mu0.2/seed1/, ...), each with summary.json, timeseries.csv, particles_initial.csv,
particles_final.csv, particles_t<time>.csv, velocity_field_{xy,xz,yz}.csv,
trajectories.csv and radius_histogram.csv (docs/analysis.md gives the columns).

Writes OUTDIR/figures/*.png, OUTDIR/report.html (the figures with the paper's
captions, the parameters of every run and the paper's claims checked against
our numbers) and OUTDIR/claims.json (the same claims table, for tools and
notes): every number as its mean over the seeds, 95 % Student-t interval and
n, every claim with its verdict. With OUTDIR/study.json (a study of
`demix paper`), also OUTDIR/sweep.json and the figures of the sweep over μ
(tools/sweep_figures.py). --quick (or "quick": true in a summary.json) marks the report as a
shortened run, not the paper's 200 s.

Draws what it can: a missing input is named in the report and on stderr, and
the exit status is then 1 (0 when everything was drawn). The work is done by
the package tools/paper/ (runs, figures, claims, report).
"""

import argparse
import os
import sys

from paper.claims import evaluate_claims
from paper.figures import draw_all
from paper.report import FIGURES, OPTIONAL_FIGURES, write_json, write_report
from paper.runs import load_ensembles, realisations
from paper.stats import INTERVAL_TEXT
from paper.sweep import write_sweep


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("outdir", help="folder holding the mu*/ run folders")
    ap.add_argument("--quick", action="store_true", help="mark the report as a shortened run")
    args = ap.parse_args(argv)
    outdir = args.outdir
    problems = []
    if not os.path.isdir(outdir):
        print(f"paper_figures: {outdir} is not a folder", file=sys.stderr)
        return 2
    ensembles = load_ensembles(outdir, problems)
    if not ensembles:
        print(f"paper_figures: no run folders (mu*/summary.json or mu*/seed*/summary.json) in "
              f"{outdir}", file=sys.stderr)
        return 2
    runs = [r for e in ensembles for r in e.runs]
    quick = args.quick or any(r.quick for r in runs)
    seeds = sorted({len(e.runs) for e in ensembles})
    seeds_text = (f"{seeds[0]} seed{'s' if seeds[0] > 1 else ''} per μ" if len(seeds) == 1
                  else f"{seeds[0]}-{seeds[-1]} seeds per μ")

    drawn = draw_all(ensembles, outdir)
    claims = evaluate_claims(realisations(ensembles))
    if os.path.exists(os.path.join(outdir, "study.json")):
        write_sweep(outdir, problems)
    problems = sorted(set(problems))
    # The fields' other conventions are optional: runs of an older demix lack them.
    missing = [name for name, _, _ in FIGURES if name not in drawn and name not in OPTIONAL_FIGURES]
    write_json(os.path.join(outdir, "claims.json"),
               {"quick": quick, "seeds": max(seeds), "interval": INTERVAL_TEXT,
                "runs": [{"mu": r.mu, "folder": r.name, "seed": r.seed} for r in runs],
                "claims": claims, "figures": drawn, "missing_figures": missing,
                "problems": problems})
    write_report(outdir, ensembles, claims, drawn, problems, quick, seeds_text)
    for p in problems:
        print(f"paper_figures: {p}", file=sys.stderr)
    count = {v: sum(c["verdict"] == v for c in claims)
             for v in ("holds", "contradicted", "not resolved")}
    print(f"paper_figures: {len(drawn)} figures, {len(claims)} claims over {seeds_text}: "
          + ", ".join(f"{n} {v}" for v, n in count.items())
          + f"{' (QUICK RUN)' if quick else ''}: {os.path.join(outdir, 'report.html')}")
    return 1 if missing or problems else 0


if __name__ == "__main__":
    sys.exit(main())
