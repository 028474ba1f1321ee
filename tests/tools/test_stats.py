#!/usr/bin/python3
"""The ensemble statistics of tools/paper/ on constructed numbers: the
Student-t quantile against published values, the interval of a mean, the
band of a time series, the verdict of a test against its interval, a claim's
verdict from its tests (C5's signed spread among them), the aggregation of
per-seed measures, the summary of a sweep (tools/paper/sweep.py), the
claims' first-to-last changes from phase_locked.csv and the largest cell
speed of each velocity-field convention.
Run by CTest (tools.stats); takes a second."""

import math
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))

from paper import claims, runs, stats, sweep  # noqa: E402
from paper.stats import CONTRADICTED, HOLDS, NOT_RESOLVED, Criterion  # noqa: E402

# t(0.975, df), Student's table (e.g. NIST/SEMATECH e-Handbook, 1.3.6.7.2), to
# the digits printed there.
T_975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 9: 2.262, 10: 2.228,
         20: 2.086, 30: 2.042, 100: 1.984}


class Quantile(unittest.TestCase):
    def test_table(self):
        for df, t in T_975.items():
            self.assertAlmostEqual(stats.t_quantile(0.975, df), t, places=3, msg=f"df {df}")

    def test_exact_forms(self):
        # df = 1 is Cauchy: t_p = tan(pi (p - 1/2)); df = 2: t_p = (2p - 1) sqrt(2 / (4p(1-p))).
        for p in (0.6, 0.9, 0.975, 0.995):
            self.assertAlmostEqual(stats.t_quantile(p, 1), math.tan(math.pi * (p - 0.5)),
                                   delta=1e-9 * math.tan(math.pi * (p - 0.5)))
            exact2 = (2 * p - 1) * math.sqrt(2.0 / (4 * p * (1 - p)))
            self.assertAlmostEqual(stats.t_quantile(p, 2), exact2, delta=1e-10 * exact2)
        self.assertAlmostEqual(stats.t_quantile(0.025, 4), -stats.t_quantile(0.975, 4), places=12)
        # Large df tends to the normal quantile 1.959964.
        self.assertAlmostEqual(stats.t_quantile(0.975, 100000), 1.959964, places=4)

    def test_cdf_inverts(self):
        for df in (1, 3, 7, 40):
            for p in (0.55, 0.8, 0.975, 0.999):
                self.assertAlmostEqual(stats.t_cdf(stats.t_quantile(p, df), df), p, places=11)

    def test_against_scipy_if_present(self):
        try:
            from scipy.stats import t as student
        except ImportError:
            self.skipTest("no scipy (not a dependency): the table and exact forms suffice")
        for df in (1, 2, 3, 5, 8, 13, 50):
            for p in (0.9, 0.975, 0.995):
                self.assertAlmostEqual(stats.t_quantile(p, df), student.ppf(p, df),
                                       delta=1e-7 * student.ppf(p, df))


class Interval(unittest.TestCase):
    def test_three_values(self):
        # 1, 2, 3: mean 2, s = 1, half-width t(0.975, 2) / sqrt(3) = 4.302653 / 1.732051.
        st = stats.interval([1.0, 2.0, 3.0])
        self.assertEqual(st["n"], 3)
        self.assertAlmostEqual(st["mean"], 2.0)
        h = stats.t_quantile(0.975, 2) / math.sqrt(3)
        self.assertAlmostEqual(h, 2.484138, places=5)
        self.assertAlmostEqual(st["ci95"][0], 2.0 - h, places=12)
        self.assertAlmostEqual(st["ci95"][1], 2.0 + h, places=12)

    def test_two_values(self):
        st = stats.interval([0.5, 1.5])  # s = 1/sqrt(2): half-width 12.706 / 2
        self.assertAlmostEqual(st["ci95"][1] - 1.0, stats.t_quantile(0.975, 1) / 2, places=12)

    def test_one_zero_and_missing(self):
        self.assertEqual(stats.interval([4.0]), {"mean": 4.0, "ci95": [None, None], "n": 1})
        self.assertEqual(stats.interval([]), {"mean": None, "ci95": [None, None], "n": 0})
        st = stats.interval([1.0, None, float("nan"), 3.0, float("inf")])
        self.assertEqual(st["n"], 2)
        self.assertAlmostEqual(st["mean"], 2.0)

    def test_equal_values(self):
        self.assertEqual(stats.interval([2.5, 2.5, 2.5])["ci95"], [2.5, 2.5])

    def test_coverage(self):
        # The interval covers the true mean in ~95 % of repeated experiments:
        # 4000 experiments of n = 4 normal values; binomial sd 0.34 %, so the
        # bounds are ~4 sd wide.
        import numpy as np
        rng = np.random.default_rng(3)
        hits = 0
        for _ in range(4000):
            lo, hi = stats.interval(rng.normal(10.0, 2.0, 4))["ci95"]
            hits += lo <= 10.0 <= hi
        self.assertGreater(hits / 4000, 0.936)
        self.assertLess(hits / 4000, 0.964)

    def test_band(self):
        import numpy as np
        m = np.array([[1.0, 10.0], [3.0, 10.0], [2.0, 13.0]])
        mean, lo, hi = stats.band(m)
        for j in range(2):
            st = stats.interval(m[:, j])
            self.assertAlmostEqual(mean[j], st["mean"])
            self.assertAlmostEqual(lo[j], st["ci95"][0])
            self.assertAlmostEqual(hi[j], st["ci95"][1])
        one = stats.band(m[:1])
        self.assertTrue((one[1] == one[0]).all() and (one[2] == one[0]).all())


class Verdict(unittest.TestCase):
    def test_below(self):
        c = Criterion.below(0.0)
        self.assertEqual(c.verdict([-2.0, -1.0]), HOLDS)
        self.assertEqual(c.verdict([-1.0, 0.5]), NOT_RESOLVED)
        self.assertEqual(c.verdict([0.1, 2.0]), CONTRADICTED)
        self.assertEqual(c.verdict([0.0, 2.0]), CONTRADICTED)  # never below 0
        self.assertEqual(c.verdict([None, None]), NOT_RESOLVED)
        self.assertTrue(c.satisfied(-1e-9) and not c.satisfied(0.0) and not c.satisfied(None))

    def test_above(self):
        c = Criterion.above(1.0)
        self.assertEqual(c.verdict([1.5, 3.0]), HOLDS)
        self.assertEqual(c.verdict([0.5, 3.0]), NOT_RESOLVED)
        self.assertEqual(c.verdict([-3.0, 1.0]), CONTRADICTED)

    def test_within(self):
        c = Criterion.within(3e-4, 3e-3)
        self.assertEqual(c.verdict([5e-4, 1e-3]), HOLDS)
        self.assertEqual(c.verdict([3e-4, 3e-3]), HOLDS)
        self.assertEqual(c.verdict([2e-4, 1e-3]), NOT_RESOLVED)
        self.assertEqual(c.verdict([1e-3, 5e-3]), NOT_RESOLVED)
        self.assertEqual(c.verdict([1e-4, 5e-3]), NOT_RESOLVED)  # wider than the range
        self.assertEqual(c.verdict([4e-3, 5e-3]), CONTRADICTED)
        self.assertEqual(c.verdict([1e-5, 2e-4]), CONTRADICTED)
        self.assertEqual(c.text(), "in [0.0003, 0.003]")

    def test_combine(self):
        self.assertEqual(stats.combine([HOLDS, HOLDS]), HOLDS)
        self.assertEqual(stats.combine([HOLDS, NOT_RESOLVED]), NOT_RESOLVED)
        self.assertEqual(stats.combine([NOT_RESOLVED, CONTRADICTED, HOLDS]), CONTRADICTED)
        self.assertEqual(stats.combine([]), NOT_RESOLVED)


def per_seed(cid, values, criterion, measured=None):
    """Constructed per-seed claims: test "x" with one value per seed."""
    return [claims.claim(cid, "a claim", "a criterion", measured or {"x": v},
                         [("x", v, criterion)]) for v in values]


class ClaimVerdict(unittest.TestCase):
    def test_holds_contradicted_unresolved(self):
        below = Criterion.below(0.0)
        c = claims.ensemble_claim(per_seed("C1", [-1.0, -1.2, -0.9], below))
        self.assertEqual(c["verdict"], HOLDS)
        self.assertTrue(c["mean_satisfies"])
        self.assertEqual(c["tests"][0]["n"], 3)
        self.assertEqual(c["measured"]["x"]["n"], 3)
        c = claims.ensemble_claim(per_seed("C1", [1.0, 1.2, 0.9], below))
        self.assertEqual(c["verdict"], CONTRADICTED)
        c = claims.ensemble_claim(per_seed("C1", [-1.0, 0.8, -0.5], below))
        self.assertEqual(c["verdict"], NOT_RESOLVED)
        self.assertTrue(c["mean_satisfies"])  # the mean is below 0, the interval is not

    def test_one_seed_is_not_resolved(self):
        c = claims.ensemble_claim(per_seed("C1", [-1.0], Criterion.below(0.0)))
        self.assertEqual(c["verdict"], NOT_RESOLVED)
        self.assertTrue(c["mean_satisfies"])
        self.assertEqual(c["tests"][0]["ci95"], [None, None])
        self.assertIn("n = 1", c["note"])

    def test_a_missing_seed_value(self):
        c = claims.ensemble_claim(per_seed("C1", [-1.0, None, -1.1, -0.9], Criterion.below(0.0)))
        self.assertEqual(c["tests"][0]["n"], 3)
        self.assertEqual(c["verdict"], HOLDS)

    def test_c5_signed_spread(self):
        # d_L > 0 (large rise more at high mu), d_S < 0: Q = d_L + d_S per seed.
        def seed(dl, ds):
            return claims.claim("C5", "c", "k", {}, [("dl", dl, None), ("ds", ds, None)])
        c = claims.ensemble_claim([seed(0.03, -0.01), seed(0.025, -0.012), seed(0.035, -0.009)])
        self.assertEqual(len(c["tests"]), 1)
        self.assertAlmostEqual(c["tests"][0]["mean"], (0.02 + 0.013 + 0.026) / 3)
        self.assertEqual(c["verdict"], HOLDS)
        # The small particles' change the larger: contradicted (as in our study).
        c = claims.ensemble_claim([seed(0.017, -0.083), seed(0.02, -0.09), seed(0.015, -0.07)])
        self.assertEqual(c["verdict"], CONTRADICTED)
        # One seed: |d_L| - |d_S| exactly, no interval.
        c = claims.ensemble_claim([seed(-0.03, 0.01)])
        self.assertAlmostEqual(c["tests"][0]["mean"], 0.02)
        self.assertEqual(c["verdict"], NOT_RESOLVED)

    def test_every_mu(self):
        def seed(a, b):
            return claims.claim("C2", "c", "k", {}, [("mu=0.2", a, Criterion.above(0.0)),
                                                     ("mu=0.8", b, Criterion.above(0.0))])
        c = claims.ensemble_claim([seed(1.0, -1.0), seed(1.1, -1.2), seed(0.9, -0.8)])
        self.assertEqual([t["verdict"] for t in c["tests"]], [HOLDS, CONTRADICTED])
        self.assertEqual(c["verdict"], CONTRADICTED)
        self.assertFalse(c["mean_satisfies"])


class Aggregate(unittest.TestCase):
    def test_nested(self):
        out = stats.aggregate([{"a": 1.0, "b": {"c": [1.0, 2.0]}, "s": "x"},
                               {"a": 3.0, "b": {"c": [3.0, 4.0]}, "s": "x"},
                               {"a": None, "b": {"c": [5.0, 6.0]}, "s": "x"}])
        self.assertEqual(out["a"]["n"], 2)
        self.assertAlmostEqual(out["a"]["mean"], 2.0)
        self.assertAlmostEqual(out["b"]["c"][1]["mean"], 4.0)
        self.assertEqual(out["b"]["c"][0]["n"], 3)
        self.assertEqual(out["s"], "x")

    def test_key_in_some_seeds_only(self):
        out = stats.aggregate([{"a": 1.0}, {"a": 2.0, "b": 5.0}])
        self.assertEqual(out["b"], {"mean": 5.0, "ci95": [None, None], "n": 1})


class Sweep(unittest.TestCase):
    def test_parse_value(self):
        self.assertEqual(sweep.parse_value("3"), 3)
        self.assertEqual(sweep.parse_value("1_000"), 1000)
        self.assertEqual(sweep.parse_value("0.25"), 0.25)
        self.assertEqual(sweep.parse_value("1e-3"), 1e-3)
        self.assertEqual(sweep.parse_value("true"), True)
        self.assertEqual(sweep.parse_value('"hertz_mindlin"'), "hertz_mindlin")
        self.assertEqual(sweep.parse_value("verlet"), "verlet")
        self.assertEqual(sweep.parse_value("[1, 2]"), "[1, 2]")

    def test_scalar_measures(self):
        m = sweep.scalar_measures({"scenario": {"x": 1}, "derived": {"dt": 1.0}, "analysis": {},
                                   "dt": 2e-5, "P_B": None, "quick": True, "demix_version": "0",
                                   "preparation": {"time": 0.3, "settle": True}})
        self.assertEqual(set(m), {"dt", "P_B", "preparation.time"})
        self.assertTrue(math.isnan(m["P_B"]))

    def test_grid_points(self):
        runs = [{"folder": f"k={v}/seed{s}", "values": {"k": v}, "complete": s != 2,
                 "summary": {"P_B": v + 0.1 * s} if s != 2 else {}}
                for v in (1, 2) for s in range(3)]
        points = sweep.grid_points(runs, ["P_B"])
        self.assertEqual([p["folder"] for p in points], ["k=1", "k=2"])
        self.assertEqual([p["runs"] for p in points], [3, 3])
        self.assertEqual([p["complete"] for p in points], [2, 2])
        st = points[1]["measures"]["P_B"]
        self.assertEqual(st["n"], 2)
        self.assertAlmostEqual(st["mean"], 2.05)
        self.assertAlmostEqual(st["ci95"][1] - st["mean"], stats.t_quantile(0.975, 1) * 0.05)


class FakeRun:
    """The files of a run folder that the claims below read."""

    def __init__(self, folder):
        self.folder, self.problems, self.name = folder, [], "fake"
        self._cache = {}

    path = runs.Run.path
    csv = runs.Run.csv
    phase_locked = runs.Run.phase_locked
    plane_field = runs.Run.plane_field


def write(path, text):
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


class PhaseLockedDelta(unittest.TestCase):
    def test_first_to_last_row(self):
        with tempfile.TemporaryDirectory() as d:
            run = FakeRun(d)
            self.assertIsNone(claims.phase_delta(run))  # no file: the period means
            write(os.path.join(d, "phase_locked.csv"),
                  "period,t,y_small,y_large,Y_small,Y_large\n"
                  "0,0,0.05,0.07,0.40,0.56\n1,20,0.049,0.072,0.39,0.58\n"
                  "2,40,0.045,0.075,0.36,0.60\n")
            run = FakeRun(d)
            delta = claims.phase_delta(run)
            self.assertAlmostEqual(delta["dy_small"], 0.045 - 0.05, places=15)
            self.assertAlmostEqual(delta["dy_large"], 0.075 - 0.07, places=15)
            self.assertAlmostEqual(delta["dY_large"], 0.60 - 0.56, places=15)
            self.assertEqual((delta["t_first_s"], delta["t_last_s"]), (0.0, 40.0))
            self.assertEqual(delta["basis"], "phase_locked")

    def test_one_row_or_missing_columns_fall_back(self):
        with tempfile.TemporaryDirectory() as d:
            write(os.path.join(d, "phase_locked.csv"),
                  "period,t,y_small,y_large,Y_small,Y_large\n0,0,0.05,0.07,0.4,0.56\n")
            self.assertIsNone(claims.phase_delta(FakeRun(d)))
            write(os.path.join(d, "phase_locked.csv"), "period,t,y_small\n0,0,1\n1,20,2\n")
            self.assertIsNone(claims.phase_delta(FakeRun(d)))


class FieldConventions(unittest.TestCase):
    def test_largest_speed_of_each_convention(self):
        # Two reliable cells: a swept one (occupied half the time, moving with
        # the bar at 0.01 m/s) and a quiet one (always occupied, 1e-3 m/s).
        with tempfile.TemporaryDirectory() as d:
            write(os.path.join(d, "velocity_field_xy.csv"),
                  "x,y,vx,vy,count,vx_cg,vy_cg,vx_t,vy_t,occupancy\n"
                  "0.005,0.005,0.01,0,100,0.009,0,0.005,0,0.5\n"
                  "0.015,0.005,0.001,0,200,0.001,0,0.001,0,1\n")
            run = FakeRun(d)
            self.assertAlmostEqual(claims.max_cell_speed(run, "xy")[0], 0.01)
            self.assertAlmostEqual(claims.max_cell_speed(run, "xy", convention="_cg")[0], 0.009)
            self.assertAlmostEqual(claims.max_cell_speed(run, "xy", convention="_t")[0], 0.005)
            write(os.path.join(d, "velocity_field_xz.csv"), "x,z,vx,vz,count\n0.005,0.005,1,0,1\n")
            self.assertIsNone(claims.max_cell_speed(FakeRun(d), "xz", convention="_t"))


if __name__ == "__main__":
    unittest.main()
