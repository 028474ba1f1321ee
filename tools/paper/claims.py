"""The paper's claims C1-C9 (MODEL.md, "What the paper reports") checked
against the ensembles of a study, one function per claim; docs/analysis.md
states the criteria.

Each claim function looks at one realisation (the runs of one seed across
the frictions) and gives what it measured and its tests: quantities with a
criterion (below, above or within). evaluate_claims runs it on every
realisation and gives each claim as a dict: id, claim, criterion, measured
(every number as {mean, ci95, n} over the seeds), tests (each: what, mean,
ci95, n, criterion, verdict, mean_satisfies), verdict ("holds",
"contradicted", "not resolved": stats.combine of the tests'), mean_satisfies
(every test's ensemble mean meets its criterion) and note."""

import math

import numpy as np

from .runs import figure_run
from .stats import Criterion, NOT_RESOLVED, aggregate, combine, interval

PEAK_RATIO_MIN = 10.0         # spectral peak at the bar's period over the local background
MIN_PERIODS_FOR_SPECTRUM = 5  # bar periods a run needs for the spectral test
XY_SPEED_RANGE = (3e-4, 3e-3)  # "of 1e-3 m/s order": within a factor ~3
XZ_SPEED_RANGE = (1e-4, 6e-4)  # "of the order of 2-3e-4 m/s": within a factor 2
EDGE_DISTANCE_MAX = 0.05       # m: "near the edge of the moving bar"
CELL_COUNT_FRACTION = 0.1      # cells with fewer particle-samples than this x median are noise

UNTESTABLE_SPECTRUM = (f"not testable: needs at least {MIN_PERIODS_FOR_SPECTRUM} bar periods "
                       "of data (and a triangle bar motion)")
WINDOW_TEXT = ("Δ = the value in the last row of phase_locked.csv − that in its first (the "
               "bar at the same phase, one row per period); for a run without two such rows, "
               "the mean over the last bar period − the mean over the first (a quarter of the "
               "run if it is shorter than two periods)")
PHASE_COLUMNS = ("t", "y_small", "y_large", "Y_small", "Y_large")
FEWER_THAN_TWO = "not testable: fewer than two runs"


# -------------------------------------------------------------- helpers ----

def window_delta(t, y, period):
    """Mean of y over the last window minus the mean over the first; the window
    is one bar period (so the bar's own swing averages out), or a quarter of the
    run if that is shorter than two periods. Returns (delta, window)."""
    duration = t[-1] - t[0]
    w = period if period and duration >= 2 * period else duration / 4
    first = y[t <= t[0] + w]
    last = y[t >= t[-1] - w]
    return float(np.mean(last) - np.mean(first)), float(w)


def phase_delta(run):
    """Δ of y_small, y_large, Y_small, Y_large between the first and the last
    row of the run's phase_locked.csv, or None without two rows holding them."""
    pl = run.phase_locked
    if pl is None or any(c not in pl for c in PHASE_COLUMNS) or len(pl["t"]) < 2:
        return None
    d = {f"d{c}": float(pl[c][-1] - pl[c][0]) for c in PHASE_COLUMNS[1:]}
    d.update(basis="phase_locked", t_first_s=float(pl["t"][0]), t_last_s=float(pl["t"][-1]))
    return d


def harmonic_ratio(power, centre, half_band):
    """Peak over background around bin `centre` (see peak_ratio), or None."""
    bins = np.arange(len(power))
    peak = power[np.abs(bins - centre) <= 1.0]
    band = (np.abs(bins - centre) > 2.0) & (bins >= centre - half_band) & \
           (bins <= centre + half_band) & (bins > 0)
    if len(peak) == 0 or band.sum() < 3:
        return None
    background = float(np.median(power[band]))
    return float(peak.max() / background) if background > 0 else float("inf")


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
        ratio = harmonic_ratio(power, k / period / df, 0.5 / period / df)
        if ratio is not None and ratio > best:
            best, best_k = ratio, k
    return (best, best_k) if best_k else (None, None)


def spectral_check(run, column):
    """The spectral test of a timeseries column: ({peak_ratio, harmonic}, passes,
    testable)."""
    ratio, k = peak_ratio(run.ts["t"], run.ts[column], run.stirrer_period())
    return ({"peak_ratio": ratio, "harmonic": k},
            ratio is not None and ratio >= PEAK_RATIO_MIN, ratio is not None)


def reliable_cells(count):
    """Cells with at least CELL_COUNT_FRACTION of the median non-empty count."""
    nonzero = count[count > 0]
    if len(nonzero) == 0:
        return np.zeros_like(count, dtype=bool)
    return count >= max(1.0, CELL_COUNT_FRACTION * float(np.median(nonzero)))


def max_cell_speed(run, plane, b_above=None, convention=""):
    """(max speed over reliable cells, a, b of that cell) or None; with
    b_above, only over the cells whose centre's b coordinate exceeds it;
    convention as Run.plane_field's."""
    data = run.plane_field(plane, convention)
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


def claim(cid, text, criterion, measured, tests, note=""):
    """One claim on one realisation; tests: [(what, value, Criterion or None)]
    (a test without a criterion is a component that a claim's ensemble rule
    combines, see ENSEMBLE_TESTS)."""
    return dict(id=cid, claim=text, criterion=criterion, measured=clean(measured),
                tests=[(what, clean(value), c) for what, value, c in tests], note=note)


class Study:
    """What several claims share: the runs, their labels, the runs with a
    usable time series and the first-to-last changes of their heights."""

    NEEDED = ("y_small", "y_large", "Y_small", "Y_large", "Pi")

    def __init__(self, runs):
        self.runs = runs
        self.key = {r: f"mu={r.mu:g}" for r in runs}
        self.with_ts = [r for r in runs if r.ts is not None and all(c in r.ts for c in self.NEEDED)
                        and len(r.ts["t"]) > 1]
        self.missing_note = ("" if len(self.with_ts) == len(runs)
                             else "some runs lack timeseries.csv columns")
        self.delta = {}
        for r in self.with_ts:
            locked = phase_delta(r)
            if locked is not None:
                self.delta[r] = locked
                continue
            t, period = r.ts["t"], r.stirrer_period()
            ds, w = window_delta(t, r.ts["y_small"], period)
            dl, _ = window_delta(t, r.ts["y_large"], period)
            dys, _ = window_delta(t, r.ts["Y_small"], period)
            dyl, _ = window_delta(t, r.ts["Y_large"], period)
            self.delta[r] = dict(dy_small=ds, dy_large=dl, dY_small=dys, dY_large=dyl,
                                 basis="period_means", window_s=w)


# --------------------------------------------------------------- claims ----

def delta_entry(d, cls):
    """A run's Δ of one class for `measured`, with what it was taken from."""
    e = {f"dy_{cls}_m": d[f"dy_{cls}"], f"dY_{cls}": d[f"dY_{cls}"], "basis": d["basis"]}
    for k in ("window_s", "t_first_s", "t_last_s"):
        if k in d:
            e[k] = d[k]
    return e


def c1_small_sink(s):
    return claim("C1", "Small particles sink over the run (⟨y_small⟩ falls)",
                 f"Δ⟨y_small⟩ < 0 for every μ; {WINDOW_TEXT}",
                 {s.key[r]: delta_entry(d, "small") for r, d in s.delta.items()},
                 [(f"Δ⟨y_small⟩ (m), {s.key[r]}", s.delta.get(r, {}).get("dy_small"),
                   Criterion.below(0.0)) for r in s.runs], s.missing_note)


def c2_large_rise(s):
    return claim("C2", "Large particles rise over the run (⟨y_large⟩ grows)",
                 f"Δ⟨y_large⟩ > 0 for every μ; {WINDOW_TEXT}",
                 {s.key[r]: delta_entry(d, "large") for r, d in s.delta.items()},
                 [(f"Δ⟨y_large⟩ (m), {s.key[r]}", s.delta.get(r, {}).get("dy_large"),
                   Criterion.above(0.0)) for r in s.runs], s.missing_note)


def log_ratio(entry):
    """log10 of a spectral test's peak ratio, or None (not testable)."""
    r = entry.get("peak_ratio")
    return math.log10(r) if r is not None and r > 0 else None


SPECTRAL_TEST = Criterion.above(math.log10(PEAK_RATIO_MIN))


def c3_jagged(s):
    jag, tests, note = {}, [], s.missing_note
    for r in s.runs:
        if r in s.with_ts:
            jag[s.key[r]] = {}
        for col in ("y_small", "y_large"):
            value = None
            if r in s.with_ts:
                entry, _, testable = spectral_check(r, col)
                jag[s.key[r]][col] = entry
                value = log_ratio(entry)
                note = note if testable else UNTESTABLE_SPECTRUM
            tests.append((f"log10 peak ratio of ⟨{col}⟩, {s.key[r]}", value, SPECTRAL_TEST))
    return claim("C3", "The ⟨y⟩ curves are jagged with the bar's period",
                 "for every μ, ⟨y_small⟩ and ⟨y_large⟩ (linearly detrended) have a spectral "
                 f"peak at the bar frequency f_b or 2 f_b at least {PEAK_RATIO_MIN:g}× the "
                 "median of the neighbouring bins (pure noise exceeds this with probability "
                 "~0.1 %): log10 of the ratio > 1", jag, tests, note)


def c4_stronger_with_mu(s):
    have = [r for r in s.runs if r in s.delta]
    sep = {r: s.delta[r]["dy_large"] - s.delta[r]["dy_small"] for r in have}
    tests = [(f"S({s.key[b]}) − S({s.key[a]}) (m)", sep.get(b, float("nan")) - sep.get(a, float("nan")),
              Criterion.above(0.0)) for a, b in zip(s.runs, s.runs[1:])]
    return claim("C4", "Segregation is stronger for higher μ",
                 "S(μ) = Δ⟨y_large⟩ − Δ⟨y_small⟩ increases strictly with μ over all runs: "
                 "S(μ_next) − S(μ) > 0 for each step in μ (paired by seed)",
                 {s.key[r]: {"S_m": sep[r]} for r in have}, tests,
                 "" if len(s.runs) >= 2 else FEWER_THAN_TWO)


def c5_large_more_sensitive(s):
    have = [r for r in s.runs if r in s.delta]
    tests = []
    d_large = d_small = float("nan")
    if len(s.runs) >= 2:
        lo, hi = s.runs[0], s.runs[-1]
        if lo in s.delta and hi in s.delta:
            d_large = s.delta[hi]["dy_large"] - s.delta[lo]["dy_large"]
            d_small = s.delta[hi]["dy_small"] - s.delta[lo]["dy_small"]
        tests = [("change of Δ⟨y_large⟩ from μ_min to μ_max (m)", d_large, None),
                 ("change of Δ⟨y_small⟩ from μ_min to μ_max (m)", d_small, None)]
    return claim("C5", "The μ dependence of segregation is more pronounced for large particles",
                 "|Δ⟨y_large⟩(μ_max) − Δ⟨y_large⟩(μ_min)| > "
                 "|Δ⟨y_small⟩(μ_max) − Δ⟨y_small⟩(μ_min)|; over seeds: Q = σ_L d_L − σ_S d_S > 0, "
                 "d the two changes per seed, σ the sign of each one's ensemble mean",
                 {"spread_large_m": abs(d_large), "spread_small_m": abs(d_small),
                  "change_large_m": d_large, "change_small_m": d_small}, tests,
                 "" if len(have) >= 2 else FEWER_THAN_TWO)


def c5_ensemble(components):
    """C5 over the seeds: Q_k = σ_L d_L,k − σ_S d_S,k, σ the sign of the
    ensemble mean of each change (for one seed, |d_L| − |d_S|)."""
    names = list(components)
    if len(names) != 2:
        return []
    dl, ds = (np.asarray(components[n], dtype=float) for n in names)
    sl = np.sign(np.nanmean(dl)) if np.isfinite(dl).any() else 1.0
    ss = np.sign(np.nanmean(ds)) if np.isfinite(ds).any() else 1.0
    return [("Q = |change of Δ⟨y_large⟩| − |change of Δ⟨y_small⟩| (m)",
             list(sl * dl - ss * ds), Criterion.above(0.0))]


def pb_values(run):
    sm = run.summary
    return [float(sm.get(k, float("nan"))) for k in ("P_B", "P_B_x", "P_B_y", "P_B_z")]


def c6_pb_grows(s):
    pb = {r: pb_values(r) for r in s.runs}
    tests = [(f"P_B({s.key[b]}) − P_B({s.key[a]}) (m/s)", pb[b][0] - pb[a][0],
              Criterion.above(0.0)) for a, b in zip(s.runs, s.runs[1:])]
    return claim("C6", "Mixing (P_B) grows with μ",
                 "P_B increases strictly with μ over all runs: P_B(μ_next) − P_B(μ) > 0 for "
                 "each step in μ (paired by seed)",
                 {s.key[r]: {"P_B": v[0], "P_B_x": v[1], "P_B_y": v[2], "P_B_z": v[3]}
                  for r, v in pb.items()}, tests, "" if len(s.runs) >= 2 else FEWER_THAN_TWO)


def correlations(run, entry):
    """For information: the correlation of Π(t) with the bar's displacement
    and with its speed |d(displacement)/dt|."""
    ts = run.ts
    displacement = run.stirrer.series() if run.stirrer else None
    if displacement is None or len(ts["t"]) <= 2:
        return
    speed = np.abs(np.gradient(displacement, ts["t"]))
    for name, other in (("corr_with_bar_displacement", displacement),
                        ("corr_with_bar_speed", speed)):
        ok = np.isfinite(ts["Pi"]) & np.isfinite(other)
        entry[name] = (float(np.corrcoef(ts["Pi"][ok], other[ok])[0, 1])
                       if ok.sum() > 2 and np.std(other[ok]) > 0
                       and np.std(ts["Pi"][ok]) > 0 else None)


def c7_pi_follows_bar(s):
    follow, tests, note = {}, [], s.missing_note
    for r in s.runs:
        value = None
        if r in s.with_ts:
            entry, _, testable = spectral_check(r, "Pi")
            note = note if testable else UNTESTABLE_SPECTRUM
            correlations(r, entry)
            follow[s.key[r]] = entry
            value = log_ratio(entry)
        tests.append((f"log10 peak ratio of Π, {s.key[r]}", value, SPECTRAL_TEST))
    return claim("C7", "Π(t) follows the motion of the bar",
                 f"for every μ, Π(t) (linearly detrended) has a spectral peak at f_b or 2 f_b at "
                 f"least {PEAK_RATIO_MIN:g}× the median of the neighbouring bins (log10 of the "
                 "ratio > 1); correlations with the bar's displacement and speed are given for "
                 "information", follow, tests, note)


def cell_speeds(run):
    """The largest x-y and x-z cell speeds of a run, where the x-y one lies
    relative to the path of the bar's leading top edge, and the largest x-y
    speed above the bar's top."""
    xy, xz = max_cell_speed(run, "xy"), max_cell_speed(run, "xz")
    entry = {"max_speed_xy_m_s": xy[0] if xy else None,
             "max_speed_xz_m_s": xz[0] if xz else None}
    # The other two conventions of the fields (docs/analysis.md, "Velocity
    # fields"), for the comparison with the paper's values; not judged.
    for name, convention in (("coarse_grained", "_cg"), ("time_mean", "_t")):
        for plane in ("xy", "xz"):
            m = max_cell_speed(run, plane, convention=convention)
            if m:
                entry[f"max_speed_{plane}_{name}_m_s"] = m[0]
                entry[f"{plane}_{name}_max_at_m"] = [m[1], m[2]]
    bar = run.stirrer
    edge = bar.leading_top_edge() if bar else None
    if xy and edge is not None:
        d = bar.direction()
        lo, hi = bar.stroke()
        entry["xy_max_at_m"] = [xy[1], xy[2]]
        entry["xy_max_distance_to_bar_edge_path_m"] = distance_to_segment(
            (xy[1], xy[2]), (edge + lo * d)[:2], (edge + hi * d)[:2])
        # For information: the cells the bar sweeps (below its top) hold
        # particles only part of the time, which then move with the bar.
        above = max_cell_speed(run, "xy", b_above=float(edge[1]))
        if above:
            entry["max_speed_xy_above_bar_m_s"] = above[0]
            entry["xy_max_above_bar_at_m"] = [above[1], above[2]]
    return entry


CELL_RULE = (f"over cells holding at least {CELL_COUNT_FRACTION:g}× the median "
             "particle-sample count of the non-empty cells")


def c8_xy_speeds(s, speeds):
    fr = figure_run(s.runs)
    e = speeds.get(s.key[fr], {}) if fr else {}
    return claim("C8", "Time-averaged velocities reach ~1e-3 m/s in the x-y plane, near the edge "
                 "of the moving bar",
                 f"for the μ = {fr.mu:g} run (the one drawn in Fig. 4): the largest x-y cell "
                 f"speed {CELL_RULE} lies in [{XY_SPEED_RANGE[0]:g}, {XY_SPEED_RANGE[1]:g}] m/s "
                 f"and its cell is within {EDGE_DISTANCE_MAX:g} m of the path of the bar's "
                 "leading top edge" if fr else "no runs",
                 speeds,
                 [("largest x-y cell speed (m/s)", e.get("max_speed_xy_m_s"),
                   Criterion.within(*XY_SPEED_RANGE)),
                  ("its distance to the path of the bar's edge (m)",
                   e.get("xy_max_distance_to_bar_edge_path_m"),
                   Criterion.below(EDGE_DISTANCE_MAX))],
                 "the cells below the bar's top are swept by it: particles are there only part "
                 "of the time and then move with the bar; max_speed_xy_above_bar_m_s (cells "
                 "above the bar's top) is given for comparison, not judged. The criterion "
                 "judges the conditional mean (MODEL.md's); max_speed_xy_coarse_grained_m_s "
                 "(Σ m v / Σ m over all samples, MercuryCG's) and max_speed_xy_time_mean_m_s "
                 "(empty samples at rest) give the other conventions, not judged")


def c9_xz_speeds(s, speeds):
    fr = figure_run(s.runs)
    e = speeds.get(s.key[fr], {}) if fr else {}
    vxy, vxz = e.get("max_speed_xy_m_s"), e.get("max_speed_xz_m_s")
    return claim("C9", "Time-averaged velocities in the x-z plane are less intense, ~2-3e-4 m/s",
                 f"for the μ = {fr.mu:g} run: the largest x-z cell speed ({CELL_RULE}) lies in "
                 f"[{XZ_SPEED_RANGE[0]:g}, {XZ_SPEED_RANGE[1]:g}] m/s and below the x-y maximum"
                 if fr else "no runs",
                 {k: {m: v.get(m) for m in ("max_speed_xz_m_s",
                                            "max_speed_xz_coarse_grained_m_s",
                                            "max_speed_xz_time_mean_m_s") if m in v}
                  for k, v in speeds.items()},
                 [("largest x-z cell speed (m/s)", vxz, Criterion.within(*XZ_SPEED_RANGE)),
                  ("largest x-y minus largest x-z cell speed (m/s)",
                   vxy - vxz if vxy is not None and vxz is not None else None,
                   Criterion.above(0.0))])


CLAIMS = [c1_small_sink, c2_large_rise, c3_jagged, c4_stronger_with_mu,
          c5_large_more_sensitive, c6_pb_grows, c7_pi_follows_bar, c8_xy_speeds, c9_xz_speeds]
# Claims whose tests over the seeds are made from per-seed components.
ENSEMBLE_TESTS = {"C5": c5_ensemble}


def claims_of_realisation(runs):
    """C1-C9 on one realisation (one run per friction, sorted by μ)."""
    s = Study(runs)
    speeds = {s.key[r]: cell_speeds(r) for r in runs}
    return [f(s, speeds) if f in (c8_xy_speeds, c9_xz_speeds) else f(s) for f in CLAIMS]


def ensemble_test(what, values, criterion):
    st = interval(values)
    return dict(what=what, mean=st["mean"], ci95=st["ci95"], n=st["n"],
                criterion=criterion.text(), verdict=criterion.verdict(st["ci95"]),
                mean_satisfies=criterion.satisfied(st["mean"]))


def ensemble_claim(per_seed):
    """One claim over the realisations (its per-seed dicts, in seed order)."""
    first = per_seed[0]
    names = []
    for c in per_seed:
        names += [t[0] for t in c["tests"] if t[0] not in names]
    values = {n: [] for n in names}
    criteria = {}
    for c in per_seed:
        got = {what: (v, crit) for what, v, crit in c["tests"]}
        for n in names:
            v, crit = got.get(n, (None, None))
            values[n].append(v)
            criteria[n] = criteria.get(n) or crit
    tests = [(n, values[n], criteria[n]) for n in names if criteria[n] is not None]
    if first["id"] in ENSEMBLE_TESTS:
        tests += ENSEMBLE_TESTS[first["id"]]({n: values[n] for n in names
                                              if criteria[n] is None})
    judged = [ensemble_test(*t) for t in tests]
    verdict = combine(t["verdict"] for t in judged)
    n = max((t["n"] for t in judged), default=0)
    note = first["note"]
    if judged and n < 2:
        note = "; ".join(x for x in (note, "one realisation (n = 1): no interval, so no "
                                     "verdict; mean_satisfies tells whether the single value "
                                     "meets the criterion") if x)
    return dict(id=first["id"], claim=first["claim"], criterion=first["criterion"],
                measured=clean(aggregate([c["measured"] for c in per_seed])),
                tests=clean(judged), verdict=verdict if judged else NOT_RESOLVED,
                mean_satisfies=bool(judged) and all(t["mean_satisfies"] for t in judged),
                note=note)


def evaluate_claims(realisations):
    """C1-C9 over the realisations (each a list of runs sorted by μ, one list
    per seed), in order."""
    per_seed = [claims_of_realisation(runs) for runs in realisations if runs]
    return [ensemble_claim([claims[i] for claims in per_seed]) for i in range(len(CLAIMS))]
