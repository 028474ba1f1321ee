"""The report: report.html (every figure with the paper's caption, the claims
table with each claim's verdict over the seeds, the parameters of every run)
and claims.json (docs/analysis.md)."""

import html
import json
import os

from .claims import clean
from .runs import get
from .stats import CONTRADICTED, HOLDS, INTERVAL_TEXT, aggregate, is_number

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
    ("fig4a_velocity_xy_coarse_grained.png", "fig4",
     "(a) x-y plane, coarse-grained: Σ m v / Σ m over all samples (MercuryCG's convention)."),
    ("fig4a_velocity_xy_time_mean.png", "fig4",
     "(a) x-y plane, time mean: an empty cell counts as at rest."),
    ("fig4b_velocity_xz_coarse_grained.png", "fig4", "(b) x-z plane, coarse-grained."),
    ("fig4b_velocity_xz_time_mean.png", "fig4", "(b) x-z plane, time mean."),
    ("fig4c_velocity_yz_coarse_grained.png", "fig4", "(c) y-z plane, coarse-grained."),
    ("fig4c_velocity_yz_time_mean.png", "fig4", "(c) y-z plane, time mean."),
    ("fig5_mean_height.png", "fig5", "Solid: small, dashed: large, dotted: all particles."),
    ("fig6_bed_height.png", "fig6", ""),
    ("fig7_normalised_height.png", "fig7", "Solid: small, dashed: large, dotted: all."),
    ("fig8_mixing.png", "fig8", "Grey: the bar's displacement (right axis)."),
    ("fig9_PB_vs_mu.png", "fig9", ""),
]

# Drawn only from runs whose velocity fields have these conventions' columns.
OPTIONAL_FIGURES = {name for name, _, _ in FIGURES if name.endswith(("_coarse_grained.png",
                                                                      "_time_mean.png"))}

OUR_NOTES = {
    "fig2": "Ours: spheres projected onto the x-y plane as circles of true radius, drawn from "
            "far (small z) to near, coloured by radius; the box outline and the bar (grey, at "
            "its position at that time).",
    "fig4": "Ours: arrows are the mean in-plane velocity of each 0.01 m cell over all samples "
            "and the transverse direction, coloured by speed; empty cells are not drawn. "
            "Without a convention named: the conditional mean, over the samples in which the "
            "cell held particles (docs/analysis.md, \"Velocity fields\").",
}
# Figs. 5-9 with several seeds.
ENSEMBLE_FIGURES = ("fig5", "fig6", "fig7", "fig8", "fig9")
ENSEMBLE_NOTE = ("With several seeds: the mean over the seeds, its 95 % band shaded (Fig. 9: "
                 "error bars); Figs. 2-4 show seed 0.")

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


def is_stat(v):
    return isinstance(v, dict) and set(v) == {"mean", "ci95", "n"}


def fmt_stat(v):
    """mean [lo, hi] (n = k); the mean alone for n = 1; "none" for n = 0."""
    if v["mean"] is None:
        return "none"
    lo, hi = v["ci95"]
    if lo is None or hi is None:
        return f"{v['mean']:.4g} (n = {v['n']})"
    if lo == hi:
        return f"{v['mean']:.4g} (n = {v['n']}, all equal)"
    return f"{v['mean']:.4g} [{lo:.4g}, {hi:.4g}] (n = {v['n']})"


def fmt_value(v):
    if isinstance(v, bool) or v is None:
        return str(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return f"{v:.4g}"
    if is_stat(v):
        return fmt_stat(v)
    if isinstance(v, dict):
        return "; ".join(f"{k}: {fmt_value(x)}" for k, x in v.items())
    if isinstance(v, list):
        return "[" + ", ".join(fmt_value(x) for x in v) + "]"
    return str(v)


def measured_cell(measured):
    """Measured values for the claims table, one top-level entry per line."""
    if isinstance(measured, dict) and not is_stat(measured):
        return "<br>".join(html.escape(f"{k}: {fmt_value(v)}") for k, v in measured.items())
    return html.escape(fmt_value(measured))


def run_field(run, key):
    if key.startswith("scenario:"):
        return get(run.scenario, key[len("scenario:"):])
    return run.summary.get(key)


def report_head(quick, problems):
    e = html.escape
    out = ["<!DOCTYPE html><html><head><meta charset='utf-8'>",
           "<title>demix: Dziugys et al. (2005) reproduction</title><style>",
           "body{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.4}",
           "table{border-collapse:collapse;font-size:90%}td,th{border:1px solid #999;"
           "padding:3px 6px;vertical-align:top}",
           ".quick{background:#fdd;border:3px solid #c00;padding:1em;font-size:120%}",
           ".problems{background:#ffd;border:2px solid #aa0;padding:.5em}",
           ".yes{background:#dfd}.no{background:#fdd}.open{background:#eee}figure{margin:1.5em 0}",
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
    return out


VERDICT_CLASS = {HOLDS: "yes", CONTRADICTED: "no"}


def tests_cell(tests):
    e = html.escape
    return "<br>".join(
        f"{e(t['what'])}: {e(fmt_stat(t))} {e(t['criterion'])}: <b>{e(t['verdict'])}</b>"
        for t in tests)


def claims_table(claims, seeds):
    e = html.escape
    out = ["<h2>The paper's claims</h2>",
           f"<p>Each number is the {e(INTERVAL_TEXT)}: mean [95 % interval] (n seeds). A test "
           "<b>holds</b> when its interval lies wholly on the claim's side, is "
           "<b>contradicted</b> when it lies wholly on the other, and is <b>not resolved</b> "
           "when it straddles the bound (or n = 1: one realisation gives no interval). A claim "
           "holds when all its tests hold, is contradicted when any is, and is not resolved "
           f"otherwise. This study: {e(seeds)}.</p>",
           "<table><tr><th>#</th><th>claim</th><th>criterion</th><th>tests over the seeds</th>"
           "<th>verdict</th><th>measured</th></tr>"]
    for c in claims:
        cls = VERDICT_CLASS.get(c["verdict"], "open")
        note = f"<br><i>{e(c['note'])}</i>" if c["note"] else ""
        mean = "the means meet the criterion" if c["mean_satisfies"] else \
            "the means do not meet the criterion"
        out.append(f"<tr><td>{c['id']}</td><td>{e(c['claim'])}</td><td>{e(c['criterion'])}</td>"
                   f"<td>{tests_cell(c['tests'])}</td><td class='{cls}'><b>{e(c['verdict'])}"
                   f"</b><br>({mean}){note}</td><td><details><summary>values</summary>"
                   f"{measured_cell(c['measured'])}</details></td></tr>")
    out.append("</table>")
    return out


def figure_list(drawn):
    e = html.escape
    out = ["<h2>Figures</h2>"]
    for name, cap, ours in FIGURES:
        if name not in drawn and name in OPTIONAL_FIGURES:
            continue  # the runs of an older demix have no such columns
        if name not in drawn:
            out.append(f"<p><i>{e(name)}: not drawn (inputs missing).</i></p>")
            continue
        extra = " ".join(x for x in (ours, OUR_NOTES.get(cap, ""),
                                     ENSEMBLE_NOTE if cap in ENSEMBLE_FIGURES else "") if x)
        out.append(f"<figure><img src='figures/{e(name)}' alt='{e(name)}'><figcaption>"
                   f"<b>Paper:</b> {e(CAPTIONS[cap])}<br><b>Here:</b> {e(extra)}"
                   "</figcaption></figure>")
    return out


def ensemble_field(ensemble, key):
    """A run field over the seeds: the value if every seed has it, else its
    interval."""
    values = [run_field(r, key) for r in ensemble.runs]
    if all(v == values[0] for v in values):
        return values[0]
    if key.startswith("scenario:") or not all(is_number(v) for v in values):
        return values  # an input that the seeds change (the seed itself): each
    return aggregate(values)


def run_parameters(ensembles):
    e = html.escape
    out = ["<h2>Parameters of the runs</h2><table><tr><th></th>"]
    out += [f"<th>μ = {x.mu:g} ({e(x.name)}, {len(x.runs)} seed{'s' if len(x.runs) > 1 else ''})"
            "</th>" for x in ensembles]
    out.append("</tr>")
    for k, label in RUN_FIELDS + [("scenario:simulation.seed", "simulation.seed")]:
        out.append(f"<tr><td>{e(label)}</td>")
        out += [f"<td>{e(fmt_value(ensemble_field(x, k)))}</td>" for x in ensembles]
        out.append("</tr>")
    out.append("</table><p>A value that differs between the seeds is given as its mean "
               "[95 % interval] (n).</p>")
    for x in ensembles:
        r = x.first
        out.append(f"<details><summary>Resolved scenario of {e(r.name)}</summary><pre>"
                   f"{e(json.dumps(r.scenario, indent=2))}</pre></details>")
    return out


def write_report(outdir, ensembles, claims, drawn, problems, quick, seeds):
    out = (report_head(quick, problems) + claims_table(claims, seeds) + figure_list(drawn)
           + run_parameters(ensembles) + ["</body></html>"])
    tmp = os.path.join(outdir, "report.html.tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        f.write("\n".join(out))
    os.replace(tmp, os.path.join(outdir, "report.html"))


def write_json(path, obj):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(clean(obj), f, indent=2, ensure_ascii=False)
    os.replace(tmp, path)
