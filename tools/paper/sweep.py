"""A study's sweep (docs/analysis.md, "Sweeps"): DIR/sweep.json with every run
(its values, seed, folder, exit code and the scalar measures of its
summary.json) and every grid point's ensemble mean, 95 % interval and n of
each measure; and a figure of each measure against each varied key, with
error bars (figures/sweep_<measure>_vs_<key>.png).

The runs and their values come from DIR/study.json (written by `demix sweep`
and `demix paper`); a run is complete when its folder holds summary.json."""

import json
import math
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .claims import clean  # noqa: E402
from .stats import INTERVAL_TEXT, interval  # noqa: E402

# Parts of summary.json that describe the run's inputs, not what it measured
# (the scenario, the values derived from it and the size classes); their
# main numbers are repeated at the top level, where they count.
NOT_MEASURES = ("scenario", "derived", "analysis")
MU_COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown"]


def scalar_measures(summary, prefix=""):
    """Every number of summary.json outside NOT_MEASURES, by dotted name
    ("P_B", "preparation.time"); null (a non-finite value) is NaN."""
    out = {}
    for k, v in summary.items():
        name = prefix + k
        if not prefix and k in NOT_MEASURES:
            continue
        if isinstance(v, dict):
            out.update(scalar_measures(v, name + "."))
        elif v is None:
            out[name] = float("nan")
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            out[name] = v
    return out


def parse_value(text):
    """A --vary value (TOML text) as JSON: integer, float, bool, a quoted
    string unquoted, else the text."""
    t = text.strip()
    if re.fullmatch(r"[+-]?[0-9][0-9_]*", t):
        return int(t.replace("_", ""))
    try:
        x = float(t.replace("_", ""))
        if math.isfinite(x):
            return x
    except ValueError:
        pass
    if t in ("true", "false"):
        return t == "true"
    if len(t) >= 2 and t[0] == t[-1] and t[0] in "\"'":
        return t[1:-1]
    return t


def read_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def load_runs(outdir, study, problems):
    """Every run of study.json with its values, status and measures."""
    runs = []
    for r in study.get("runs", []):
        name = r.get("name") or os.path.relpath(r.get("dir", ""), outdir)
        entry = {"folder": name, "values": {k: parse_value(v) for k, v in
                                            r.get("values", {}).items()},
                 "seed": r.get("seed"), "seed_index": r.get("seed_index", 0),
                 "exit_code": r.get("exit_code"), "complete": False, "summary": {}}
        path = os.path.join(outdir, name, "summary.json")
        if os.path.exists(path):
            try:
                entry["summary"] = scalar_measures(read_json(path))
                entry["complete"] = True
            except (OSError, ValueError) as e:
                problems.append(f"{name}: unreadable summary.json: {e}")
        runs.append(entry)
    return runs


def grid_points(runs, measures):
    """The runs grouped by their values (a point's folder is the first part
    of its runs' folders), with each measure's interval over the complete
    ones."""
    points = {}
    for r in runs:
        key = json.dumps(r["values"], sort_keys=True)
        p = points.setdefault(key, {"folder": r["folder"].split("/")[0], "values": r["values"],
                                    "runs": 0, "complete": 0, "_runs": []})
        p["runs"] += 1
        p["complete"] += r["complete"]
        p["_runs"].append(r)
    out = []
    for p in points.values():
        done = [r for r in p.pop("_runs") if r["complete"]]
        p["measures"] = {m: interval([r["summary"].get(m) for r in done]) for m in measures}
        out.append(p)
    return out


def keys_and_values(study, runs):
    """The varied keys in the order of --vary (or of the runs' values) and
    each key's values in order."""
    keys = [v["key"] for v in study.get("options", {}).get("vary", [])]
    for r in runs:
        keys += [k for k in r["values"] if k not in keys]
    values = {}
    for k in keys:
        values[k] = []
        for r in runs:
            v = r["values"].get(k)
            if v not in values[k]:
                values[k].append(v)
    return keys, values


def figure_name(measure, key):
    return f"sweep_{re.sub(r'[^A-Za-z0-9._-]', '_', measure)}_vs_{key}.png"


def draw_measure(outdir, points, measure, key, keys, values):
    """The measure against one key: a line per combination of the other
    keys' values, error bars the 95 % interval (none for one seed)."""
    xs = values[key]
    numeric = all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in xs)
    others = [k for k in keys if k != key]
    series = {}
    for p in points:
        label = ", ".join(f"{k} = {p['values'].get(k)}" for k in others)
        series.setdefault(label, []).append(p)
    fig, ax = plt.subplots(figsize=(6, 4.2))
    drawn = False
    for i, (label, pts) in enumerate(series.items()):
        pts = sorted(pts, key=lambda p: xs.index(p["values"].get(key)))
        x = [p["values"].get(key) if numeric else xs.index(p["values"].get(key)) for p in pts]
        st = [p["measures"][measure] for p in pts]
        mean = np.array([np.nan if s["mean"] is None else s["mean"] for s in st], dtype=float)
        lo = np.array([0.0 if s["ci95"][0] is None else s["mean"] - s["ci95"][0] for s in st])
        hi = np.array([0.0 if s["ci95"][1] is None else s["ci95"][1] - s["mean"] for s in st])
        if not np.isfinite(mean).any():
            continue
        ax.errorbar(x, mean, yerr=np.vstack([lo, hi]), marker="o", capsize=3,
                    color=MU_COLOURS[i % len(MU_COLOURS)], label=label or None)
        drawn = True
    if not drawn:
        plt.close(fig)
        return None
    if not numeric:
        ax.set_xticks(range(len(xs)))
        ax.set_xticklabels([str(x) for x in xs])
    n = sorted({p["measures"][measure]["n"] for p in points})
    ax.set_title(f"{measure}: mean over {'/'.join(map(str, n))} seed(s), 95 % interval",
                 fontsize=9)
    ax.set_xlabel(key)
    ax.set_ylabel(measure)
    if len(series) > 1:
        ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    name = figure_name(measure, key)
    fig.savefig(os.path.join(outdir, "figures", name), dpi=90, bbox_inches="tight")
    plt.close(fig)
    return name


def write_sweep(outdir, problems, figures=True):
    """DIR/sweep.json and (figures) the figures; returns the figures' names."""
    study = read_json(os.path.join(outdir, "study.json"))
    runs = load_runs(outdir, study, problems)
    measures = []
    for r in runs:
        measures += [m for m in r["summary"] if m not in measures]
    points = grid_points(runs, measures)
    keys, values = keys_and_values(study, runs)
    options = study.get("options", {})
    drawn = []
    if figures:
        os.makedirs(os.path.join(outdir, "figures"), exist_ok=True)
        for m in measures:
            for k in keys:
                name = draw_measure(outdir, points, m, k, keys, values)
                if name:
                    drawn.append(name)
    out = {"command": options.get("command", "paper"), "scenario": options.get("scenario"),
           "seeds": options.get("seeds", 1), "set": options.get("set", []),
           "vary": [{"key": k, "values": values[k]} for k in keys],
           "interval": INTERVAL_TEXT, "measures": measures, "runs": runs, "points": points,
           "figures": drawn}
    tmp = os.path.join(outdir, "sweep.json.tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(clean(out), f, indent=2, ensure_ascii=False)
    os.replace(tmp, os.path.join(outdir, "sweep.json"))
    return drawn
