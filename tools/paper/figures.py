"""The paper's Figs. 2-9 from the ensembles of a study (docs/analysis.md).
Figs. 2-4 show one run (seed 0 of μ = 0.5); Figs. 5-9 the ensemble mean over
the seeds with its 95 % band (stats.band; no band for one seed). Every figure
function appends the names of the files it wrote to `drawn` and draws nothing
when its inputs are missing (the run records them as problems)."""

import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402
from matplotlib.patches import Circle, Polygon, Rectangle  # noqa: E402

from .runs import figure_run, get  # noqa: E402
from .stats import band, interval  # noqa: E402

MU_COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"]


# ------------------------------------------------------------- drawing ----

def draw_box(ax, run, axes=(0, 1)):
    box = run.box
    outline = Rectangle((0, 0), box[axes[0]], box[axes[1]], fill=False, lw=1.2, ec="k")
    ax.add_patch(outline)
    return outline


def draw_body(ax, body, displacement, axes=(0, 1), clip=None, alpha=0.8, **style):
    """A body projected onto the plane of `axes`: its walls as outlines (a wall
    seen edge-on is a line) over the filled bounding box of the walls, the
    solid the walls enclose for a piston-like bar such as the paper's."""
    corners = body.corners(displacement)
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


def draw_bodies(ax, run, where, axes=(0, 1), clip=None, alpha=0.8, **style):
    """Every body of the run, each at the displacement where(body) gives."""
    for body in run.bodies:
        draw_body(ax, body, where(body), axes, clip=clip, alpha=alpha, **style)


def draw_packing(ax, run, table, t, title):
    """Spheres projected onto x-y as circles of true radius, far (small z) to
    near, coloured by radius, with the box and the bodies at time t."""
    order = np.argsort(table["z"])
    circles = [Circle((table["x"][i], table["y"][i]), table["radius"][i]) for i in order]
    coll = PatchCollection(circles, cmap="viridis", edgecolor="k", linewidth=0.2, zorder=2)
    coll.set_array(table["radius"][order])
    coll.set_clim(run.r_min, run.r_max)
    ax.add_collection(coll)
    outline = draw_box(ax, run)
    draw_bodies(ax, run, lambda b: b.displacement(t), clip=outline)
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


# ------------------------------------------------------------- Fig. 2 ----

def fig2_packings(run, outdir, drawn):
    """Figs. 2 a, c, d for one run."""
    t_snap, snap = run.snapshot()
    t_end = run.end_time() if run.ts is not None and len(run.ts["t"]) else \
        float(get(run.scenario, "simulation.duration", float("nan")))
    for name, table, t, label in (
            ("fig2a_initial.png", run.csv("particles_initial.csv"), 0.0, "a"),
            ("fig2c_t190.png", snap, t_snap, "c"),
            ("fig2d_final.png", run.csv("particles_final.csv"), t_end, "d")):
        if table is None:
            continue
        fig, ax = plt.subplots(figsize=(4.2, 7.0))
        coll = draw_packing(ax, run, table, t,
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
        rows.append((run, ((run.csv("particles_initial.csv"), 0.0), (snap, t_snap),
                           (run.csv("particles_final.csv"), run.end_time()))))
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
            coll = draw_packing(ax, run, table, t, f"μ = {run.mu:g}, t = {t:g} s")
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
        draw_bodies(ax, run, lambda body: body.stroke()[0], (a, b), clip=outline, alpha=0.3)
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


# ------------------------------------------------------- Figs. 3 and 4 ----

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


def quiver_field(fig, ax, a, b, va, vb, speed, cell):
    """Arrows of the non-empty cells (speed > 0 somewhere), coloured by speed
    on a log scale; returns the largest speed."""
    vmax = float(speed.max()) if len(speed) else 0.0
    if vmax <= 0:
        return vmax
    # A few cells swept by the bar hold few, fast samples: scale the arrows
    # by the 95th percentile speed (one cell long) and shorten the longer
    # ones to 1.5 cells; the colour (log scale) keeps every true speed.
    ref_speed = float(np.percentile(speed, 95)) or vmax
    scale = ref_speed / cell
    length = np.minimum(speed, 1.5 * ref_speed)
    with np.errstate(invalid="ignore", divide="ignore"):
        shrink = np.where(speed > 0, length / speed, 0.0)
    vmin = max(float(speed[speed > 0].min()) if (speed > 0).any() else vmax, vmax * 1e-3)
    q = ax.quiver(a, b, va * shrink, vb * shrink, np.maximum(speed, vmin),
                  cmap="plasma", norm=LogNorm(vmin=vmin, vmax=vmax),
                  angles="xy", scale_units="xy", scale=scale, width=0.004, zorder=4)
    fig.colorbar(q, ax=ax, shrink=0.7, label="mean speed (m/s), log scale")
    ref = 10 ** math.floor(math.log10(ref_speed))
    ax.quiverkey(q, 0.80, -0.09, ref, f"{ref:.0e} m/s", labelpos="E", coordinates="axes")
    return vmax


# The velocity fields' conventions beside the conditional mean (the paper's
# Fig. 4 as MODEL.md reads it): column suffix, file suffix, title.
FIELD_CONVENTIONS = (("_cg", "_coarse_grained", "coarse-grained Σmv/Σm"),
                     ("_t", "_time_mean", "time mean, empty cells at rest"))


def fig4_field(run, plane, letter, outdir, drawn, convention=("", "", "")):
    column, suffix, what = convention
    data = run.plane_field(plane, column)
    if data is None:
        return
    a, b, va, vb, count, cell = data
    axes = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}[plane]
    sel = count > 0
    speed = np.hypot(va, vb)
    fig, ax = plt.subplots(figsize=(7, 6))
    outline = draw_box(ax, run, axes)
    if plane == "xy":  # the bodies at both ends of their stroke
        draw_bodies(ax, run, lambda body: body.stroke()[0], axes, clip=outline, alpha=0.35)
        draw_bodies(ax, run, lambda body: body.stroke()[1], axes, clip=outline, fc="none",
                    ls="--", alpha=1.0)
    vmax = quiver_field(fig, ax, a[sel], b[sel], va[sel], vb[sel], speed[sel], cell)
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
                 f"max {vmax:.2g} m/s{', ' + what if what else ''}", fontsize=9, loc="left")
    save(fig, outdir, f"fig4{letter}_velocity_{plane}{suffix}.png", drawn)


# -------------------------------------------------------- Figs. 5 to 9 ----

def seeds_title(ax, ensembles):
    """Says over how many seeds the curves are averaged (none for one)."""
    n = sorted({len(e.runs) for e in ensembles})
    if n != [1]:
        ax.set_title(f"mean over {'/'.join(map(str, n))} seeds, shaded: 95 % band", fontsize=9)


def plot_band(ax, t, values, colour, style="-", label=None, lw=0.9):
    """The mean of the rows of `values` against t, with its 95 % band."""
    mean, lo, hi = band(values)
    ax.plot(t, mean, style, color=colour, lw=lw, label=label)
    if values.shape[0] > 1:
        ax.fill_between(t, lo, hi, color=colour, alpha=0.2, lw=0)


def time_series_figure(ensembles, outdir, drawn, name, columns, ylabel,
                       styles=("-", "--", ":")):
    fig, ax = plt.subplots(figsize=(8, 4.5))
    any_drawn = False
    for k, e in enumerate(ensembles):
        for col, style in zip(columns, styles):
            t, values = e.series(col)
            if t is None:
                continue
            label = col.replace("_", " ")
            plot_band(ax, t, values, MU_COLOURS[k % len(MU_COLOURS)], style,
                      f"{label}, μ = {e.mu:g}")
            any_drawn = True
    if not any_drawn:
        plt.close(fig)
        return
    seeds_title(ax, ensembles)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    save(fig, outdir, name, drawn)


def fig8_mixing(ensembles, outdir, drawn):
    with_ts = [(e, *e.series("Pi")) for e in ensembles]
    with_ts = [x for x in with_ts if x[1] is not None]
    if not with_ts:
        return
    fig, axs = plt.subplots(len(with_ts), 1, figsize=(8, 2.3 * len(with_ts) + 0.8), sharex=True,
                            squeeze=False)
    for k, (ax, (e, t, values)) in enumerate(zip(axs[:, 0], with_ts)):
        plot_band(ax, t, values, MU_COLOURS[k % len(MU_COLOURS)], lw=0.8,
                  label=f"Π(t), μ = {e.mu:g}")
        if k == 0:
            seeds_title(ax, ensembles)
        ax.set_ylabel("Π (m/s)")
        run = e.first
        displacement = run.stirrer.series() if run.stirrer else None
        if displacement is not None:
            tw = ax.twinx()
            tw.plot(run.ts["t"], displacement, color="0.6", lw=0.6)
            tw.set_ylabel("bar displ. (m)", color="0.5", fontsize=8)
        ax.legend(fontsize=7, loc="upper left")
        ax.grid(alpha=0.3)
    axs[-1, 0].set_xlabel("t (s)")
    save(fig, outdir, "fig8_mixing.png", drawn)


def pb_values(run):
    s = run.summary
    return [float(s.get(k, float("nan"))) for k in ("P_B", "P_B_x", "P_B_y", "P_B_z")]


def error_bars(stats):
    """(means, lower and upper error lengths) of interval() results; no bar
    where the interval is undefined."""
    mean = np.array([np.nan if x["mean"] is None else x["mean"] for x in stats])
    lo = np.array([0.0 if x["ci95"][0] is None else x["mean"] - x["ci95"][0] for x in stats])
    hi = np.array([0.0 if x["ci95"][1] is None else x["ci95"][1] - x["mean"] for x in stats])
    return mean, np.vstack([lo, hi])


def fig9_pb(ensembles, outdir, drawn):
    if not ensembles:
        return
    mu = [e.mu for e in ensembles]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for k, (label, marker) in enumerate((("P_B", "o"), ("P_B,x", "s"), ("P_B,y", "^"),
                                         ("P_B,z", "v"))):
        stats = [interval([pb_values(r)[k] for r in e.runs]) for e in ensembles]
        mean, err = error_bars(stats)
        ax.errorbar(mu, mean, yerr=err, marker=marker, capsize=3, label=label)
    n = sorted({len(e.runs) for e in ensembles})
    if n != [1]:
        ax.set_title(f"mean over {'/'.join(map(str, n))} seeds, 95 % interval", fontsize=9)
    ax.set_xlabel("dynamic friction coefficient μ")
    ax.set_ylabel("total mixing coefficient (m/s)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    save(fig, outdir, "fig9_PB_vs_mu.png", drawn)


# ---------------------------------------------------------------- all ----

def draw_all(ensembles, outdir):
    """Every figure into outdir/figures/; returns the file names drawn."""
    os.makedirs(os.path.join(outdir, "figures"), exist_ok=True)
    drawn = []
    runs = [e.first for e in ensembles]
    fr = figure_run(runs)
    fig2_packings(fr, outdir, drawn)
    fig2b_trajectories(fr, outdir, drawn)
    fig2_all_mu(runs, outdir, drawn)
    fig3_histogram(fr, outdir, drawn)
    for plane, letter in (("xy", "a"), ("xz", "b"), ("yz", "c")):
        fig4_field(fr, plane, letter, outdir, drawn)
        for convention in FIELD_CONVENTIONS:  # absent from the runs of an older demix
            fig4_field(fr, plane, letter, outdir, drawn, convention)
    time_series_figure(ensembles, outdir, drawn, "fig5_mean_height.png",
                       ("y_small", "y_large", "y_all"), "mean height ⟨y⟩ (m)")
    time_series_figure(ensembles, outdir, drawn, "fig6_bed_height.png", ("H_PB",),
                       "bed height H_PB (m)")
    time_series_figure(ensembles, outdir, drawn, "fig7_normalised_height.png",
                       ("Y_small", "Y_large", "Y_all"),
                       "normalised height ⟨Y⟩ = ⟨y⟩ / H_PB")
    fig8_mixing(ensembles, outdir, drawn)
    fig9_pb(ensembles, outdir, drawn)
    return drawn
