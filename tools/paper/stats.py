"""Ensemble statistics over the seeds of a study (docs/analysis.md,
"Ensembles"): the Student-t interval of a mean, the verdict of a claim's test
against its interval, and the aggregation of per-seed measures.

The interval of n values x_1..x_n (the realisations, one per seed) is
mean ± t_{0.975, n-1} s / sqrt(n), s the sample standard deviation (n - 1 in
the denominator): the 95 % confidence interval of the ensemble's expected
value if the realisations are independent and roughly normal. With n = 1 it
is undefined (no spread can be estimated from one value): ci95 is
[None, None] and every verdict "not resolved". Values that are missing or not
finite do not count in n.

Pure Python and numpy, no scipy: the t quantile comes from the regularised
incomplete beta function."""

import math

import numpy as np

CONFIDENCE = 0.95
INTERVAL_TEXT = ("mean over the seeds ± the Student-t 95 % half-width t(0.975, n−1)·s/√n "
                 "(s the sample standard deviation); undefined for n = 1")

HOLDS = "holds"
CONTRADICTED = "contradicted"
NOT_RESOLVED = "not resolved"


# ------------------------------------------------------- the t quantile ----

def _beta_cf(a, b, x):
    """Continued fraction of the incomplete beta function (modified Lentz)."""
    tiny, eps = 1e-300, 1e-15
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 400):
        m2 = 2 * m
        for num in (m * (b - m) * x / ((qam + m2) * (a + m2)),
                    -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))):
            d = 1.0 + num * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + num / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < eps:
            break
    return h


def incomplete_beta(a, b, x):
    """The regularised incomplete beta function I_x(a, b), 0 <= x <= 1."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    ln = (math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x)
          + b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(ln) * _beta_cf(a, b, x) / a
    return 1.0 - math.exp(ln) * _beta_cf(b, a, 1.0 - x) / b


def t_cdf(t, df):
    """P(T <= t) for Student's t with df degrees of freedom."""
    tail = 0.5 * incomplete_beta(0.5 * df, 0.5, df / (df + t * t))
    return 1.0 - tail if t >= 0 else tail


def t_quantile(p, df):
    """The p quantile of Student's t with df >= 1 degrees of freedom, 0 < p < 1
    (bisection to 1e-12 relative)."""
    if not 0.0 < p < 1.0 or df < 1:
        raise ValueError(f"t_quantile({p}, {df})")
    if p < 0.5:
        return -t_quantile(1.0 - p, df)
    lo, hi = 0.0, 1.0
    while t_cdf(hi, df) < p:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if t_cdf(mid, df) < p:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-12 * hi:
            break
    return 0.5 * (lo + hi)


# ------------------------------------------------------- the interval ----

def finite(values):
    """The values that are numbers and finite, as floats."""
    out = []
    for v in values:
        if v is None or isinstance(v, bool):
            continue
        try:
            x = float(v)
        except (TypeError, ValueError):
            continue
        if math.isfinite(x):
            out.append(x)
    return out


def half_width(sd, n, confidence=CONFIDENCE):
    """t(1 - (1 - confidence)/2, n - 1) sd / sqrt(n); None for n < 2."""
    if n < 2:
        return None
    return t_quantile(0.5 + 0.5 * confidence, n - 1) * sd / math.sqrt(n)


def interval(values, confidence=CONFIDENCE):
    """{"mean", "ci95": [lo, hi], "n"} of the finite values (mean None for
    n = 0; ci95 [None, None] for n < 2)."""
    xs = finite(values)
    n = len(xs)
    if n == 0:
        return {"mean": None, "ci95": [None, None], "n": 0}
    mean = math.fsum(xs) / n
    if n < 2:
        return {"mean": mean, "ci95": [None, None], "n": 1}
    sd = math.sqrt(math.fsum((x - mean) ** 2 for x in xs) / (n - 1))
    h = half_width(sd, n, confidence)
    return {"mean": mean, "ci95": [mean - h, mean + h], "n": n}


def band(matrix, confidence=CONFIDENCE):
    """Per column of a (realisations × samples) array: mean, lower, upper of
    the t interval (lower = upper = mean for a single row)."""
    m = np.asarray(matrix, dtype=float)
    mean = np.nanmean(m, axis=0)
    n = np.sum(np.isfinite(m), axis=0)
    if m.shape[0] < 2:
        return mean, mean, mean
    sd = np.nanstd(m, axis=0, ddof=1)
    quantile = {k: t_quantile(0.5 + 0.5 * confidence, k - 1) for k in set(n.tolist()) if k >= 2}
    q = np.array([quantile.get(k, np.nan) for k in n.tolist()])
    h = q * sd / np.sqrt(np.maximum(n, 1))
    return mean, mean - h, mean + h


# -------------------------------------------------------- the verdict ----

class Criterion:
    """What a claim's test asks of a quantity: below a value, above it, or
    within a range [lo, hi]."""

    def __init__(self, lo=None, hi=None):
        self.lo, self.hi = lo, hi

    @classmethod
    def below(cls, x):
        return cls(hi=x)

    @classmethod
    def above(cls, x):
        return cls(lo=x)

    @classmethod
    def within(cls, lo, hi):
        return cls(lo, hi)

    def text(self):
        if self.lo is not None and self.hi is not None:
            return f"in [{self.lo:g}, {self.hi:g}]"
        return f"< {self.hi:g}" if self.hi is not None else f"> {self.lo:g}"

    def satisfied(self, x):
        """Whether the value x (the ensemble mean) meets it."""
        if x is None or not math.isfinite(x):
            return False
        if self.lo is not None and self.hi is not None:
            return self.lo <= x <= self.hi
        return x < self.hi if self.hi is not None else x > self.lo

    def verdict(self, ci):
        """HOLDS if the interval ci = [a, b] lies inside the claim's region,
        CONTRADICTED if it lies wholly outside, NOT_RESOLVED if it straddles a
        bound or is undefined."""
        a, b = ci
        if a is None or b is None:
            return NOT_RESOLVED
        if self.lo is not None and self.hi is not None:
            if self.lo <= a and b <= self.hi:
                return HOLDS
            return CONTRADICTED if b < self.lo or a > self.hi else NOT_RESOLVED
        if self.hi is not None:
            return HOLDS if b < self.hi else CONTRADICTED if a >= self.hi else NOT_RESOLVED
        return HOLDS if a > self.lo else CONTRADICTED if b <= self.lo else NOT_RESOLVED


def combine(verdicts):
    """A claim made of several tests (every μ, two conditions): it holds if
    every test holds, is contradicted if any is, and is not resolved
    otherwise (or without tests)."""
    verdicts = list(verdicts)
    if not verdicts:
        return NOT_RESOLVED
    if CONTRADICTED in verdicts:
        return CONTRADICTED
    return HOLDS if all(v == HOLDS for v in verdicts) else NOT_RESOLVED


# ---------------------------------------------------------- aggregation ----

def is_number(x):
    return x is None or (isinstance(x, (int, float, np.integer, np.floating))
                         and not isinstance(x, bool))


def aggregate(items):
    """Per-seed values of one structure (dicts, lists, numbers) as one
    structure whose every number is interval() over the seeds: a number
    present in some seeds only counts those. Strings and flags: the first
    seed's."""
    items = list(items)
    present = [x for x in items if x is not None]
    if not present:
        return interval([])
    first = present[0]
    if isinstance(first, dict):
        keys = []
        for x in present:
            keys += [k for k in (x if isinstance(x, dict) else {}) if k not in keys]
        return {k: aggregate([x.get(k) if isinstance(x, dict) else None for x in items])
                for k in keys}
    if isinstance(first, (list, tuple)):
        size = max(len(x) for x in present if isinstance(x, (list, tuple)))
        return [aggregate([x[i] if isinstance(x, (list, tuple)) and i < len(x) else None
                           for x in items]) for i in range(size)]
    if all(is_number(x) for x in items):
        return interval(items)
    return first
