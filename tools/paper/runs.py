"""Run folders as demix writes them (docs/analysis.md, README "Outputs"): the
summary with the resolved scenario, the time series and the analysis files,
read lazily; a missing or unreadable input is recorded in `problems`, never
raised. The bodies come from the run's own description (the resolved scenario
in summary.json) and their displacements from its time series.

A study holds one Ensemble per friction value: the run in mu<μ>/ (one seed)
or the runs in mu<μ>/seed<k>/ (`demix paper --seeds K`)."""

import json
import os
import re
import warnings

import numpy as np

FIGURE_MU = 0.5  # the run drawn in Figs. 2-4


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


class Body:
    """A rigid body of the run's scenario: its rectangles at displacement 0 and
    its direction of motion from the description, its displacement along that
    direction from timeseries.csv (column <name>_displacement; a static body
    has none and stays at 0)."""

    def __init__(self, desc, run):
        self.name = desc.get("name", "")
        self.rectangles = desc.get("rectangles", [])
        self.motion = desc.get("motion", {})
        # A rotating body's column is its angle (<name>_angle, rad), not a
        # displacement: it is drawn at its pose of t = 0 and stirs nothing here.
        self.moving = self.motion.get("type", "static") not in ("static", "rotate")
        self.column = f"{self.name}_displacement"
        self._run = run

    def direction(self):
        d = np.array(self.motion.get("direction", [1, 0, 0]), dtype=float)
        n = np.linalg.norm(d)
        return d / n if n > 0 else np.array([1.0, 0, 0])

    def period(self):
        """The period of a triangle motion (2 travel / speed), s, or None."""
        m = self.motion
        if m.get("type") != "triangle" or not m.get("speed") or not m.get("travel"):
            return None
        return 2.0 * float(m["travel"]) / float(m["speed"])

    def series(self):
        """The displacement column of the time series, or None (recorded as a
        problem for a moving body)."""
        ts = self._run.ts
        if not self.moving or ts is None:
            return None
        if self.column not in ts or len(ts["t"]) == 0:
            self._run.problems.append(f"{self._run.name}: timeseries.csv has no column "
                                      f"{self.column}")
            return None
        return ts[self.column]

    def displacement(self, t):
        """Displacement along the direction at time t (interpolated between
        samples), m."""
        s = self.series()
        return float(np.interp(t, self._run.ts["t"], s)) if s is not None else 0.0

    def stroke(self):
        """(smallest, largest) displacement of the run, m."""
        s = self.series()
        return (float(np.min(s)), float(np.max(s))) if s is not None else (0.0, 0.0)

    def corners(self, displacement):
        """Per rectangle, its 4 corners (4 x 3 array) at a displacement."""
        shift = displacement * self.direction()
        out = []
        for r in self.rectangles:
            o, u, v = (np.array(r[k], dtype=float) for k in ("origin", "u", "v"))
            out.append(np.array([o, o + u, o + u + v, o + v]) + shift)
        return out

    def leading_top_edge(self):
        """At displacement 0: the corner furthest along the motion, then
        highest, or None."""
        corners = self.corners(0.0)
        if not corners:
            return None
        pts = np.concatenate(corners)
        lead = pts @ self.direction()
        front = pts[lead >= lead.max() - 1e-12]
        return front[np.argmax(front[:, 1])]


class Run:
    """One run folder; inputs are read lazily and a missing one is recorded.
    `name` is its folder in the study ("mu0.2" or "mu0.2/seed1")."""

    def __init__(self, folder, problems, name=None, seed_index=0):
        self.folder = folder
        self.name = name or os.path.basename(os.path.normpath(folder))
        self.seed_index = seed_index
        self.problems = problems
        with open(os.path.join(folder, "summary.json")) as f:
            self.summary = json.load(f)
        self.scenario = self.summary.get("scenario", {})
        mu = get(self.scenario, "material.friction")
        self.seed = get(self.scenario, "simulation.seed")
        if mu is None:
            m = re.search(r"mu([0-9.]+)", self.name)
            mu = float(m.group(1)) if m else float("nan")
        self.mu = float(mu)
        size = get(self.scenario, "domain.size", [0.2, 0.4, 0.2])
        self.box = [float(s) for s in size]
        # The echo uses a scenario file's names (particles.radius.min, body);
        # runs of demix before 2026-12-15 wrote particles.radius_min and bodies.
        self.r_min = float(get(self.scenario, "particles.radius.min",
                               get(self.scenario, "particles.radius_min", 0.005)))
        self.r_max = float(get(self.scenario, "particles.radius.max",
                               get(self.scenario, "particles.radius_max", 0.015)))
        self.quick = bool(self.summary.get("quick", False))
        self.bodies = [Body(b, self)
                       for b in self.scenario.get("body", self.scenario.get("bodies", []))]
        # The stirrer: the first moving body (the paper's bar).
        self.stirrer = next((b for b in self.bodies if b.moving), None)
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

    @property
    def phase_locked(self):
        """phase_locked.csv (one row per period of the bodies' motion), or
        None: a run without one (no periodic body, an older demix) is no
        problem; an unreadable one is recorded."""
        if not os.path.exists(self.path("phase_locked.csv")):
            return None
        return self.csv("phase_locked.csv")

    def end_time(self):
        """The last sample time, or NaN without a time series."""
        ts = self.ts
        return float(ts["t"][-1]) if ts is not None and len(ts["t"]) else float("nan")

    def snapshot(self):
        """(time, table) of the particles_t<time>.csv snapshot nearest 190 s,
        or (None, None)."""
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

    def stirrer_period(self):
        return self.stirrer.period() if self.stirrer else None

    def plane_field(self, plane, convention=""):
        """(a, b, va, vb, count, cell) of velocity_field_<plane>.csv as flat
        arrays, or None; convention "" the conditional mean (va, vb), "_cg"
        the coarse-grained field, "_t" the time mean (None if the file has no
        such columns: a run of an older demix)."""
        f = self.csv(f"velocity_field_{plane}.csv")
        if f is None:
            return None
        cols = list(f.keys())
        va, vb = f"v{plane[0]}{convention}", f"v{plane[1]}{convention}"
        if va not in f or vb not in f:
            return None
        a, b = f[cols[0]], f[cols[1]]
        ua = np.unique(a)
        cell = float(np.min(np.diff(ua))) if len(ua) > 1 else 0.01
        return a, b, f[va], f[vb], f["count"], cell


class Ensemble:
    """The realisations (seeds) of one friction value, in seed order."""

    def __init__(self, name, runs):
        self.name = name
        self.runs = runs
        self.mu = runs[0].mu

    @property
    def first(self):
        return self.runs[0]

    def series(self, column):
        """(t, values): the time of the first run with the column and a
        (runs with the column) × samples array, cut to the shortest series; or
        (None, None). A run without the column is recorded as a problem."""
        rows, t = [], None
        for r in self.runs:
            ts = r.ts
            if ts is None:
                continue
            if column not in ts:
                r.problems.append(f"{r.name}: timeseries.csv has no column {column}")
                continue
            rows.append(ts[column])
            t = ts["t"] if t is None or len(ts["t"]) < len(t) else t
        if not rows:
            return None, None
        n = min(len(x) for x in rows)
        return t[:n], np.array([x[:n] for x in rows])


SEED_FOLDER = re.compile(r"seed([0-9]+)")


def load_ensembles(outdir, problems):
    """The mu*/ folders of a study as ensembles, sorted by friction: a folder
    with summary.json is one run, else its seed<k>/ subfolders are the
    realisations (those without summary.json skipped, as problems)."""
    ensembles = []
    for entry in sorted(os.listdir(outdir)):
        folder = os.path.join(outdir, entry)
        if not os.path.isdir(folder) or not entry.startswith("mu"):
            continue
        if os.path.exists(os.path.join(folder, "summary.json")):
            candidates = [(folder, entry, 0)]
        else:
            seeds = sorted((int(m.group(1)), f) for f in os.listdir(folder)
                           if (m := SEED_FOLDER.fullmatch(f))
                           and os.path.isdir(os.path.join(folder, f)))
            candidates = [(os.path.join(folder, f), f"{entry}/{f}", k) for k, f in seeds]
            if not candidates:
                problems.append(f"{entry}: no summary.json, folder skipped")
        runs = []
        for path, name, k in candidates:
            if not os.path.exists(os.path.join(path, "summary.json")):
                problems.append(f"{name}: no summary.json, folder skipped")
                continue
            try:
                runs.append(Run(path, problems, name, k))
            except (OSError, ValueError) as e:
                problems.append(f"{name}: unreadable summary.json: {e}")
        if runs:
            ensembles.append(Ensemble(entry, runs))
    ensembles.sort(key=lambda e: e.mu)
    return ensembles


def realisations(ensembles):
    """The study seed by seed: for each seed index k, the runs of seed k
    across the frictions (sorted by μ; a friction without it left out)."""
    seeds = sorted({r.seed_index for e in ensembles for r in e.runs})
    return [[r for e in ensembles for r in e.runs if r.seed_index == k] for k in seeds]


def load_runs(outdir, problems):
    """The first realisation of each friction, sorted by friction."""
    return [e.first for e in load_ensembles(outdir, problems)]


def figure_run(runs):
    """The run drawn in Figs. 2-4: mu = 0.5, or the one nearest to it."""
    return min(runs, key=lambda r: abs(r.mu - FIGURE_MU)) if runs else None
