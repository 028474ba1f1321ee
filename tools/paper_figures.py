#!/usr/bin/python3
"""Figures 2-9 of Dziugys et al. (2005) and a report, from demix run folders.

    /usr/bin/python3 tools/paper_figures.py OUTDIR [--quick]

OUTDIR holds one run folder per friction coefficient (mu0.2/, mu0.5/, mu0.8/),
each with summary.json, timeseries.csv, particles_initial.csv,
particles_final.csv, particles_t<time>.csv, velocity_field_{xy,xz,yz}.csv,
trajectories.csv and radius_histogram.csv (docs/analysis.md gives the columns).

Writes OUTDIR/figures/*.png, OUTDIR/report.html (the figures with the paper's
captions, the parameters of every run and the paper's claims checked against
our numbers) and OUTDIR/claims.json (the same claims table, for tools and
notes). --quick (or "quick": true in a summary.json) marks the report as a
shortened run, not the paper's 200 s.

Draws what it can: a missing input is named in the report and on stderr, and
the exit status is then 1 (0 when everything was drawn).
"""

import argparse
import html
import json
import math
import os
import re
import sys
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle, Polygon, Rectangle  # noqa: E402

# The paper's captions, copied from the text (../shared/paper).
CAPTIONS = {
    "fig2": "Fig. 2 Initial (a) position of the particles at t = 0 s in the box, the trajectory "
            "of motion of three random particles during the mixing process (b), the particle "
            "positions at t = 190 s when the moving bar is at its right-most position (c), and "
            "positions of the particles in the box at t = 200 s (d)",
    "fig3": "Fig. 3 Histogram of distribution of particle sizes",
    "fig4": "Fig. 4 Fields of particle velocities averaged over the simulation time in the "
            "x - y (a), x - z (b) and y - z planes (c)",
    "fig5": "Fig. 5 Evolution of average vertical positions ⟨y⟩ of small and large particles "
            "with different dynamic friction coefficient",
    "fig6": "Fig. 6 Evolution of average depth of the packed bed",
    "fig7": "Fig. 7 Evolution of normalized average vertical positions ⟨Y⟩ of small and large "
            "particles with different dynamic friction coefficients",
    "fig8": "Fig. 8 Evolution of time-dependent mixing parameter Π(t) for different values of "
            "dynamic friction coefficient μ",
    "fig9": "Fig. 9 Total mixing coefficients P_B versus dynamic friction coefficient μ",
}

# Claim criteria (stated in the report; docs/analysis.md explains them).
PEAK_RATIO_MIN = 10.0         # spectral peak at the bar's period over the local background
MIN_PERIODS_FOR_SPECTRUM = 5  # bar periods a run needs for the spectral test
XY_SPEED_RANGE = (3e-4, 3e-3)  # "of 1e-3 m/s order": within a factor ~3
XZ_SPEED_RANGE = (1e-4, 6e-4)  # "of the order of 2-3e-4 m/s": within a factor 2
EDGE_DISTANCE_MAX = 0.05       # m: "near the edge of the moving bar"
CELL_COUNT_FRACTION = 0.1      # cells with fewer particle-samples than this x median are noise
FIGURE_MU = 0.5                # the run drawn in Figs. 2-4

MU_COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"]


# ---------------------------------------------------------------- input ----

def read_csv(path):
    """A CSV file with a header line as {column: numpy array}."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # an empty body warns
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.size == 0:
        data = np.zeros((0, len(header)))
    if data.shape[1] != len(header):
        raise ValueError(f"{path}: {data.shape[1]} columns but a header of {len(header)}")
    return {name: data[:, k] for k, name in enumerate(header)}


def get(obj, dotted, default=None):
    """obj["a"]["b"] for "a.b" (or a flat key "a.b")."""
    if dotted in obj:
        return obj[dotted]
    cur = obj
    for part in dotted.split("."):
        if not isinstance(cur, dict) or part not in cur:
            return default
        cur = cur[part]
    return cur


class Run:
    """One run folder; inputs are read lazily and a missing one is recorded."""

    def __init__(self, folder, problems):
        self.folder = folder
        self.name = os.path.basename(os.path.normpath(folder))
        self.problems = problems
        with open(os.path.join(folder, "summary.json")) as f:
            self.summary = json.load(f)
        self.scenario = self.summary.get("scenario", {})
        mu = get(self.scenario, "material.friction")
        if mu is None:
            m = re.search(r"mu([0-9.]+)", self.name)
            mu = float(m.group(1)) if m else float("nan")
        self.mu = float(mu)
        size = get(self.scenario, "domain.size", [0.2, 0.4, 0.2])
        self.box = [float(s) for s in size]
        # The echo uses a scenario file's names (particles.radius.min, body);
        # runs of demix before 2026-12 wrote particles.radius_min and bodies.
        self.r_min = float(get(self.scenario, "particles.radius.min",
                               get(self.scenario, "particles.radius_min", 0.005)))
        self.r_max = float(get(self.scenario, "particles.radius.max",
                               get(self.scenario, "particles.radius_max", 0.015)))
        self.quick = bool(self.summary.get("quick", False))
        bodies = self.scenario.get("body", self.scenario.get("bodies", []))
        self.bar = next((b for b in bodies if b.get("name") == "bar"), None)
        self._cache = {}

    def path(self, name):
        return os.path.join(self.folder, name)

    def csv(self, name):
        """The table of file `name`, or None (recorded as a problem) if missing."""
        if name not in self._cache:
            try:
                self._cache[name] = read_csv(self.path(name))
            except (OSError, ValueError) as e:
                self.problems.append(f"{self.name}: cannot read {name}: {e}")
                self._cache[name] = None
        return self._cache[name]

    @property
    def ts(self):
        return self.csv("timeseries.csv")

    def snapshot(self):
        """(time, table) of the particles_t<time>.csv snapshot, or (None, None)."""
        found = []
        for f in os.listdir(self.folder):
            m = re.fullmatch(r"particles_t([0-9]+(?:\.[0-9]*)?(?:[eE][-+]?[0-9]+)?)\.csv", f)
            if m:
                found.append((float(m.group(1)), f))
        if not found:
            self.problems.append(f"{self.name}: no particles_t*.csv snapshot")
            return None, None
        t, f = min(found, key=lambda p: abs(p[0] - 190.0))
        return t, self.csv(f)

    # ---- the bar ----
    def motion(self):
        return (self.bar or {}).get("motion", {})

    def bar_direction(self):
        d = np.array(self.motion().get("direction", [1, 0, 0]), dtype=float)
        n = np.linalg.norm(d)
        return d / n if n > 0 else np.array([1.0, 0, 0])

    def bar_period(self):
        m = self.motion()
        if m.get("type") != "triangle" or not m.get("speed") or not m.get("travel"):
            return None
        return 2.0 * float(m["travel"]) / float(m["speed"])

    def bar_displacement(self, t):
        """Displacement of the bar along its direction at time t, m."""
        ts = self.ts
        if ts is not None and "bar_displacement" in ts and len(ts["t"]) > 0:
            return float(np.interp(t, ts["t"], ts["bar_displacement"]))
        m = self.motion()
        if m.get("type") == "triangle":
            speed, travel = float(m["speed"]), float(m["travel"])
            phase = (t * speed) % (2 * travel)
            return phase if phase <= travel else 2 * travel - phase
        return 0.0

    def bar_corners(self, displacement):
        """Per rectangle of the bar, its 4 corners (4 x 3 array) at a displacement."""
        if not self.bar:
            return []
        shift = displacement * self.bar_direction()
        out = []
        for r in self.bar.get("rectangles", []):
            o, u, v = (np.array(r[k], dtype=float) for k in ("origin", "u", "v"))
            out.append(np.array([o, o + u, o + u + v, o + v]) + shift)
        return out

    def bar_edge(self):
        """The bar's leading top edge at displacement 0 (the corner furthest
        along the motion, then highest), or None."""
        corners = self.bar_corners(0.0)
        if not corners:
            return None
        pts = np.concatenate(corners)
        d = self.bar_direction()
        lead = pts @ d
        front = pts[lead >= lead.max() - 1e-12]
        return front[np.argmax(front[:, 1])]

    def bar_travel(self):
        return float(self.motion().get("travel", 0.0))


def load_runs(outdir, problems):
    runs = []
    for entry in sorted(os.listdir(outdir)):
        folder = os.path.join(outdir, entry)
        if not os.path.isdir(folder) or not entry.startswith("mu"):
            continue
        if not os.path.exists(os.path.join(folder, "summary.json")):
            problems.append(f"{entry}: no summary.json, folder skipped")
            continue
        try:
            runs.append(Run(folder, problems))
        except (OSError, ValueError) as e:
            problems.append(f"{entry}: unreadable summary.json: {e}")
    runs.sort(key=lambda r: r.mu)
    return runs


def figure_run(runs):
    """The run drawn in Figs. 2-4: mu = 0.5, or the one nearest to it."""
    return min(runs, key=lambda r: abs(r.mu - FIGURE_MU)) if runs else None


# ------------------------------------------------------------- drawing ----

def draw_box(ax, run, axes=(0, 1)):
    box = run.box
    outline = Rectangle((0, 0), box[axes[0]], box[axes[1]], fill=False, lw=1.2, ec="k")
    ax.add_patch(outline)
    return outline


def draw_bar(ax, run, displacement, axes=(0, 1), clip=None, alpha=0.8, **style):
    """The bar projected onto the plane of `axes`: its walls as outlines (a wall
    seen edge-on is a line) over the filled bounding box of the walls, the
    solid the walls enclose for a piston-like bar such as the paper's."""
    corners = run.bar_corners(displacement)
    if not corners:
        return
    pts = np.concatenate(corners)[:, list(axes)]
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    fill = Rectangle(lo, *(hi - lo), fc=style.get("fc", "0.6"), ec="none", alpha=alpha,
                     zorder=3)
    patches = [fill] + [Polygon(c[:, list(axes)], closed=True, fill=False,
                                ec=style.get("ec", "0.15"), lw=1.5, ls=style.get("ls", "-"),
                                zorder=3) for c in corners]
    for patch in patches:
        ax.add_patch(patch)
        if clip is not None:
            patch.set_clip_path(clip)


def draw_packing(ax, run, table, displacement, title):
    """Spheres projected onto x-y as circles of true radius, far (small z) to
    near, coloured by radius, with the box and the bar."""
    order = np.argsort(table["z"])
    circles = [Circle((table["x"][i], table["y"][i]), table["radius"][i]) for i in order]
    coll = PatchCollection(circles, cmap="viridis", edgecolor="k", linewidth=0.2, zorder=2)
    coll.set_array(table["radius"][order])
    coll.set_clim(run.r_min, run.r_max)
    ax.add_collection(coll)
    outline = draw_box(ax, run)
    draw_bar(ax, run, displacement, clip=outline)
    ax.set_xlim(-0.01, run.box[0] + 0.01)
    ax.set_ylim(-0.01, run.box[1] + 0.01)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, fontsize=9)
    return coll


def save(fig, outdir, name, drawn):
    path = os.path.join(outdir, "figures", name)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    drawn.append(name)


def fig2_packings(run, outdir, drawn):
    """Figs. 2 a, c, d for one run; returns the file names written."""
    t_snap, snap = run.snapshot()
    t_end = float(get(run.scenario, "simulation.duration", float("nan")))
    ts = run.ts
    if ts is not None and len(ts["t"]):
        t_end = float(ts["t"][-1])
    for name, table, t, label in (
            ("fig2a_initial.png", run.csv("particles_initial.csv"), 0.0, "a"),
            ("fig2c_t190.png", snap, t_snap, "c"),
            ("fig2d_final.png", run.csv("particles_final.csv"), t_end, "d")):
        if table is None:
            continue
        fig, ax = plt.subplots(figsize=(4.2, 7.0))
        coll = draw_packing(ax, run, table, run.bar_displacement(t),
                            f"({label}) μ = {run.mu:g}, t = {t:g} s\n"
                            "x-y projection, circles of true radius, drawn far to near in z")
        fig.colorbar(coll, ax=ax, shrink=0.6, label="radius (m)")
        save(fig, outdir, name, drawn)


def fig2_all_mu(runs, outdir, drawn):
    """Initial, snapshot and final packings of every run, a row per run, cut
    a little above the highest sphere."""
    rows = []
    for run in runs:
        t_snap, snap = run.snapshot()
        ts = run.ts
        t_end = float(ts["t"][-1]) if ts is not None and len(ts["t"]) else float("nan")
        rows.append((run, ((run.csv("particles_initial.csv"), 0.0), (snap, t_snap),
                           (run.csv("particles_final.csv"), t_end))))
    tops = [float(np.max(tab["y"] + tab["radius"])) for _, cells in rows for tab, _ in cells
            if tab is not None and len(tab["y"])]
    top = min(max(r.box[1] for r in runs), max(tops) + 0.03) if tops else None
    fig, axs = plt.subplots(len(rows), 3, figsize=(10, 0.6 + 3.2 * len(rows)), squeeze=False)
    coll = None
    for k, (run, cells) in enumerate(rows):
        for j, (table, t) in enumerate(cells):
            ax = axs[k][j]
            if table is None:
                ax.set_axis_off()
                continue
            coll = draw_packing(ax, run, table, run.bar_displacement(t),
                                f"μ = {run.mu:g}, t = {t:g} s")
            if top is not None:
                ax.set_ylim(-0.01, top)
            if j > 0:
                ax.set_ylabel("")
    if coll is not None:
        fig.colorbar(coll, ax=axs.ravel().tolist(), shrink=0.5, label="radius (m)")
    save(fig, outdir, "fig2_all_mu.png", drawn)


def fig2b_trajectories(run, outdir, drawn):
    tr = run.csv("trajectories.csv")
    if tr is None:
        return
    fig, axs = plt.subplots(1, 3, figsize=(12, 5.5))
    for ax, (a, b) in zip(axs, ((0, 1), (0, 2), (2, 1))):
        names = "xyz"
        outline = draw_box(ax, run, (a, b))
        draw_bar(ax, run, 0.0, (a, b), clip=outline, alpha=0.3)
        for k, pid in enumerate(np.unique(tr["id"])):
            sel = tr["id"] == pid
            pa, pb = tr[names[a]][sel], tr[names[b]][sel]
            c = MU_COLOURS[k % len(MU_COLOURS)]
            ax.plot(pa, pb, color=c, lw=0.7, label=f"particle {int(pid)}")
            ax.plot(pa[:1], pb[:1], "o", color=c, ms=5)
            ax.plot(pa[-1:], pb[-1:], "s", color=c, ms=5)
        ax.set_xlim(-0.01, run.box[a] + 0.01)
        ax.set_ylim(-0.01, run.box[b] + 0.01)
        ax.set_aspect("equal")
        ax.set_xlabel(f"{names[a]} (m)")
        ax.set_ylabel(f"{names[b]} (m)")
        ax.set_title(f"{names[a]}-{names[b]} projection", fontsize=9)
    axs[0].legend(fontsize=7, loc="upper right")
    fig.suptitle(f"(b) trajectories of three random particles, μ = {run.mu:g} "
                 "(circle: start, square: end; grey: bar at its left-most position)", fontsize=9)
    save(fig, outdir, "fig2b_trajectories.png", drawn)


def fig3_histogram(run, outdir, drawn):
    h = run.csv("radius_histogram.csv")
    if h is None:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    widths = h["r_hi"] - h["r_lo"]
    ax.bar(h["r_lo"], h["count"], width=widths, align="edge", ec="k", fc="tab:blue", alpha=0.8)
    if len(h["count"]):
        ax.axhline(h["count"].sum() / len(h["count"]), color="k", ls="--", lw=1,
                   label="uniform (white noise) expectation")
        ax.legend(fontsize=8)
    ax.set_xlabel("radius r (m)")
    ax.set_ylabel("number of particles")
    ax.set_title(f"μ = {run.mu:g}, N = {int(h['count'].sum())}", fontsize=9)
    save(fig, outdir, "fig3_histogram.png", drawn)


def plane_field(run, plane):
    """(a, b, va, vb, count, cell) of a velocity field, as flat arrays."""
    f = run.csv(f"velocity_field_{plane}.csv")
    if f is None:
        return None
    cols = list(f.keys())
    a, b = f[cols[0]], f[cols[1]]
    ua = np.unique(a)
    cell = float(np.min(np.diff(ua))) if len(ua) > 1 else 0.01
    return a, b, f[cols[2]], f[cols[3]], f["count"], cell


def reliable_cells(count):
    """Cells with at least CELL_COUNT_FRACTION of the median non-empty count."""
    nonzero = count[count > 0]
    if len(nonzero) == 0:
        return np.zeros_like(count, dtype=bool)
    return count >= max(1.0, CELL_COUNT_FRACTION * float(np.median(nonzero)))


def fig4_field(run, plane, letter, outdir, drawn):
    data = plane_field(run, plane)
    if data is None:
        return
    a, b, va, vb, count, cell = data
    axes = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}[plane]
    sel = count > 0
    speed = np.hypot(va, vb)
    fig, ax = plt.subplots(figsize=(7, 6))
    outline = draw_box(ax, run, axes)
    if plane == "xy":  # the bar at both ends of its stroke
        draw_bar(ax, run, 0.0, axes, clip=outline, alpha=0.35)
        draw_bar(ax, run, run.bar_travel(), axes, clip=outline, fc="none", ls="--", alpha=1.0)
    vmax = float(speed[sel].max()) if sel.any() else 0.0
    if vmax > 0:
        # A few cells swept by the bar hold few, fast samples: scale the arrows
        # by the 95th percentile speed (one cell long) and shorten the longer
        # ones to 1.5 cells; the colour (log scale) keeps every true speed.
        ref_speed = float(np.percentile(speed[sel], 95)) or vmax
        scale = ref_speed / cell
        length = np.minimum(speed[sel], 1.5 * ref_speed)
        with np.errstate(invalid="ignore", divide="ignore"):
            shrink = np.where(speed[sel] > 0, length / speed[sel], 0.0)
        from matplotlib.colors import LogNorm
        vmin = max(float(speed[sel][speed[sel] > 0].min()) if (speed[sel] > 0).any() else vmax, vmax * 1e-3)
        q = ax.quiver(a[sel], b[sel], va[sel] * shrink, vb[sel] * shrink, np.maximum(speed[sel], vmin),
                      cmap="plasma", norm=LogNorm(vmin=vmin, vmax=vmax),
                      angles="xy", scale_units="xy", scale=scale, width=0.004, zorder=4)
        fig.colorbar(q, ax=ax, shrink=0.7, label="mean speed (m/s), log scale")
        ref = 10 ** math.floor(math.log10(ref_speed))
        ax.quiverkey(q, 0.80, -0.09, ref, f"{ref:.0e} m/s", labelpos="E", coordinates="axes")
    names = "xyz"
    # Show the box up to a little above the highest cell with particles.
    top_a = min(run.box[axes[0]], float(a[sel].max()) + 3 * cell) if sel.any() else run.box[axes[0]]
    top_b = min(run.box[axes[1]], float(b[sel].max()) + 3 * cell) if sel.any() else run.box[axes[1]]
    ax.set_xlim(-0.01, top_a + 0.01)
    ax.set_ylim(-0.01, top_b + 0.01)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{names[axes[0]]} (m)")
    ax.set_ylabel(f"{names[axes[1]]} (m)")
    ax.set_title(f"({letter}) {names[axes[0]]}-{names[axes[1]]} plane, μ = {run.mu:g}, "
                 f"max {vmax:.2g} m/s", fontsize=9, loc="left")
    save(fig, outdir, f"fig4{letter}_velocity_{plane}.png", drawn)


def time_series_figure(runs, outdir, drawn, name, columns, ylabel, styles=("-", "--", ":")):
    fig, ax = plt.subplots(figsize=(8, 4.5))
    any_drawn = False
    for k, run in enumerate(runs):
        ts = run.ts
        if ts is None:
            continue
        for col, style in zip(columns, styles):
            if col not in ts:
                run.problems.append(f"{run.name}: timeseries.csv has no column {col}")
                continue
            label = col.replace("_", " ")
            ax.plot(ts["t"], ts[col], style, color=MU_COLOURS[k % len(MU_COLOURS)], lw=0.9,
                    label=f"{label}, μ = {run.mu:g}")
            any_drawn = True
    if not any_drawn:
        plt.close(fig)
        return
    ax.set_xlabel("t (s)")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    save(fig, outdir, name, drawn)


def fig8_mixing(runs, outdir, drawn):
    with_ts = [r for r in runs if r.ts is not None and "Pi" in r.ts]
    if not with_ts:
        return
    fig, axs = plt.subplots(len(with_ts), 1, figsize=(8, 2.3 * len(with_ts) + 0.8), sharex=True,
                            squeeze=False)
    for k, (ax, run) in enumerate(zip(axs[:, 0], with_ts)):
        ts = run.ts
        ax.plot(ts["t"], ts["Pi"], color=MU_COLOURS[k % len(MU_COLOURS)], lw=0.8,
                label=f"Π(t), μ = {run.mu:g}")
        ax.set_ylabel("Π (m/s)")
        if "bar_displacement" in ts:
            tw = ax.twinx()
            tw.plot(ts["t"], ts["bar_displacement"], color="0.6", lw=0.6)
            tw.set_ylabel("bar displ. (m)", color="0.5", fontsize=8)
        ax.legend(fontsize=7, loc="upper left")
        ax.grid(alpha=0.3)
    axs[-1, 0].set_xlabel("t (s)")
    save(fig, outdir, "fig8_mixing.png", drawn)


def pb_values(run):
    s = run.summary
    return [float(s.get(k, float("nan"))) for k in ("P_B", "P_B_x", "P_B_y", "P_B_z")]


def fig9_pb(runs, outdir, drawn):
    if not runs:
        return
    mu = [r.mu for r in runs]
    vals = np.array([pb_values(r) for r in runs])
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for k, (label, marker) in enumerate((("P_B", "o"), ("P_B,x", "s"), ("P_B,y", "^"),
                                         ("P_B,z", "v"))):
        ax.plot(mu, vals[:, k], marker=marker, label=label)
    ax.set_xlabel("dynamic friction coefficient μ")
    ax.set_ylabel("total mixing coefficient (m/s)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    save(fig, outdir, "fig9_PB_vs_mu.png", drawn)


# -------------------------------------------------------------- claims ----

def window_delta(t, y, period):
    """Mean of y over the last window minus the mean over the first; the window
    is one bar period (so the bar's own swing averages out), or a quarter of the
    run if that is shorter than two periods. Returns (delta, window)."""
    duration = t[-1] - t[0]
    w = period if period and duration >= 2 * period else duration / 4
    first = y[t <= t[0] + w]
    last = y[t >= t[-1] - w]
    return float(np.mean(last) - np.mean(first)), float(w)


def peak_ratio(t, y, period):
    """Spectral power at the bar's frequency f_b (or 2 f_b) over the local
    background. The series is linearly detrended and Hann-windowed; the peak is
    the largest periodogram bin within one bin of k f_b, the background the
    median of the bins in [(k - 1/2) f_b, (k + 1/2) f_b] more than two bins from
    k f_b. Returns (best ratio, k of it) or (None, None) if the run holds fewer
    than MIN_PERIODS_FOR_SPECTRUM periods."""
    if not period or len(t) < 16:
        return None, None
    duration = t[-1] - t[0]
    if duration < MIN_PERIODS_FOR_SPECTRUM * period:
        return None, None
    dt = float(np.median(np.diff(t)))
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(y)
    if ok.sum() < 16:
        return None, None
    tt, yy = t[ok], y[ok]
    yy = yy - np.polyval(np.polyfit(tt, yy, 1), tt)
    power = np.abs(np.fft.rfft(yy * np.hanning(len(yy)))) ** 2
    df = 1.0 / (len(yy) * dt)
    best, best_k = 0.0, None
    for k in (1, 2):
        centre = k / period / df
        bins = np.arange(len(power))
        peak = power[np.abs(bins - centre) <= 1.0]
        band = (np.abs(bins - centre) > 2.0) & (bins >= centre - 0.5 / period / df) & \
               (bins <= centre + 0.5 / period / df) & (bins > 0)
        if len(peak) == 0 or band.sum() < 3:
            continue
        background = float(np.median(power[band]))
        ratio = float(peak.max() / background) if background > 0 else float("inf")
        if ratio > best:
            best, best_k = ratio, k
    return (best, best_k) if best_k else (None, None)


UNTESTABLE_SPECTRUM = (f"not testable: needs at least {MIN_PERIODS_FOR_SPECTRUM} bar periods "
                       "of data (and a triangle bar motion)")


def spectral_check(run, column):
    """The spectral test of a timeseries column: ({peak_ratio, harmonic}, passes,
    testable)."""
    ratio, k = peak_ratio(run.ts["t"], run.ts[column], run.bar_period())
    return ({"peak_ratio": ratio, "harmonic": k},
            ratio is not None and ratio >= PEAK_RATIO_MIN, ratio is not None)


def max_cell_speed(run, plane, b_above=None):
    """(max speed over reliable cells, a, b of that cell) or None; with
    b_above, only over the cells whose centre's b coordinate exceeds it."""
    data = plane_field(run, plane)
    if data is None:
        return None
    a, b, va, vb, count, _ = data
    sel = reliable_cells(count)
    if b_above is not None:
        sel = sel & (b > b_above)
    if not sel.any():
        return None
    speed = np.where(sel, np.hypot(va, vb), -1.0)
    k = int(np.argmax(speed))
    return float(speed[k]), float(a[k]), float(b[k])


def distance_to_segment(p, a, b):
    p, a, b = (np.asarray(v, dtype=float) for v in (p, a, b))
    ab = b - a
    s = 0.0 if not ab.any() else float(np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0, 1))
    return float(np.linalg.norm(p - (a + s * ab)))


def clean(x):
    """JSON-safe: NaN and inf become None, numpy scalars plain numbers."""
    if isinstance(x, dict):
        return {k: clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [clean(v) for v in x]
    if isinstance(x, (np.floating, float)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    return x


def increasing(values):
    return len(values) >= 2 and all(b > a for a, b in zip(values, values[1:]))


def evaluate_claims(runs):
    claims = []

    def claim(cid, text, criterion, measured, holds, note=""):
        claims.append(dict(id=cid, claim=text, criterion=criterion, measured=clean(measured),
                           holds=bool(holds), note=note))

    key = {r: f"mu={r.mu:g}" for r in runs}
    needed = ("y_small", "y_large", "Y_small", "Y_large", "Pi")
    with_ts = [r for r in runs if r.ts is not None and all(c in r.ts for c in needed)
               and len(r.ts["t"]) > 1]
    missing_note = "" if len(with_ts) == len(runs) else "some runs lack timeseries.csv columns"
    delta = {}
    for r in with_ts:
        t = r.ts["t"]
        ds, w = window_delta(t, r.ts["y_small"], r.bar_period())
        dl, _ = window_delta(t, r.ts["y_large"], r.bar_period())
        dys, _ = window_delta(t, r.ts["Y_small"], r.bar_period())
        dyl, _ = window_delta(t, r.ts["Y_large"], r.bar_period())
        delta[r] = dict(dy_small=ds, dy_large=dl, dY_small=dys, dY_large=dyl, window_s=w)
    window_text = ("Δ = mean over the last bar period − mean over the first (a quarter of the "
                   "run if it is shorter than two periods)")

    claim("C1", "Small particles sink over the run (⟨y_small⟩ falls)",
          f"Δ⟨y_small⟩ < 0 for every μ; {window_text}",
          {key[r]: {"dy_small_m": d["dy_small"], "dY_small": d["dY_small"],
                    "window_s": d["window_s"]} for r, d in delta.items()},
          bool(delta) and len(delta) == len(runs) and all(d["dy_small"] < 0
                                                          for d in delta.values()),
          missing_note)
    claim("C2", "Large particles rise over the run (⟨y_large⟩ grows)",
          f"Δ⟨y_large⟩ > 0 for every μ; {window_text}",
          {key[r]: {"dy_large_m": d["dy_large"], "dY_large": d["dY_large"]}
           for r, d in delta.items()},
          bool(delta) and len(delta) == len(runs) and all(d["dy_large"] > 0
                                                          for d in delta.values()),
          missing_note)

    complete = bool(with_ts) and len(with_ts) == len(runs)
    jag, jag_ok, jag_note = {}, complete, missing_note
    for r in with_ts:
        jag[key[r]] = {}
        for col in ("y_small", "y_large"):
            entry, passes, testable = spectral_check(r, col)
            jag[key[r]][col] = entry
            jag_ok = jag_ok and passes
            jag_note = jag_note if testable else UNTESTABLE_SPECTRUM
    claim("C3", "The ⟨y⟩ curves are jagged with the bar's period",
          "for every μ, ⟨y_small⟩ and ⟨y_large⟩ (linearly detrended) have a spectral peak "
          f"at the bar frequency f_b or 2 f_b at least {PEAK_RATIO_MIN:g}× the median of the "
          "neighbouring bins (pure noise exceeds this with probability ~0.1 %)",
          jag, jag_ok, jag_note)

    mus = [r.mu for r in runs if r in delta]
    sep = [delta[r]["dy_large"] - delta[r]["dy_small"] for r in runs if r in delta]
    claim("C4", "Segregation is stronger for higher μ",
          "S(μ) = Δ⟨y_large⟩ − Δ⟨y_small⟩ increases strictly with μ over all runs",
          {f"mu={m:g}": {"S_m": s} for m, s in zip(mus, sep)},
          len(sep) == len(runs) and increasing(sep),
          "" if len(sep) >= 2 else "not testable: fewer than two runs")
    if len(mus) >= 2:
        lo, hi = runs[0], runs[-1]
        spread_large = abs(delta[hi]["dy_large"] - delta[lo]["dy_large"])
        spread_small = abs(delta[hi]["dy_small"] - delta[lo]["dy_small"])
    else:
        spread_large = spread_small = float("nan")
    claim("C5", "The μ dependence of segregation is more pronounced for large particles",
          "|Δ⟨y_large⟩(μ_max) − Δ⟨y_large⟩(μ_min)| > "
          "|Δ⟨y_small⟩(μ_max) − Δ⟨y_small⟩(μ_min)|",
          {"spread_large_m": spread_large, "spread_small_m": spread_small},
          len(mus) >= 2 and spread_large > spread_small,
          "" if len(mus) >= 2 else "not testable: fewer than two runs")

    pb = [pb_values(r) for r in runs]
    claim("C6", "Mixing (P_B) grows with μ",
          "P_B increases strictly with μ over all runs",
          {key[r]: {"P_B": v[0], "P_B_x": v[1], "P_B_y": v[2], "P_B_z": v[3]}
           for r, v in zip(runs, pb)},
          increasing([v[0] for v in pb]),
          "" if len(runs) >= 2 else "not testable: fewer than two runs")

    follow, follow_ok, follow_note = {}, complete, missing_note
    for r in with_ts:
        ts = r.ts
        entry, passes, testable = spectral_check(r, "Pi")
        follow_ok = follow_ok and passes
        follow_note = follow_note if testable else UNTESTABLE_SPECTRUM
        if "bar_displacement" in ts and len(ts["t"]) > 2:
            speed = np.abs(np.gradient(ts["bar_displacement"], ts["t"]))
            for name, other in (("corr_with_bar_displacement", ts["bar_displacement"]),
                                ("corr_with_bar_speed", speed)):
                ok = np.isfinite(ts["Pi"]) & np.isfinite(other)
                entry[name] = (float(np.corrcoef(ts["Pi"][ok], other[ok])[0, 1])
                               if ok.sum() > 2 and np.std(other[ok]) > 0
                               and np.std(ts["Pi"][ok]) > 0 else None)
        follow[key[r]] = entry
    claim("C7", "Π(t) follows the motion of the bar",
          f"for every μ, Π(t) (linearly detrended) has a spectral peak at f_b or 2 f_b at least "
          f"{PEAK_RATIO_MIN:g}× the median of the neighbouring bins; correlations with the bar's "
          "displacement and speed are given for information",
          follow, follow_ok, follow_note)

    fr = figure_run(runs)
    speeds = {}
    for r in runs:
        xy, xz = max_cell_speed(r, "xy"), max_cell_speed(r, "xz")
        entry = {"max_speed_xy_m_s": xy[0] if xy else None,
                 "max_speed_xz_m_s": xz[0] if xz else None}
        edge = r.bar_edge()
        if xy and edge is not None:
            d = r.bar_direction()
            path_end = edge + r.bar_travel() * d
            entry["xy_max_at_m"] = [xy[1], xy[2]]
            entry["xy_max_distance_to_bar_edge_path_m"] = distance_to_segment(
                (xy[1], xy[2]), edge[:2], path_end[:2])
            # For information: the cells the bar sweeps (below its top) hold
            # particles only part of the time, which then move with the bar.
            above = max_cell_speed(r, "xy", b_above=float(edge[1]))
            if above:
                entry["max_speed_xy_above_bar_m_s"] = above[0]
                entry["xy_max_above_bar_at_m"] = [above[1], above[2]]
        speeds[key[r]] = entry
    e = speeds.get(key[fr], {}) if fr else {}
    vxy, dist, vxz = (e.get("max_speed_xy_m_s"), e.get("xy_max_distance_to_bar_edge_path_m"),
                      e.get("max_speed_xz_m_s"))
    cell_rule = (f"over cells holding at least {CELL_COUNT_FRACTION:g}× the median "
                 "particle-sample count of the non-empty cells")
    claim("C8", "Time-averaged velocities reach ~1e-3 m/s in the x-y plane, near the edge of "
          "the moving bar",
          f"for the μ = {fr.mu:g} run (the one drawn in Fig. 4): the largest x-y cell speed "
          f"{cell_rule} lies in [{XY_SPEED_RANGE[0]:g}, {XY_SPEED_RANGE[1]:g}] m/s and its cell "
          f"is within {EDGE_DISTANCE_MAX:g} m of the path of the bar's leading top edge"
          if fr else "no runs",
          speeds, vxy is not None and dist is not None and
          XY_SPEED_RANGE[0] <= vxy <= XY_SPEED_RANGE[1] and dist <= EDGE_DISTANCE_MAX,
          "the cells below the bar's top are swept by it: particles are there only part of "
          "the time and then move with the bar; max_speed_xy_above_bar_m_s (cells above the "
          "bar's top) is given for comparison, not judged")
    claim("C9", "Time-averaged velocities in the x-z plane are less intense, ~2-3e-4 m/s",
          f"for the μ = {fr.mu:g} run: the largest x-z cell speed ({cell_rule}) lies in "
          f"[{XZ_SPEED_RANGE[0]:g}, {XZ_SPEED_RANGE[1]:g}] m/s and below the x-y maximum"
          if fr else "no runs",
          {k: {"max_speed_xz_m_s": v.get("max_speed_xz_m_s")} for k, v in speeds.items()},
          vxz is not None and vxy is not None and
          XZ_SPEED_RANGE[0] <= vxz <= XZ_SPEED_RANGE[1] and vxz < vxy)
    return claims


# -------------------------------------------------------------- report ----

FIGURES = [
    ("fig2a_initial.png", "fig2", "(a) t = 0 s."),
    ("fig2b_trajectories.png", "fig2", "(b) trajectories, in three projections."),
    ("fig2c_t190.png", "fig2", "(c) the bar at its right-most position."),
    ("fig2d_final.png", "fig2", "(d) the end of the run."),
    ("fig2_all_mu.png", "fig2", "Ours: initial, snapshot and final packing of every run."),
    ("fig3_histogram.png", "fig3", ""),
    ("fig4a_velocity_xy.png", "fig4", "(a) x-y plane."),
    ("fig4b_velocity_xz.png", "fig4", "(b) x-z plane."),
    ("fig4c_velocity_yz.png", "fig4", "(c) y-z plane."),
    ("fig5_mean_height.png", "fig5", "Solid: small, dashed: large, dotted: all particles."),
    ("fig6_bed_height.png", "fig6", ""),
    ("fig7_normalised_height.png", "fig7", "Solid: small, dashed: large, dotted: all."),
    ("fig8_mixing.png", "fig8", "Grey: the bar's displacement (right axis)."),
    ("fig9_PB_vs_mu.png", "fig9", ""),
]

OUR_NOTES = {
    "fig2": "Ours: spheres projected onto the x-y plane as circles of true radius, drawn from "
            "far (small z) to near, coloured by radius; the box outline and the bar (grey, at "
            "its position at that time).",
    "fig4": "Ours: arrows are the mean in-plane velocity of each 0.01 m cell over all samples "
            "and the transverse direction, coloured by speed; empty cells are not drawn.",
}

# (key, label): a top-level key of summary.json, or "scenario:" and a dotted
# key of the resolved scenario.
RUN_FIELDS = [("scenario:material.friction", "μ (material.friction)"),
              ("scenario:simulation.duration", "duration (s)"),
              ("scenario:output.sample_interval", "sample interval (s)"),
              ("scenario:domain.size", "box (m)"), ("dt", "dt (s)"),
              ("contact_time", "contact time (s)"), ("steps", "steps"),
              ("wall_seconds", "wall time (s)"),
              ("particle_steps_per_second", "particle-steps per second"),
              ("max_relative_overlap", "max relative overlap"),
              ("mean_relative_overlap", "mean relative overlap"),
              ("P_B", "P_B (m/s)"), ("P_B_x", "P_B,x (m/s)"), ("P_B_y", "P_B,y (m/s)"),
              ("P_B_z", "P_B,z (m/s)"), ("quick", "quick")]


def fmt_value(v):
    if isinstance(v, bool) or v is None:
        return str(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, dict):
        return "; ".join(f"{k}: {fmt_value(x)}" for k, x in v.items())
    if isinstance(v, list):
        return "[" + ", ".join(fmt_value(x) for x in v) + "]"
    return str(v)


def measured_cell(measured):
    """Measured values for the claims table, one top-level entry per line."""
    if isinstance(measured, dict):
        return "<br>".join(html.escape(f"{k}: {fmt_value(v)}") for k, v in measured.items())
    return html.escape(fmt_value(measured))


def run_field(run, key):
    if key.startswith("scenario:"):
        return get(run.scenario, key[len("scenario:"):])
    return run.summary.get(key)


def write_report(outdir, runs, claims, drawn, problems, quick):
    e = html.escape
    out = ["<!DOCTYPE html><html><head><meta charset='utf-8'>",
           "<title>demix: Dziugys et al. (2005) reproduction</title><style>",
           "body{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.4}",
           "table{border-collapse:collapse;font-size:90%}td,th{border:1px solid #999;"
           "padding:3px 6px;vertical-align:top}",
           ".quick{background:#fdd;border:3px solid #c00;padding:1em;font-size:120%}",
           ".problems{background:#ffd;border:2px solid #aa0;padding:.5em}",
           ".yes{background:#dfd}.no{background:#fdd}figure{margin:1.5em 0}",
           "img{max-width:100%}figcaption{font-size:90%}pre{font-size:80%;background:#f4f4f4;"
           "padding:.5em;overflow:auto}</style></head><body>",
           "<h1>Mixing and segregation of granular material: reproduction of Džiugys et al. "
           "(2005) with demix</h1>"]
    if quick:
        out.append("<div class='quick'><b>Shortened run.</b> This report comes from a quick "
                   "run, not the paper's 200 s: its curves are short and its claims are not a "
                   "test of the paper.</div>")
    if problems:
        out.append("<div class='problems'><b>Missing or unreadable inputs</b> (figures or "
                   "claims depending on them are absent or fail):<ul>")
        out += [f"<li>{e(p)}</li>" for p in problems]
        out.append("</ul></div>")

    out.append("<h2>The paper's claims</h2><table><tr><th>#</th><th>claim</th><th>criterion"
               "</th><th>measured</th><th>holds</th></tr>")
    for c in claims:
        cls = "yes" if c["holds"] else "no"
        note = f"<br><i>{e(c['note'])}</i>" if c["note"] else ""
        out.append(f"<tr><td>{c['id']}</td><td>{e(c['claim'])}</td><td>{e(c['criterion'])}</td>"
                   f"<td>{measured_cell(c['measured'])}</td><td class='{cls}'>"
                   f"{'yes' if c['holds'] else 'no'}{note}</td></tr>")
    out.append("</table>")

    out.append("<h2>Figures</h2>")
    for name, cap, ours in FIGURES:
        if name not in drawn:
            out.append(f"<p><i>{e(name)}: not drawn (inputs missing).</i></p>")
            continue
        extra = " ".join(x for x in (ours, OUR_NOTES.get(cap, "")) if x)
        out.append(f"<figure><img src='figures/{e(name)}' alt='{e(name)}'><figcaption>"
                   f"<b>Paper:</b> {e(CAPTIONS[cap])}<br><b>Here:</b> {e(extra)}"
                   "</figcaption></figure>")

    out.append("<h2>Parameters of the runs</h2><table><tr><th></th>")
    out += [f"<th>μ = {r.mu:g} ({e(r.name)})</th>" for r in runs]
    out.append("</tr>")
    for k, label in RUN_FIELDS:
        out.append(f"<tr><td>{e(label)}</td>")
        out += [f"<td>{e(fmt_value(run_field(r, k)))}</td>" for r in runs]
        out.append("</tr>")
    out.append("</table>")
    for r in runs:
        out.append(f"<details><summary>Resolved scenario of {e(r.name)}</summary><pre>"
                   f"{e(json.dumps(r.scenario, indent=2))}</pre></details>")
    out.append("</body></html>")
    tmp = os.path.join(outdir, "report.html.tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        f.write("\n".join(out))
    os.replace(tmp, os.path.join(outdir, "report.html"))


def write_json(path, obj):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(clean(obj), f, indent=2, ensure_ascii=False)
    os.replace(tmp, path)


# ---------------------------------------------------------------- main ----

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
    runs = load_runs(outdir, problems)
    if not runs:
        print(f"paper_figures: no run folders (mu*/summary.json) in {outdir}", file=sys.stderr)
        return 2
    quick = args.quick or any(r.quick for r in runs)
    os.makedirs(os.path.join(outdir, "figures"), exist_ok=True)

    drawn = []
    fr = figure_run(runs)
    fig2_packings(fr, outdir, drawn)
    fig2b_trajectories(fr, outdir, drawn)
    fig2_all_mu(runs, outdir, drawn)
    fig3_histogram(fr, outdir, drawn)
    for plane, letter in (("xy", "a"), ("xz", "b"), ("yz", "c")):
        fig4_field(fr, plane, letter, outdir, drawn)
    time_series_figure(runs, outdir, drawn, "fig5_mean_height.png",
                       ("y_small", "y_large", "y_all"), "mean height ⟨y⟩ (m)")
    time_series_figure(runs, outdir, drawn, "fig6_bed_height.png", ("H_PB",),
                       "bed height H_PB (m)")
    time_series_figure(runs, outdir, drawn, "fig7_normalised_height.png",
                       ("Y_small", "Y_large", "Y_all"),
                       "normalised height ⟨Y⟩ = ⟨y⟩ / H_PB")
    fig8_mixing(runs, outdir, drawn)
    fig9_pb(runs, outdir, drawn)

    claims = evaluate_claims(runs)
    problems = sorted(set(problems))
    expected = [name for name, _, _ in FIGURES]
    missing = [n for n in expected if n not in drawn]
    write_json(os.path.join(outdir, "claims.json"),
               {"quick": quick, "runs": [{"mu": r.mu, "folder": r.name} for r in runs],
                "claims": claims, "figures": drawn, "missing_figures": missing,
                "problems": problems})
    write_report(outdir, runs, claims, drawn, problems, quick)
    for p in problems:
        print(f"paper_figures: {p}", file=sys.stderr)
    held = sum(c["holds"] for c in claims)
    print(f"paper_figures: {len(drawn)} figures, {held}/{len(claims)} claims hold"
          f"{' (QUICK RUN)' if quick else ''}: {os.path.join(outdir, 'report.html')}")
    return 1 if missing or problems else 0


if __name__ == "__main__":
    sys.exit(main())
