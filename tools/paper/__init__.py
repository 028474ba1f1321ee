"""Figures 2-9 of Dziugys et al. (2005), the paper's claims and a report, from
demix run folders (docs/analysis.md, "Figures and the report").

- runs.py: a run folder (summary.json, timeseries.csv, the analysis CSVs) and
  its bodies, found from the run's resolved scenario;
- figures.py: the 14 figures;
- claims.py: the claims C1-C9, one function each;
- report.py: report.html and claims.json.

tools/paper_figures.py is the command line.
"""
