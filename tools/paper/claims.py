"""The paper's claims C1-C9 (MODEL.md, "What the paper reports") checked
against a set of runs, one function per claim; docs/analysis.md states the
criteria. Each claim is a dict: id, claim, criterion, measured (JSON-safe),
holds, note."""

import math

import numpy as np

from .runs import figure_run

PEAK_RATIO_MIN = 10.0         # spectral peak at the bar's period over the local background
MIN_PERIODS_FOR_SPECTRUM = 5  # bar periods a run needs for the spectral test
XY_SPEED_RANGE = (3e-4, 3e-3)  # "of 1e-3 m/s order": within a factor ~3
XZ_SPEED_RANGE = (1e-4, 6e-4)  # "of the order of 2-3e-4 m/s": within a factor 2
EDGE_DISTANCE_MAX = 0.05       # m: "near the edge of the moving bar"
CELL_COUNT_FRACTION = 0.1      # cells with fewer particle-samples than this x median are noise

UNTESTABLE_SPECTRUM = (f"not testable: needs at least {MIN_PERIODS_FOR_SPECTRUM} bar periods "
                       "of data (and a triangle bar motion)")
WINDOW_TEXT = ("Δ = mean over the last bar period − mean over the first (a quarter of the "
               "run if it is shorter than two periods)")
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


def max_cell_speed(run, plane, b_above=None):
    """(max speed over reliable cells, a, b of that cell) or None; with
    b_above, only over the cells whose centre's b coordinate exceeds it."""
    data = run.plane_field(plane)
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


def claim(cid, text, criterion, measured, holds, note=""):
    return dict(id=cid, claim=text, criterion=criterion, measured=clean(measured),
                holds=bool(holds), note=note)


class Study:
    """What several claims share: the runs, their labels, the runs with a
    usable time series and the first-to-last changes of their heights."""

    NEEDED = ("y_small", "y_large", "Y_small", "Y_large", "Pi")

    def __init__(self, runs):
        self.runs = runs
        self.key = {r: f"mu={r.mu:g}" for r in runs}
        self.with_ts = [r for r in runs if r.ts is not None and all(c in r.ts for c in self.NEEDED)
                        and len(r.ts["t"]) > 1]
        self.complete = bool(self.with_ts) and len(self.with_ts) == len(runs)
        self.missing_note = ("" if len(self.with_ts) == len(runs)
                             else "some runs lack timeseries.csv columns")
        self.delta = {}
        for r in self.with_ts:
            t, period = r.ts["t"], r.stirrer_period()
            ds, w = window_delta(t, r.ts["y_small"], period)
            dl, _ = window_delta(t, r.ts["y_large"], period)
            dys, _ = window_delta(t, r.ts["Y_small"], period)
            dyl, _ = window_delta(t, r.ts["Y_large"], period)
            self.delta[r] = dict(dy_small=ds, dy_large=dl, dY_small=dys, dY_large=dyl,
                                 window_s=w)

    def all_deltas(self, test):
        """test(delta) holds for every run (and every run has its deltas)."""
        return bool(self.delta) and len(self.delta) == len(self.runs) and \
            all(test(d) for d in self.delta.values())


# --------------------------------------------------------------- claims ----

def c1_small_sink(s):
    return claim("C1", "Small particles sink over the run (⟨y_small⟩ falls)",
                 f"Δ⟨y_small⟩ < 0 for every μ; {WINDOW_TEXT}",
                 {s.key[r]: {"dy_small_m": d["dy_small"], "dY_small": d["dY_small"],
                             "window_s": d["window_s"]} for r, d in s.delta.items()},
                 s.all_deltas(lambda d: d["dy_small"] < 0), s.missing_note)


def c2_large_rise(s):
    return claim("C2", "Large particles rise over the run (⟨y_large⟩ grows)",
                 f"Δ⟨y_large⟩ > 0 for every μ; {WINDOW_TEXT}",
                 {s.key[r]: {"dy_large_m": d["dy_large"], "dY_large": d["dY_large"]}
                  for r, d in s.delta.items()},
                 s.all_deltas(lambda d: d["dy_large"] > 0), s.missing_note)


def c3_jagged(s):
    jag, ok, note = {}, s.complete, s.missing_note
    for r in s.with_ts:
        jag[s.key[r]] = {}
        for col in ("y_small", "y_large"):
            entry, passes, testable = spectral_check(r, col)
            jag[s.key[r]][col] = entry
            ok = ok and passes
            note = note if testable else UNTESTABLE_SPECTRUM
    return claim("C3", "The ⟨y⟩ curves are jagged with the bar's period",
                 "for every μ, ⟨y_small⟩ and ⟨y_large⟩ (linearly detrended) have a spectral "
                 f"peak at the bar frequency f_b or 2 f_b at least {PEAK_RATIO_MIN:g}× the "
                 "median of the neighbouring bins (pure noise exceeds this with probability "
                 "~0.1 %)", jag, ok, note)


def c4_stronger_with_mu(s):
    mus = [r.mu for r in s.runs if r in s.delta]
    sep = [s.delta[r]["dy_large"] - s.delta[r]["dy_small"] for r in s.runs if r in s.delta]
    return claim("C4", "Segregation is stronger for higher μ",
                 "S(μ) = Δ⟨y_large⟩ − Δ⟨y_small⟩ increases strictly with μ over all runs",
                 {f"mu={m:g}": {"S_m": x} for m, x in zip(mus, sep)},
                 len(sep) == len(s.runs) and increasing(sep),
                 "" if len(sep) >= 2 else FEWER_THAN_TWO)


def c5_large_more_sensitive(s):
    have = [r for r in s.runs if r in s.delta]
    testable = len(have) >= 2
    if testable:
        lo, hi = have[0], have[-1]
        spread_large = abs(s.delta[hi]["dy_large"] - s.delta[lo]["dy_large"])
        spread_small = abs(s.delta[hi]["dy_small"] - s.delta[lo]["dy_small"])
    else:
        spread_large = spread_small = float("nan")
    return claim("C5", "The μ dependence of segregation is more pronounced for large particles",
                 "|Δ⟨y_large⟩(μ_max) − Δ⟨y_large⟩(μ_min)| > "
                 "|Δ⟨y_small⟩(μ_max) − Δ⟨y_small⟩(μ_min)|",
                 {"spread_large_m": spread_large, "spread_small_m": spread_small},
                 testable and spread_large > spread_small, "" if testable else FEWER_THAN_TWO)


def pb_values(run):
    sm = run.summary
    return [float(sm.get(k, float("nan"))) for k in ("P_B", "P_B_x", "P_B_y", "P_B_z")]


def c6_pb_grows(s):
    pb = [pb_values(r) for r in s.runs]
    return claim("C6", "Mixing (P_B) grows with μ", "P_B increases strictly with μ over all runs",
                 {s.key[r]: {"P_B": v[0], "P_B_x": v[1], "P_B_y": v[2], "P_B_z": v[3]}
                  for r, v in zip(s.runs, pb)},
                 increasing([v[0] for v in pb]), "" if len(s.runs) >= 2 else FEWER_THAN_TWO)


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
    follow, ok, note = {}, s.complete, s.missing_note
    for r in s.with_ts:
        entry, passes, testable = spectral_check(r, "Pi")
        ok = ok and passes
        note = note if testable else UNTESTABLE_SPECTRUM
        correlations(r, entry)
        follow[s.key[r]] = entry
    return claim("C7", "Π(t) follows the motion of the bar",
                 f"for every μ, Π(t) (linearly detrended) has a spectral peak at f_b or 2 f_b at "
                 f"least {PEAK_RATIO_MIN:g}× the median of the neighbouring bins; correlations "
                 "with the bar's displacement and speed are given for information",
                 follow, ok, note)


def cell_speeds(run):
    """The largest x-y and x-z cell speeds of a run, where the x-y one lies
    relative to the path of the bar's leading top edge, and the largest x-y
    speed above the bar's top."""
    xy, xz = max_cell_speed(run, "xy"), max_cell_speed(run, "xz")
    entry = {"max_speed_xy_m_s": xy[0] if xy else None,
             "max_speed_xz_m_s": xz[0] if xz else None}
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
    vxy, dist = e.get("max_speed_xy_m_s"), e.get("xy_max_distance_to_bar_edge_path_m")
    return claim("C8", "Time-averaged velocities reach ~1e-3 m/s in the x-y plane, near the edge "
                 "of the moving bar",
                 f"for the μ = {fr.mu:g} run (the one drawn in Fig. 4): the largest x-y cell "
                 f"speed {CELL_RULE} lies in [{XY_SPEED_RANGE[0]:g}, {XY_SPEED_RANGE[1]:g}] m/s "
                 f"and its cell is within {EDGE_DISTANCE_MAX:g} m of the path of the bar's "
                 "leading top edge" if fr else "no runs",
                 speeds, vxy is not None and dist is not None and
                 XY_SPEED_RANGE[0] <= vxy <= XY_SPEED_RANGE[1] and dist <= EDGE_DISTANCE_MAX,
                 "the cells below the bar's top are swept by it: particles are there only part "
                 "of the time and then move with the bar; max_speed_xy_above_bar_m_s (cells "
                 "above the bar's top) is given for comparison, not judged")


def c9_xz_speeds(s, speeds):
    fr = figure_run(s.runs)
    e = speeds.get(s.key[fr], {}) if fr else {}
    vxy, vxz = e.get("max_speed_xy_m_s"), e.get("max_speed_xz_m_s")
    return claim("C9", "Time-averaged velocities in the x-z plane are less intense, ~2-3e-4 m/s",
                 f"for the μ = {fr.mu:g} run: the largest x-z cell speed ({CELL_RULE}) lies in "
                 f"[{XZ_SPEED_RANGE[0]:g}, {XZ_SPEED_RANGE[1]:g}] m/s and below the x-y maximum"
                 if fr else "no runs",
                 {k: {"max_speed_xz_m_s": v.get("max_speed_xz_m_s")} for k, v in speeds.items()},
                 vxz is not None and vxy is not None and
                 XZ_SPEED_RANGE[0] <= vxz <= XZ_SPEED_RANGE[1] and vxz < vxy)


def evaluate_claims(runs):
    """C1-C9 for the runs (sorted by μ), in order."""
    s = Study(runs)
    speeds = {s.key[r]: cell_speeds(r) for r in runs}
    return [c1_small_sink(s), c2_large_rise(s), c3_jagged(s), c4_stronger_with_mu(s),
            c5_large_more_sensitive(s), c6_pb_grows(s), c7_pi_follows_bar(s),
            c8_xy_speeds(s, speeds), c9_xz_speeds(s, speeds)]
