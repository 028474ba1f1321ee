#!/usr/bin/python3
"""Fabricates three plausible run folders (mu0.2/, mu0.5/, mu0.8/) in the
layout the demix engine writes, for testing tools/paper_figures.py.

    /usr/bin/python3 tools/make_fake_paper_run.py OUTDIR [--quick] [--break-claims] [--body NAME]
                                                  [--seeds K] [--spread X]

The data are synthetic, shaped so that every claim of the paper holds: small
particles sink and large ones rise, faster for higher mu, with a jag at the
bar's period; P_B grows with mu; Pi(t) swings with the bar; the x-y field peaks
near the bar's edge at ~1e-3 m/s and the x-z field at ~2.5e-4 m/s.
--break-claims turns C1 (small sink), C4 (stronger for higher mu), C6 (P_B
grows) and C9 (x-z speeds) false. --quick makes 40 s runs marked "quick", too
short for the spectral tests (C3, C7). --body NAME names the moving body
NAME (default "bar"), its time series column NAME_displacement, and puts before
it a static body named "bar" (a plate high on the right wall) that the tools
must not take for the stirring bar. --seeds K (K > 1) writes K realisations
per mu into mu<mu>/seed<k>/, each with its own noise and its segregation and
mixing strength scaled by 1 + X z (z standard normal, one per realisation;
--spread X, default 0.02).
"""

import argparse
import json
import os

import numpy as np

BOX = (0.2, 0.4, 0.2)
R_MIN, R_MAX = 0.005, 0.015
TRAVEL, SPEED = 0.1, 0.01
PERIOD = 2 * TRAVEL / SPEED
SAMPLE = 0.05
BAR_FRONT, BAR_HEIGHT = 0.05, 0.05
N = 300
PARTICLE_COLUMNS = "id,radius,x,y,z,vx,vy,vz,wx,wy,wz"
DECOY = {"name": "bar", "motion": {"type": "static"},
         "rectangles": [{"origin": [BOX[0], 0.3, 0.0], "u": [0.0, 0.05, 0.0],
                         "v": [0.0, 0.0, BOX[2]]}]}


def triangle(t):
    phase = np.mod(t * SPEED, 2 * TRAVEL)
    return np.where(phase <= TRAVEL, phase, 2 * TRAVEL - phase)


def write_table(path, header, columns, fmt="%.10g"):
    np.savetxt(path, np.column_stack(columns), delimiter=",", header=header, comments="", fmt=fmt)


def packing(rng):
    """N non-overlapping spheres in a bed up to y = 0.13 m, clear of the bar."""
    pos, rad = [], []
    while len(pos) < N:
        r = rng.uniform(R_MIN, R_MAX)
        p = np.array([rng.uniform(r, BOX[0] - r), rng.uniform(r, 0.16), rng.uniform(r, BOX[2] - r)])
        if p[0] < BAR_FRONT + r and p[1] < BAR_HEIGHT + r:
            continue
        if pos and np.min(np.linalg.norm(np.array(pos) - p, axis=1) - np.array(rad) - r) < 0:
            continue
        pos.append(p)
        rad.append(r)
    return np.array(pos), np.array(rad)


def write_particles(path, pos, rad, rng):
    n = len(rad)
    v = rng.normal(0, 1e-3, (n, 3))
    w = rng.normal(0, 1e-2, (n, 3))
    write_table(path, PARTICLE_COLUMNS,
                [np.arange(1, n + 1), rad, pos[:, 0], pos[:, 1], pos[:, 2], v[:, 0], v[:, 1],
                 v[:, 2], w[:, 0], w[:, 1], w[:, 2]])


def write_field(path, names, n_a, n_b, va_vb_count):
    rows = []
    for i in range(n_a):
        for j in range(n_b):
            a, b = (i + 0.5) * 0.01, (j + 0.5) * 0.01
            va, vb, c = va_vb_count(a, b)
            va, vb = (va, vb) if c else (0.0, 0.0)
            # Every cell with particles holds them at every sample: the
            # coarse-grained field and the time mean are the conditional mean.
            rows.append((a, b, va, vb, c, va, vb, va, vb, 1.0 if c else 0.0))
    rows = np.array(rows)
    x, y = names
    write_table(path, f"{x},{y},v{x},v{y},count,v{x}_cg,v{y}_cg,v{x}_t,v{y}_t,occupancy",
                [rows[:, k] for k in range(4)] + [rows[:, 4].astype(int)]
                + [rows[:, k] for k in range(5, 10)],
                fmt=["%.10g"] * 4 + ["%d"] + ["%.10g"] * 5)


def write_timeseries(folder, t, s, broken, rng, body):
    """timeseries.csv; returns Pi_x, Pi_y, Pi_z."""
    duration = t[-1]
    bar = triangle(t)
    jag = bar / TRAVEL
    frac = t / duration
    noise = lambda a: rng.normal(0, a, len(t))  # noqa: E731
    y_small = 0.05 + (1 if broken else -1) * 0.01 * s * frac + 0.002 * jag + noise(2e-4)
    y_large = 0.08 + 0.02 * s * frac + 0.003 * jag + noise(2e-4)
    y_all = 0.065 + 0.002 * jag + noise(1e-4)
    h_pb = 0.13 + 0.01 * jag + noise(2e-4)
    pi = 1e-3 * s * (0.6 + 0.4 * np.sin(np.pi * t / PERIOD) ** 2) * (1 + noise(0.03))
    pi_x, pi_y = 0.7 * pi, 0.6 * pi
    pi_z = np.sqrt(1 - 0.49 - 0.36) * pi
    ke = 1e-4 * s * (1 + jag) + noise(1e-6) ** 2
    cols = [t, ke, 0.3 * ke, np.full(len(t), 3 * N), 0.01 + 0.01 * jag, bar, pi_x, pi_y, pi_z,
            pi, y_small, y_large, y_all, h_pb, y_small / h_pb, y_large / h_pb, y_all / h_pb]
    write_table(os.path.join(folder, "timeseries.csv"),
                "t,kinetic_energy,rotational_energy,contacts,max_relative_overlap,"
                f"{body}_displacement,Pi_x,Pi_y,Pi_z,Pi,y_small,y_large,y_all,H_PB,Y_small,"
                "Y_large,Y_all", cols)
    return pi_x, pi_y, pi_z


def write_packings(folder, s, quick, rng):
    """particles_initial.csv, particles_final.csv (small ones sunk, large ones
    risen) and the snapshot (the bar forward); returns the radii."""
    pos, rad = packing(np.random.default_rng(1234))  # the same initial packing for every mu
    write_particles(os.path.join(folder, "particles_initial.csv"), pos, rad, rng)
    final = pos.copy()
    small, large = rad < R_MIN + 0.2 * (R_MAX - R_MIN), rad > R_MAX - 0.2 * (R_MAX - R_MIN)
    final[small, 1] = np.maximum(rad[small], final[small, 1] - 0.01 * s)
    final[large, 1] += 0.02 * s
    write_particles(os.path.join(folder, "particles_final.csv"), final, rad, rng)
    t_snap = 10.0 if quick else 190.0
    snap = pos.copy()
    under = (snap[:, 0] < BAR_FRONT + TRAVEL + rad) & (snap[:, 1] < BAR_HEIGHT + rad)
    snap[under, 1] += BAR_HEIGHT
    write_particles(os.path.join(folder, f"particles_t{t_snap:g}.csv"), snap, rad, rng)
    return rad


def write_fields(folder, samples, broken):
    """The three velocity fields: a vortex in the bed and a jet along the bar
    edge's path in x-y, ~2.5e-4 m/s in x-z (6e-3 if broken)."""
    def bed_count(y):  # particle-samples of a cell in the bed, none above it
        return int(samples * 5) if y < 0.14 else 0

    def xy(x, y):  # a vortex in the bed plus a jet along the bar edge's path
        if x < BAR_FRONT and y < BAR_HEIGHT:
            return 0.0, 0.0, 0
        dx, dy = x - 0.11, y - 0.08
        vort = 6e-4 * np.exp(-(dx * dx + dy * dy) / 0.003)
        jet = 1.1e-3 * np.exp(-((y - BAR_HEIGHT) / 0.01) ** 2) * (BAR_FRONT <= x <= 0.16)
        return -vort * dy / 0.05 + jet, vort * dx / 0.05, bed_count(y)

    def xz(x, z):
        mag = (6e-3 if broken else 2.5e-4) * np.sin(np.pi * x / BOX[0]) \
            * np.sin(2 * np.pi * z / BOX[2])
        return mag, 0.3 * mag, int(samples * 20)

    def yz(y, z):
        return 2e-4 * np.sin(2 * np.pi * z / BOX[2]), 1e-4, bed_count(y)

    write_field(os.path.join(folder, "velocity_field_xy.csv"), "xy", 20, 40, xy)
    write_field(os.path.join(folder, "velocity_field_xz.csv"), "xz", 20, 20, xz)
    write_field(os.path.join(folder, "velocity_field_yz.csv"), "yz", 40, 20, yz)


def write_trajectories(folder, t):
    frac = t / t[-1]
    rows = []
    for k, pid in enumerate([7, 123, 250]):
        phase = 2 * np.pi * t / (PERIOD * (3 + k))
        rows.append(np.column_stack([t, np.full(len(t), pid), 0.11 + 0.04 * np.cos(phase),
                                     0.08 + 0.03 * np.sin(phase), 0.05 + 0.05 * k + 0.01 * frac]))
    rows = np.concatenate(rows)
    order = np.lexsort((rows[:, 1], rows[:, 0]))
    write_table(os.path.join(folder, "trajectories.csv"), "t,id,x,y,z",
                [rows[order, c] for c in range(5)])


def write_histogram(folder, rad):
    edges = np.linspace(R_MIN, R_MAX, 11)
    counts, _ = np.histogram(rad, bins=edges)
    write_table(os.path.join(folder, "radius_histogram.csv"), "r_lo,r_hi,count",
                [edges[:-1], edges[1:], counts], fmt=["%.17g", "%.17g", "%d"])


def write_summary(folder, mu, quick, duration, pb, body):
    steps = int(duration / 2e-5)
    summary = {
        "scenario": {
            "material": {"friction": mu, "density": 700.0},
            "domain": {"size": list(BOX)},
            "particles": {"count": N, "radius": {"distribution": "uniform", "min": R_MIN,
                                                 "max": R_MAX}},
            "simulation": {"duration": duration},
            "output": {"sample_interval": SAMPLE},
            "body": ([] if body == "bar" else [DECOY]) + [{
                "name": body,
                "rectangles": [
                    {"origin": [BAR_FRONT, 0.0, 0.0], "u": [0.0, BAR_HEIGHT, 0.0],
                     "v": [0.0, 0.0, BOX[2]]},
                    {"origin": [BAR_FRONT - 0.2, BAR_HEIGHT, 0.0], "u": [0.2, 0.0, 0.0],
                     "v": [0.0, 0.0, BOX[2]]}],
                "motion": {"type": "triangle", "direction": [1, 0, 0], "speed": SPEED,
                           "travel": TRAVEL}}],
        },
        "P_B": float(np.sqrt(sum(p * p for p in pb))), "P_B_x": pb[0], "P_B_y": pb[1],
        "P_B_z": pb[2], "wall_seconds": 1000.0 * (1 + mu), "particle_steps_per_second": 2.5e6,
        "max_relative_overlap": 0.03, "mean_relative_overlap": 0.004, "dt": 2e-5,
        "contact_time": 4e-4, "steps": steps, "quick": quick, "fake": True,
    }
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)


def make_run(folder, mu, quick, broken, seed, body="bar", spread=0.0):
    os.makedirs(folder, exist_ok=True)
    rng = np.random.default_rng(seed)
    duration = 40.0 if quick else 200.0
    t = np.round(np.arange(0.0, duration + SAMPLE / 2, SAMPLE), 10)
    s = (1.3 - mu) if broken else (0.3 + mu)  # segregation and mixing strength
    s *= 1.0 + spread * rng.normal()
    pis = write_timeseries(folder, t, s, broken, rng, body)
    pb = [float(np.sqrt(np.trapz(p ** 2, t) / duration)) for p in pis]
    rad = write_packings(folder, s, quick, rng)
    write_fields(folder, len(t), broken)
    write_trajectories(folder, t)
    write_histogram(folder, rad)
    write_summary(folder, mu, quick, duration, pb, body)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("outdir")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--break-claims", action="store_true")
    ap.add_argument("--body", default="bar", help="name of the moving body")
    ap.add_argument("--seeds", type=int, default=1, help="realisations per mu")
    ap.add_argument("--spread", type=float, default=0.02,
                    help="relative spread of the strength between realisations")
    args = ap.parse_args()
    for k, mu in enumerate((0.2, 0.5, 0.8)):
        if args.seeds == 1:
            make_run(os.path.join(args.outdir, f"mu{mu:g}"), mu, args.quick, args.break_claims,
                     10 + k, args.body)
            continue
        for j in range(args.seeds):
            make_run(os.path.join(args.outdir, f"mu{mu:g}", f"seed{j}"), mu, args.quick,
                     args.break_claims, 100 * j + 10 + k, args.body, args.spread)


if __name__ == "__main__":
    main()
