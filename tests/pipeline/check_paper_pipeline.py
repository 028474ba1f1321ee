#!/usr/bin/python3
"""Runs `demix paper --quick` on a reduced case and checks its outputs.

Usage: check_paper_pipeline.py DEMIX_BINARY OUTDIR

The reduced case: 300 particles, 0.3 s of settling, 0.6 s of stirring (the
bar moves 6 mm). It checks that each run folder has every file with every
documented column, all values finite (NaN only where a size class is empty),
that summary.json has the documented keys, and that the study wrote every
figure, report.html and claims.json.
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys

TIMESERIES = ("t,kinetic_energy,rotational_energy,contacts,max_relative_overlap,bar_displacement,"
              "Pi_x,Pi_y,Pi_z,Pi,y_small,y_large,y_all,H_PB,Y_small,Y_large,Y_all").split(",")
FILES = {
    "particles_initial.csv": "id,radius,x,y,z,vx,vy,vz,wx,wy,wz",
    "particles_final.csv": "id,radius,x,y,z,vx,vy,vz,wx,wy,wz",
    "particles_t0.5.csv": "id,radius,x,y,z,vx,vy,vz,wx,wy,wz",
    "velocity_field_xy.csv": "x,y,vx,vy,count",
    "velocity_field_xz.csv": "x,z,vx,vz,count",
    "velocity_field_yz.csv": "y,z,vy,vz,count",
    "trajectories.csv": "t,id,x,y,z",
    "radius_histogram.csv": "r_lo,r_hi,count",
}
SUMMARY_KEYS = ["scenario", "contact_time", "dt", "steps", "k_n", "k_t", "gamma_n", "gamma_t",
                "wall_seconds", "particle_steps_per_second", "max_relative_overlap",
                "mean_relative_overlap", "final_kinetic_energy", "preparation",
                "P_B", "P_B_x", "P_B_y", "P_B_z"]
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


def main():
    demix, out = sys.argv[1], sys.argv[2]
    shutil.rmtree(out, ignore_errors=True)
    args = [demix, "paper", "--out", out, "--quick", "--quiet",
            "--set", "particles.count=300", "--set", "simulation.duration=0.6",
            "--set", "output.snapshots=[0.5]", "--set", "preparation.min_time=0.3",
            "--set", "preparation.max_time=0.3"]
    r = subprocess.run(args)
    check(r.returncode == 0, f"demix paper exited with {r.returncode}")
    for mu in ("mu0.2", "mu0.5", "mu0.8"):
        run = os.path.join(out, mu)
        rows = check_csv(os.path.join(run, "timeseries.csv"), TIMESERIES)
        check(len(rows) - 1 == 13, f"{run}: {len(rows) - 1} samples, expected 13 (t = 0, 0.05, ..., 0.6)")
        for name, header in FILES.items():
            check_csv(os.path.join(run, name), header.split(","))
        with open(os.path.join(run, "summary.json")) as f:
            summary = json.load(f)
        for k in SUMMARY_KEYS:
            check(k in summary, f"{run}/summary.json: no key {k}")
        check(summary["scenario"]["material"]["friction"] == float(mu[2:]), f"{run}: wrong friction")
    for fig in FIGURES:
        p = os.path.join(out, "figures", fig)
        check(os.path.isfile(p) and os.path.getsize(p) > 1000, f"figure {fig} missing or empty")
    for f in ("report.html", "claims.json", "study.json"):
        check(os.path.isfile(os.path.join(out, f)), f"{f} missing")
    if failures:
        print("\n".join(failures[:30]))
        print(f"{len(failures)} failure(s)")
        return 1
    print("pipeline ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
