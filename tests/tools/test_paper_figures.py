#!/usr/bin/python3
"""Checks tools/paper_figures.py on fabricated run folders
(tools/make_fake_paper_run.py): every figure, report.html and claims.json are
written; with one seed the claims' means meet the criteria on data made to
satisfy them and miss them where the data are made to break them (verdict
"not resolved": no interval from one seed), with three seeds (mu*/seed*/) the
verdicts are "holds" and "contradicted", and "not resolved" where the seeds
spread widely; a quick run is flagged; the bar is the run's moving
body whatever its name (a static body named "bar" is not it) and its
displacement is read from the time series; a missing input is reported and
gives exit status 1. Run by CTest; takes ~30 s of CPU."""

import json
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.join(HERE, "..", "..", "tools")
FIGURES = ["fig2a_initial.png", "fig2b_trajectories.png", "fig2c_t190.png", "fig2d_final.png",
           "fig2_all_mu.png", "fig3_histogram.png", "fig4a_velocity_xy.png",
           "fig4b_velocity_xz.png", "fig4c_velocity_yz.png", "fig5_mean_height.png",
           "fig6_bed_height.png", "fig7_normalised_height.png", "fig8_mixing.png",
           "fig9_PB_vs_mu.png"]
CAPTION_STARTS = ["Fig. 2 Initial (a)", "Fig. 3 Histogram", "Fig. 4 Fields", "Fig. 5 Evolution",
                  "Fig. 6 Evolution", "Fig. 7 Evolution", "Fig. 8 Evolution", "Fig. 9 Total"]

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def run(*args):
    p = subprocess.run([sys.executable, *args], capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def make(outdir, *flags):
    rc, out = run(os.path.join(TOOLS, "make_fake_paper_run.py"), outdir, *flags)
    if rc != 0:
        print(out)
        sys.exit(f"make_fake_paper_run.py failed ({rc})")


def figures(outdir, *flags):
    return run(os.path.join(TOOLS, "paper_figures.py"), outdir, *flags)


def claims_of(outdir):
    with open(os.path.join(outdir, "claims.json")) as f:
        data = json.load(f)
    return data, {c["id"]: c for c in data["claims"]}


def check_outputs(outdir, label):
    for name in FIGURES:
        path = os.path.join(outdir, "figures", name)
        ok = os.path.exists(path) and os.path.getsize(path) > 1000
        if ok:
            with open(path, "rb") as f:
                ok = f.read(8) == b"\x89PNG\r\n\x1a\n"
        check(ok, f"{label}: {name} is a PNG")
    with open(os.path.join(outdir, "report.html"), encoding="utf-8") as f:
        report = f.read()
    for name in FIGURES:
        check(f"src='figures/{name}'" in report, f"{label}: report shows {name}")
    for cap in CAPTION_STARTS:
        check(cap in report, f"{label}: report has the caption '{cap}...'")
    for key in ("dt (s)", "contact time (s)", "wall time (s)", "max relative overlap"):
        check(key in report, f"{label}: report lists '{key}'")
    return report


def check_good(tmp):
    """Data shaped to satisfy every claim, 200 s."""
    good = os.path.join(tmp, "good")
    make(good)
    rc, out = figures(good)
    check(rc == 0, f"good: exit status 0 (got {rc}): {out}")
    report = check_outputs(good, "good")
    data, claims = claims_of(good)
    check(len(claims) == 9, "good: nine claims")
    for cid, c in claims.items():
        check(c["mean_satisfies"] is True and c["verdict"] == "not resolved"
              and "n = 1" in c["note"], f"good: {cid} met by one seed, not resolved "
                                        f"({c['verdict']}, {c['measured']})")
    check(data["quick"] is False and "Shortened run" not in report, "good: not flagged quick")
    pb = claims["C6"]["measured"]["mu=0.5"]["P_B"]
    check(abs(pb["mean"] - 6.5e-4) < 1e-4 and pb["n"] == 1 and pb["ci95"] == [None, None],
          f"good: P_B of mu = 0.5 read from summary.json, one seed: {pb}")
    c8 = {k: v["mean"] if isinstance(v, dict) else [x["mean"] for x in v]
          for k, v in claims["C8"]["measured"]["mu=0.5"].items()}
    check(c8.get("max_speed_xy_above_bar_m_s") is not None
          and c8["max_speed_xy_above_bar_m_s"] <= c8["max_speed_xy_m_s"]
          and c8["xy_max_above_bar_at_m"][1] > 0.05,
          f"good: C8 gives the largest x-y speed above the bar's top (y > 0.05 m): {c8}")
    return good


def verdicts(outdir):
    return {cid: c["verdict"] for cid, c in claims_of(outdir)[1].items()}


def check_seeds(tmp):
    """Three seeds per mu: the ensemble verdicts."""
    good = os.path.join(tmp, "good3")
    make(good, "--seeds", "3")
    rc, out = figures(good)
    check(rc == 0, f"good3: exit status 0 (got {rc}): {out}")
    report = check_outputs(good, "good3")
    data, claims = claims_of(good)
    check(data["seeds"] == 3 and len(data["runs"]) == 9, f"good3: {data['seeds']} seeds")
    for cid, c in claims.items():
        check(c["verdict"] == "holds", f"good3: {cid} holds over 3 seeds ({c['tests']})")
        check(all(t["n"] == 3 and None not in t["ci95"] for t in c["tests"]),
              f"good3: {cid}: every test over n = 3 with an interval")
    pb = claims["C6"]["measured"]["mu=0.5"]["P_B"]
    check(pb["n"] == 3 and pb["ci95"][0] < pb["mean"] < pb["ci95"][1], f"good3: P_B {pb}")
    check("3 seeds per μ" in report, "good3: the report says 3 seeds per μ")
    bad = os.path.join(tmp, "bad3")
    make(bad, "--seeds", "3", "--break-claims")
    figures(bad)
    v = verdicts(bad)
    check(all(v[c] == "contradicted" for c in ("C1", "C4", "C6", "C9")) and
          all(v[c] == "holds" for c in ("C2", "C3", "C5", "C7", "C8")),
          f"bad3: C1, C4, C6, C9 contradicted, the others hold: {v}")
    wide = os.path.join(tmp, "wide3")
    make(wide, "--seeds", "3", "--spread", "1.0")
    figures(wide)
    v = verdicts(wide)
    check(v["C4"] == "not resolved" and v["C6"] == "not resolved",
          f"wide3: seeds spread by 100 %: C4 and C6 not resolved: {v}")


def check_bad(tmp):
    """Quick data with C1, C4, C6, C9 broken; too short for C3, C7."""
    bad = os.path.join(tmp, "bad")
    make(bad, "--quick", "--break-claims")
    rc, out = figures(bad)
    check(rc == 0, f"bad: exit status 0 (got {rc}): {out}")
    report = check_outputs(bad, "bad")
    data, claims = claims_of(bad)
    check(data["quick"] is True and "Shortened run" in report, "bad: flagged as quick")
    for cid in ("C1", "C3", "C4", "C6", "C7", "C9"):
        check(claims[cid]["mean_satisfies"] is False, f"bad: {cid} fails")
    for cid in ("C2", "C5", "C8"):
        check(claims[cid]["mean_satisfies"] is True, f"bad: {cid} still holds")
    check("not testable" in claims["C3"]["note"], "bad: C3 says why it is not testable")


def check_renamed(tmp, good):
    """The moving body named "stirrer", after a static one named "bar": the
    same claims as with the bar named "bar" (the same data)."""
    renamed = os.path.join(tmp, "renamed")
    make(renamed, "--body", "stirrer")
    rc, out = figures(renamed)
    check(rc == 0, f"renamed: exit status 0 (got {rc}): {out}")
    check_outputs(renamed, "renamed")
    _, claims_r = claims_of(renamed)
    _, claims_g = claims_of(good)
    check(claims_r == claims_g, "renamed: the same claims as with the body named bar")
    check(claims_r["C7"]["measured"]["mu=0.5"]["corr_with_bar_displacement"]["mean"] is not None,
          "renamed: C7 correlates Pi with the stirrer's displacement")


def check_missing(good):
    """A missing input: reported, the rest drawn, exit status 1. The bar's
    displacement is read from the time series: without its column the run
    says so."""
    os.remove(os.path.join(good, "mu0.5", "trajectories.csv"))
    series = os.path.join(good, "mu0.2", "timeseries.csv")
    with open(series) as f:
        text = f.read()
    with open(series, "w") as f:
        f.write(text.replace("bar_displacement", "other_displacement", 1))
    rc, out = figures(good)
    check(rc == 1, f"missing input: exit status 1 (got {rc})")
    check("trajectories.csv" in out, "missing input: named on stderr")
    check("mu0.2: timeseries.csv has no column bar_displacement" in out,
          f"missing input: the missing displacement column is named: {out}")
    data, _ = claims_of(good)
    check(data["missing_figures"] == ["fig2b_trajectories.png"],
          f"missing input: only fig2b missing ({data['missing_figures']})")
    with open(os.path.join(good, "report.html"), encoding="utf-8") as f:
        check("Missing or unreadable inputs" in f.read(), "missing input: in the report")


def main():
    tmp = tempfile.mkdtemp(prefix="demix_paper_figures_")
    try:
        good = check_good(tmp)
        check_bad(tmp)
        # --quick on the command line flags a full run too.
        rc, _ = figures(good, "--quick")
        data, _ = claims_of(good)
        check(rc == 0 and data["quick"] is True, "--quick flags the report")
        check_renamed(tmp, good)
        check_seeds(tmp)
        check_missing(good)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("paper_figures: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
