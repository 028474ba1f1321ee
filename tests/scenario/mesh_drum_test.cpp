// A rotating drum made of a triangle mesh (docs/validation.md, "Mesh
// bodies"): one sphere on its wall is carried without slip and rolls as the
// rolling-without-slipping equation says; a small bed's centre of mass
// shifts to the rising side and no sphere ever leaves the drum.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "../unit/engine/engine_fixture.hpp"
#include "../unit/geometry/mesh_fixtures.hpp"
#include "demix/engine/simulation.hpp"

namespace demix {
namespace {

constexpr double kCx = 0.15, kCy = 0.15;  // the drum's axis: x = y = 0.15 m, along z
constexpr double kR = 0.1;                // m, the vertices' radius
constexpr int kFacets = 3600;             // 0.1 degree facets: the wall as a curve
constexpr double kLength = 0.05;          // m, along z
constexpr double kG = 9.81;

/// The tube of `facets` facets as a body rotating about its axis at `omega`
/// (rad/s), reached after `spin_up` (s) of uniform acceleration; planes
/// close its ends.
WallSet drum(double omega, double spin_up, int facets = kFacets, const MeshOptions& options = {}) {
  Body b;
  b.name = "drum";
  auto shape = std::make_shared<BodyMesh>();
  shape->mesh = test::tube(kCx, kCy, kR, 0.0, kLength, facets).mesh(options);
  b.shape = std::move(shape);
  b.motion.type = Motion::Type::kRotate;
  b.motion.axis = {0, 0, 1};
  b.motion.center = {kCx, kCy, 0};
  b.motion.angular_velocity = omega;
  b.motion.spin_up = spin_up;
  const std::vector<Plane> ends = {{{0, 0, 0}, {0, 0, 1}}, {{0, 0, kLength}, {0, 0, -1}}};
  return WallSet(ends, {b});
}

SimulationConfig config(double mu) {
  contact::PaperLaw law = test::paper_law();
  law.params.mu = mu;
  return test::busy_config(IntegratorKind::kGear6, law);
}

/// Angle of x from the drum's lowest point, positive towards +x (where the
/// wall at the bottom moves for omega > 0), rad.
double angle_from_bottom(const Vec3& x) {
  return std::atan2(x.x - kCx, -(x.y - kCy));
}

/// phi'' of a sphere rolling without slip inside a drum of contact radius Rc
/// at angular acceleration alpha, its centre at rho from the axis:
/// (7/5) rho phi'' = (2/5) alpha Rc - g sin phi.
struct RollingSphere {
  double rho, Rc, alpha;
  double accel(double phi) const { return (0.4 * alpha * Rc - kG * std::sin(phi)) / (1.4 * rho); }
  /// phi(t) from rest at 0, by RK4 with steps of h (s).
  double phi_at(double t, double h = 1e-5) const {
    double phi = 0, w = 0;
    for (double s = 0; s < t - 0.5 * h; s += h) {
      const double k1 = w, l1 = accel(phi);
      const double k2 = w + 0.5 * h * l1, l2 = accel(phi + 0.5 * h * k1);
      const double k3 = w + 0.5 * h * l2, l3 = accel(phi + 0.5 * h * k2);
      const double k4 = w + h * l3, l4 = accel(phi + h * k3);
      phi += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      w += h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
    }
    return phi;
  }
};

/// What carrying one sphere up the wall gave.
struct Carried {
  double phi_eq = 0, phi_max = 0, t_max = 0, turn = 0, half_period = 0;  // rad, s
  double worst_phi = 0;               ///< largest |phi - model| at the samples, rad
  double friction = 0;                ///< largest friction / normal force
  double slipped = 0, travelled = 0;  ///< m: the contact point against the wall's, and the wall
};

// A sphere at rest at the bottom of the drum, mu = 0.8, the drum accelerating
// uniformly at alpha = 20 rad/s^2 for 0.75 s (one period of the sphere's
// rolling oscillation). It is carried with the wall: its contact point moves
// with the wall's material point (no slip), so it rolls up the rising side,
// overshoots its angle of rest phi_eq = asin(2 alpha Rc / (5 g)) (where it
// would rest, turning, in a drum accelerating forever) to about 2 phi_eq,
// and comes back, as the rolling-without-slipping equation says. A single
// sphere rolls: it is not carried up to the sliding angle atan(mu) like a
// block.
Carried carry_one_sphere(const MeshOptions& options = {}) {
  constexpr double r = 0.01, alpha = 20.0, spin_up = 0.75, mu = 0.8;
  const double face = kR * std::cos(std::numbers::pi / kFacets);  // the bottom facet's distance
  Particles p;
  p.add(1, r, 700.0, {kCx, kCy - face + 0.999 * r, 0.5 * kLength}, {}, {});
  Simulation sim(std::move(p), drum(alpha * spin_up, spin_up, kFacets, options), config(mu));
  sim.freeze_bodies(true);  // settle on the wall at rest
  for (int k = 0; k < 5000; ++k)
    sim.step();
  sim.reset_clock(0.0);
  sim.freeze_bodies(false);
  const double rho = kCy - sim.particles().x[0].y;  // the centre's distance from the axis
  const double m = sim.particles().mass[0], dt = sim.config().dt;
  const RollingSphere model{rho, face, alpha};
  Carried c;
  const int steps = int(std::lround(spin_up / dt));
  for (int k = 1; k <= steps; ++k) {
    sim.step();
    const Particles& s = sim.particles();
    const Vec3 x = s.x[0];
    const double t = sim.time(), phi = angle_from_bottom(x);
    // The contact point, on the wall below the centre; the velocities there
    // of the sphere and of the wall, tangential to the wall.
    const Vec3 out = Vec3{std::sin(phi), -std::cos(phi), 0};
    const Vec3 contact = x + out * r;
    const Vec3 wall = cross(Vec3{0, 0, alpha * t}, contact - Vec3{kCx, kCy, 0});
    const Vec3 rel = s.v[0] + cross(s.w[0], out * r) - wall;
    c.slipped += norm(rel - out * dot(rel, out)) * dt;
    c.travelled += norm(wall) * dt;
    // The wall's push (the force less gravity): normal and friction.
    const Vec3 push = s.force[0] - sim.config().gravity * m;
    const double normal = -dot(push, out);
    c.friction = std::max(c.friction, norm(push + out * normal) / normal);
    if (phi > c.phi_max) c.phi_max = phi, c.t_max = t;
    if (k % 2500 == 0) c.worst_phi = std::max(c.worst_phi, std::abs(phi - model.phi_at(t)));
  }
  // The model's turning point, a phi = g (1 - cos phi) with a = (2/5) alpha Rc.
  c.phi_eq = std::asin(0.4 * alpha * face / kG);
  const double a = 0.4 * alpha * face;
  c.turn = 2.0 * c.phi_eq;
  for (int it = 0; it < 50; ++it)
    c.turn -= (a * c.turn - kG * (1 - std::cos(c.turn))) / (a - kG * std::sin(c.turn));
  c.half_period = std::numbers::pi * std::sqrt(1.4 * rho / (kG * std::cos(c.phi_eq)));
  std::printf(
      "smooth angle %.3g rad: phi_eq %.6f rad; turning point %.6f rad at %.4f s (model %.6f "
      "rad, half a small oscillation %.4f s); worst |phi - model| %.3g rad; friction / normal "
      "force at most %.4f; slip %.3g m over the wall's %.3g m\n",
      options.smooth_angle, c.phi_eq, c.phi_max, c.t_max, c.turn, c.half_period, c.worst_phi,
      c.friction, c.slipped, c.travelled);
  return c;
}

// Measured (docs/validation.md, "Mesh bodies"): friction at most 0.11 of the
// normal force (mu = 0.8), the contact point's slip 0.016 % of the wall's
// travel, phi within 0.09 % of its amplitude of the model's, the turning
// point within 0.07 % of the model's. The bounds are 5 to 7 times those: the
// same test with every facet pushing on its own and the spring lost at each
// crease (smooth_angle = 0) slips 0.34 % and strays 0.8 %, and fails them.
TEST(MeshDrum, SphereOnTheWallIsCarriedWithoutSlipToItsAngleOfRest) {
  constexpr double mu = 0.8;
  const Carried c = carry_one_sphere();
  EXPECT_LT(c.friction, 0.25 * mu);                // far from sliding
  EXPECT_LT(c.slipped, 0.001 * c.travelled);       // carried: 0.1 % of the wall's travel at most
  EXPECT_LT(c.worst_phi, 0.005 * c.turn);          // rolling without slipping, as the model
  EXPECT_NEAR(c.phi_max, c.turn, 0.005 * c.turn);  // the turning point
  EXPECT_NEAR(c.t_max, c.half_period, 0.01 * c.half_period);
}

// The wall's 3600 facets are one smooth surface (docs/meshes.md, "A faceted
// curved wall"): across each crease the sphere is pushed once and keeps its
// spring. Without that rule (smooth_angle = 0) each crease pushes twice for
// a while and the new facet's contact starts a new spring: the contact
// point creeps, carried by the tangential damping alone.
TEST(MeshDrum, SpringCrossesTheFacetsOfACurvedWall) {
  MeshOptions faceted;
  faceted.smooth_angle = 0.0;
  const Carried smooth = carry_one_sphere(), creeping = carry_one_sphere(faceted);
  EXPECT_GT(creeping.slipped, 0.002 * creeping.travelled);  // measured 0.34 %
  EXPECT_LT(smooth.slipped, 0.1 * creeping.slipped);        // measured 1/20
}

/// Spheres of radii 5 and 6 mm on a lattice in the lower part of the drum
/// (below 4 cm under the axis): 176 of them, a fifth of the drum.
Particles bed() {
  Particles p;
  const double a = 0.0125, gap = 0.0061, face = kR * std::cos(std::numbers::pi / kFacets);
  std::int64_t id = 0;
  for (double z = gap; z < kLength - gap; z += a)
    for (double y = kCy - face + gap; y < kCy - 0.04; y += a)
      for (double x = kCx - face; x < kCx + face; x += a) {
        if (std::hypot(x - kCx, y - kCy) > face - gap) continue;
        ++id;
        p.add(id, id % 2 ? 0.005 : 0.006, 700.0, {x, y, z}, {}, {});
      }
  return p;
}

struct Bed {
  double angle;  ///< of the centre of mass from the bottom, towards +x, rad
  double worst;  ///< the largest (distance from the axis + r) of a sphere, m
  double ends;   ///< the deepest a sphere reaches into an end plane, m
};

Bed measure(const Particles& p) {
  Vec3 com;
  double m = 0, worst = 0, ends = -1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    com += p.x[i] * p.mass[i];
    m += p.mass[i];
    worst = std::max(worst, std::hypot(p.x[i].x - kCx, p.x[i].y - kCy) + p.radius[i]);
    ends = std::max({ends, p.radius[i] - p.x[i].z, p.x[i].z + p.radius[i] - kLength});
  }
  return {angle_from_bottom(com * (1.0 / m)), worst, ends};
}

// A small bed (a fifth of the drum) settled at rest, then the drum turning at
// 3 rad/s (spun up over 0.1 s) for 0.6 s: the bed is carried up the rising side
// (+x, where the wall at the bottom goes) until its surface avalanches, its
// centre of mass turned by about the bed's angle of repose; no sphere ever
// leaves the drum (no centre beyond the wall, checked every 1 ms).
TEST(MeshDrum, BedShiftsToTheRisingSideAndNoSphereLeaves) {
  Particles p = bed();
  ASSERT_EQ(p.size(), 176u);
  Simulation sim(std::move(p), drum(3.0, 0.1), config(0.5));
  sim.freeze_bodies(true);
  double worst = 0, ends = -1;
  for (int k = 0; k < 12500; ++k) {  // 0.25 s of settling
    sim.step();
    if (k % 50 != 0) continue;
    const Bed b = measure(sim.particles());
    worst = std::max(worst, b.worst), ends = std::max(ends, b.ends);
  }
  const double at_rest = measure(sim.particles()).angle;
  sim.reset_clock(0.0);
  sim.freeze_bodies(false);
  double turned = 0;
  for (int k = 1; k <= 30000; ++k) {  // 0.6 s
    sim.step();
    if (k % 50 != 0) continue;
    const Bed b = measure(sim.particles());
    worst = std::max(worst, b.worst), ends = std::max(ends, b.ends);
    if (k > 20000) turned += b.angle / 200.0;  // the mean over the last 0.2 s
  }
  std::printf(
      "%zu spheres: centre of mass at %.4f rad at rest, %.4f rad turning; "
      "outermost sphere surface at %.5f m (wall at %.5f m), %.3g m into an end\n",
      sim.particles().size(), at_rest, turned, worst, kR * std::cos(std::numbers::pi / kFacets),
      ends);
  EXPECT_LT(std::abs(at_rest), 0.02);
  EXPECT_GT(turned, 0.2);  // > 11 degrees towards the rising side
  EXPECT_LT(turned, 0.7);  // < 40 degrees: carried, not centrifuged
  // No centre beyond the wall: a sphere's surface at most half a radius in it.
  EXPECT_LT(worst, kR + 0.5 * 0.005);
  EXPECT_LT(ends, 0.5 * 0.005);
}

}  // namespace
}  // namespace demix
