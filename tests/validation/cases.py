"""The validation cases: for each, a scenario (cases/*.toml, a variant by
--set overrides), what is measured, the expected value and where it comes
from. validate.py runs them and measures; nothing here runs anything.

Expected values are computed from the scenario's own parameters (read from
its files, overrides applied), so a case states its physics once.
"""
import math
from dataclasses import dataclass, field
from typing import Callable


@dataclass
class Check:
    quantity: str
    unit: str
    measure: str  # name of a measurement in validate.py
    expected: float
    tolerance: float  # relative, or absolute when absolute is set
    source: str
    absolute: bool = False
    aggregate: str = "mean"  # over the runs of a case with phases > 1: "mean" or "worst"


@dataclass
class Case:
    name: str
    title: str
    scenario: str  # file in cases/
    tool: str  # "run" (demix run) or "trace" (demix_trace, per-step values)
    checks: Callable  # (Scenario) -> list[Check]
    sets: list = field(default_factory=list)
    phases: int = 1  # runs with the first contact delayed by k/phases of a step


# ---- reference physics ----

HERTZ = "Hertz theory (Johnson 1985, Contact Mechanics, Sect. 11.4)"


def sphere_mass(r, rho):
    return 4.0 / 3.0 * math.pi * r**3 * rho


def hertz_impact(e_star, r_eff, m_eff, speed):
    """Elastic Hertz impact at normal speed V: largest overlap
    d = (15 m* V^2 / (16 E* sqrt(R*)))^(2/5), largest force (4/3) E* sqrt(R*) d^(3/2),
    duration 2 d / V * int_0^1 (1 - u^(5/2))^(-1/2) du = 2.9432 d / V."""
    d = (15.0 * m_eff * speed**2 / (16.0 * e_star * math.sqrt(r_eff))) ** 0.4
    f = 4.0 / 3.0 * e_star * math.sqrt(r_eff) * d**1.5
    b = math.gamma(1.4) * math.gamma(0.5) / math.gamma(0.9)
    return {"max_overlap": d, "max_force": f, "contact_time": 2.0 * b * d / speed}


def hooke_collision(k_n, m_eff, gamma_n):
    """LAMMPS gran/hooke/history head-on: t_c = pi / w, e = exp(-gamma_n t_c / 2),
    w = sqrt(k_n / m* - gamma_n^2 / 4) (the force may pull: ../shared/peers/contact.txt)."""
    w = math.sqrt(k_n / m_eff - 0.25 * gamma_n**2)
    t_c = math.pi / w
    return {"contact_time": t_c, "restitution": math.exp(-0.5 * gamma_n * t_c)}


# ---- the cases ----

GEAR_NOTE = ("; tolerance: the target of an elastic collision (issue 9); measured within 5e-6 "
             "(before the edge corrections of the laws, a few 1e-4: the force's second derivative "
             "is singular at first touch)")
JUMP_NOTE = ("; tolerance of the worst phase: the damping force jumps from 0 to m* gamma_n v at "
             "first touch, an error of first order in dt that depends on where the touch falls "
             "in a step, which the law's edge corrections remove (docs/contact-laws.md); measured "
             "below 2.2e-4 (before: +-2 % at dt = t_c/35)")
CALIBRATION_NOTE = ("; tolerance of the mean: the damping is calibrated for the integrator and dt "
                    "on the reference pair (scenario/step_calibration.cpp); measured within 3.6e-5 (before: up to 1.6e-3)")


def elastic_hertz_checks(ref, src, restitution):
    """Chung & Ooi tests 1 and 2: the elastic impact's peaks and duration
    against Hertz theory (ref), and e = 1 (measured as `restitution`)."""
    return [
        Check("largest overlap", "m", "max_overlap", ref["max_overlap"], 0.002, src),
        Check("largest normal force", "N", "max_force", ref["max_force"], 0.002, src),
        Check("contact duration", "s", "contact_time", ref["contact_time"], 0.002, src),
        Check("restitution", "", restitution, 1.0, 1e-4, "elastic: e = 1" + GEAR_NOTE, True),
    ]


def chung_ooi_1(sc):
    m = sc.material
    r = sc.particles[0]["radius"]
    e_star = m["youngs_modulus"] / (2.0 * (1.0 - m["poisson_ratio"] ** 2))
    speed = abs(sc.particles[0]["vx"] - sc.particles[1]["vx"])
    ref = hertz_impact(e_star, 0.5 * r, 0.5 * sphere_mass(r, m["density"]), speed)
    src = HERTZ + ", two identical spheres: E* = E/(2(1-nu^2)), R* = r/2, m* = m/2"
    return elastic_hertz_checks(ref, src, "restitution_pair")


def chung_ooi_2(sc):
    m = sc.material
    p = sc.particles[0]
    e_star = m["youngs_modulus"] / (1.0 - m["poisson_ratio"] ** 2)
    ref = hertz_impact(e_star, p["radius"], sphere_mass(p["radius"], m["density"]), abs(p["vy"]))
    src = HERTZ + ", sphere on a rigid plane: E* = E/(1-nu^2), R* = r, m* = m"
    return elastic_hertz_checks(ref, src, "restitution_wall")


HERTZ_E_SOURCE = ("Chung & Ooi (2011) test 3: output e = input e (the law is calibrated for e "
                  "exactly, hertz_calibration.hpp)")
HERTZ_ONSET_NOTE = ("; tolerance: the Hertz damping force grows as h^(1/4) v from first touch, "
                    "so the result depends on where the touch falls in a step; the law's edge "
                    "corrections remove most of it: measured within 1.2e-4 (the worst of 16 phases: "
                    "hertz_phases; before: 2.4e-3)")


def restitution_wall(sc):
    e = sc.material["restitution"]
    return [Check("restitution", "", "restitution_wall", e, 5e-4, HERTZ_E_SOURCE + HERTZ_ONSET_NOTE)]


def hertz_phases(sc):
    e = sc.material["restitution"]
    return [Check("restitution", "", "restitution_wall", e, 1e-4, HERTZ_E_SOURCE),
            Check("restitution", "", "restitution_wall", e, 5e-4,
                  HERTZ_E_SOURCE + HERTZ_ONSET_NOTE, aggregate="worst")]


def rolling(sc):
    mu = sc.material["friction"]
    g = -sc.gravity[1]
    v0 = sc.particles[0]["vx"]
    src = ("rigid sphere, Coulomb friction: v = v0 - mu g t until the contact point "
           "sticks; angular momentum about it is kept: I = 2/5 m r^2 gives 5/7 v0")
    return [
        Check("deceleration while sliding", "m/s^2", "rolling_deceleration", mu * g, 0.005, src),
        Check("start of rolling 2 v0 / (7 mu g)", "s", "rolling_time",
              2.0 * v0 / (7.0 * mu * g), 0.005, src),
        Check("rolling speed / v0", "", "rolling_speed_ratio", 5.0 / 7.0, 0.002, src),
    ]


def restitution_phases(sc, measure, src):
    e = sc.material["restitution"]
    return [Check("restitution", "", measure, e, 1e-4, src + CALIBRATION_NOTE),
            Check("restitution", "", measure, e, 1e-3, src + JUMP_NOTE, aggregate="worst")]


def paper_pair(sc):
    return restitution_phases(sc, "restitution_pair",
                              "requested e: gamma_n solves the clamped linear collision of the "
                              "reference pair exactly (paper_calibration.hpp)")


def paper_wall(sc):
    return restitution_phases(sc, "restitution_wall",
                              "requested e: a sphere on a wall (r_ij = r, m_ij = m) has the "
                              "frequency of a pair of its size, so the pair's gamma_n gives the "
                              "same e")


def paper_elastic(sc):
    src = "e = 1 (gamma_n = gamma_t = 0), frictionless: energy is kept"
    note = ("; tolerance of the worst phase: the elastic force kinks at first touch and at release, "
            "which the law's edge corrections take into account: measured within 8.5e-5 (before: "
            "+-0.6 % at t_c/20); the target for e is 1e-4, 2e-4 for e^2")
    return [Check("kinetic energy after / before", "", "energy_ratio", 1.0, 1e-4, src, True),
            Check("kinetic energy after / before", "", "energy_ratio", 1.0, 2e-4, src + note,
                  True, aggregate="worst")]


def hooke(sc, wall):
    c, m = sc.contact, sc.material
    p = sc.particles[0]
    mass = sphere_mass(p["radius"], m["density"])
    ref = hooke_collision(c["k_n"], mass if wall else 0.5 * mass, c["gamma_n"])
    src = ("LAMMPS gran/hooke/history closed form, as in ../shared/peers/contact.txt "
           f"(r = {p['radius']} m: e = {ref['restitution']:.3f}, t_c = {ref['contact_time']:.4g} s)")
    measure = "restitution_wall" if wall else "restitution_pair"
    return [
        Check("restitution", "", measure, ref["restitution"], 2e-4, src + CALIBRATION_NOTE),
        Check("restitution", "", measure, ref["restitution"], 1e-3, src + JUMP_NOTE,
              aggregate="worst"),
        Check("contact duration", "s", "contact_time", ref["contact_time"], 0.002, src),
    ]


def bed_at_rest(sc):
    src = ("a settled bed is at rest; forcing the paper law's gamma_t = gamma_n at t_c/20 "
           "(3.5 gamma_t dt = 0.126, refused by the damping check) leaves this bed's median "
           "speed at 3.6e-4 m/s")
    return [Check("median particle speed at t = 1.5 s", "m/s", "median_speed", 0.0, 1e-5, src,
                  True)]


GLASS = []
LIMESTONE = ["material.youngs_modulus=2.0e10", "material.poisson_ratio=0.25",
             "material.density=2500.0"]
MAGNESIUM = ["material.youngs_modulus=4.0e10", "material.poisson_ratio=0.35",
             "material.density=1800.0"]
CAST_IRON = ["material.youngs_modulus=1.0e11", "material.poisson_ratio=0.25",
             "material.density=7000.0"]

CASES = [
    Case("chung_ooi_1_glass", "Chung & Ooi test 1: two glass spheres, 10 m/s each",
         "chung_ooi_1.toml", "trace", chung_ooi_1, GLASS),
    Case("chung_ooi_1_limestone", "Chung & Ooi test 1: two limestone spheres, 10 m/s each",
         "chung_ooi_1.toml", "trace", chung_ooi_1, LIMESTONE),
    Case("chung_ooi_2_aluminium", "Chung & Ooi test 2: aluminium-alloy sphere on a plane, 0.2 m/s",
         "chung_ooi_2.toml", "trace", chung_ooi_2),
    Case("chung_ooi_2_magnesium", "Chung & Ooi test 2: magnesium-alloy sphere on a plane, 0.2 m/s",
         "chung_ooi_2.toml", "trace", chung_ooi_2, MAGNESIUM),
]
for e in (0.01, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0):
    CASES.append(Case(f"chung_ooi_3_alumina_e{e:g}",
                      f"Chung & Ooi test 3: alumina sphere on a plane, 3.9 m/s, e = {e:g}",
                      "chung_ooi_3.toml", "run", restitution_wall, [f"material.restitution={e}"]))
for e in (0.1, 0.5, 0.9):
    CASES.append(Case(f"chung_ooi_3_cast_iron_e{e:g}",
                      f"Chung & Ooi test 3: cast-iron sphere on a plane, 3.9 m/s, e = {e:g}",
                      "chung_ooi_3.toml", "run", restitution_wall,
                      CAST_IRON + [f"material.restitution={e}"]))
CASES += [
    Case("hertz_slow_impact", "hertz_mindlin, e independent of speed: alumina at 0.39 m/s, "
         "e = 0.5, dt from the Rayleigh time", "chung_ooi_3.toml", "run", restitution_wall,
         ["material.restitution=0.5", "particles.file=slow_sphere_on_plane.csv",
          "simulation.duration=2e-4", "output.sample_interval=1e-5"]),
    Case("rolling_paper", "Sphere sliding then rolling on a plane, paper law", "rolling.toml",
         "run", rolling),
    Case("rolling_hertz_mindlin", "Sphere sliding then rolling on a plane, hertz_mindlin",
         "rolling.toml", "run", rolling, ["contact.model=hertz_mindlin"]),
    Case("rolling_hooke", "Sphere sliding then rolling on a plane, hooke", "rolling_hooke.toml",
         "run", rolling),
    Case("bed_paper", "120 spheres settle in a box, paper law", "bed.toml", "run", bed_at_rest),
    Case("bed_hertz_mindlin", "120 spheres settle in a box, hertz_mindlin", "bed.toml", "run",
         bed_at_rest, ["contact.model=hertz_mindlin"]),
    Case("bed_hooke", "120 spheres settle in a box, hooke (k_n = 2e4 N/m, gamma_n = 800 1/s)",
         "bed.toml", "run", bed_at_rest,
         ["contact.model=hooke", "contact.k_n=20000.0", "contact.gamma_n=800.0"]),
    Case("paper_head_on", "paper law, head-on pair of mean-sized spheres, e = 0.5",
         "paper_pair.toml", "run", paper_pair, phases=16),
    Case("paper_wall", "paper law, mean-sized sphere on a wall, e = 0.5", "paper_wall.toml", "run",
         paper_wall, phases=16),
    Case("paper_elastic_head_on", "paper law, elastic head-on collision (e = 1)",
         "paper_pair.toml", "run", paper_elastic, ["material.restitution=1.0"], phases=8),
    Case("paper_elastic_oblique", "paper law, elastic oblique collision (e = 1, mu = 0, "
         "impact parameter r)", "paper_pair.toml", "run", paper_elastic,
         ["material.restitution=1.0", "particles.file=pair_oblique.csv"], phases=8),
    Case("hooke_pair", "hooke (LAMMPS parameters), head-on pair r = 0.01 m", "hooke_pair.toml",
         "trace", lambda sc: hooke(sc, wall=False), phases=8),
    Case("hooke_small_wall", "hooke (LAMMPS parameters), r = 0.005 m sphere on a wall",
         "hooke_pair.toml", "trace", lambda sc: hooke(sc, wall=True),
         ["particles.file=small_sphere_on_wall.csv", 'domain.walls=["y-"]'], phases=8),
    Case("hertz_phases_e0.5", "hertz_mindlin, alumina on a plane at 3.9 m/s, e = 0.5",
         "chung_ooi_3.toml", "run", hertz_phases, ["material.restitution=0.5"], phases=16),
    Case("hertz_phases_e0.1", "hertz_mindlin, alumina on a plane at 3.9 m/s, e = 0.1",
         "chung_ooi_3.toml", "run", hertz_phases, ["material.restitution=0.1"], phases=16),
]
