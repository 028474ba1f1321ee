#!/usr/bin/python3
"""A picture of a run's particles, coloured by radius.

    /usr/bin/python3 tools/snapshot.py RUN_DIR OUT.png [--plane xy|xz] [--file particles_final.csv]

Scatter of the particle centres projected on the plane (x-y by default: the
drum's cross-section; x-z: the mixer seen from above), each drawn at its
radius to scale, coloured by radius (m).
"""
import argparse
import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("out")
    ap.add_argument("--plane", default="xy", choices=["xy", "xz"])
    ap.add_argument("--file", default="particles_final.csv")
    a = ap.parse_args()
    rows = list(csv.DictReader(open(Path(a.run) / a.file)))
    u, v = a.plane[0], a.plane[1]
    # draw the deepest particles first, so the nearest are on top
    depth = "z" if a.plane == "xy" else "y"
    rows.sort(key=lambda r: -float(r[depth]) if a.plane == "xy" else float(r[depth]))
    xy = [(float(r[u]), float(r[v])) for r in rows]
    radius = [float(r["radius"]) for r in rows]
    fig, ax = plt.subplots(figsize=(4.5, 4.5), dpi=120)
    d = [2 * r for r in radius]
    coll = EllipseCollection(d, d, 0.0, units="xy", offsets=xy, offset_transform=ax.transData,
                             cmap="viridis", edgecolors="k", linewidths=0.2)
    coll.set_array(radius)
    ax.add_collection(coll)
    ax.set_xlim(min(p[0] for p in xy) - 0.02, max(p[0] for p in xy) + 0.02)
    ax.set_ylim(min(p[1] for p in xy) - 0.02, max(p[1] for p in xy) + 0.02)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{u} (m)")
    ax.set_ylabel(f"{v} (m)")
    fig.colorbar(coll, ax=ax, label="radius (m)", shrink=0.8)
    fig.tight_layout()
    fig.savefig(a.out)


if __name__ == "__main__":
    main()
