// The structure interface as the rigid bodies implement it, and the
// coupler's use of it: save/restore, the stable time step and the
// sub-cycling it drives, rigid interface kinematics, loads to force and
// moment; and the fluid's step phases the coupler calls.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fsi/BodyParticles.hpp>
#include <fsi/Coupler.hpp>
#include <fsi/Error.hpp>
#include <fsi/RigidStructure.hpp>
#include <sph/Eos.hpp>
#include <sph/Error.hpp>

#include "TestUtil.hpp"

namespace {

using fsi::Dof;
using fsi::Vec3;

fsi::RigidBodyParams springBody(double m, double k, double c) {
  fsi::RigidBodyParams p;
  p.name = "spring";
  p.mass = m;
  p.inertia = fsi::boxInertia(m, {0.2, 0.2, 0.2});
  for (auto& d : p.dofs) d.mode = Dof::Mode::Fixed;
  p.dofs[1] = {Dof::Mode::Spring, k, c, {}};
  p.velocity = {0.0, 1.0, 0.0};
  return p;
}

/// The depth of p under a body's surface.
double depthIn(const fsi::BodySpec& b, const Vec3& p, int dim) {
  if (b.shape == fsi::BodySpec::Shape::Cylinder) {
    double r2 = 0.0;
    for (int d = 0; d < dim; ++d) r2 += (p[d] - b.centre[d]) * (p[d] - b.centre[d]);
    return b.radius - std::sqrt(r2);
  }
  double depth = 1e300;
  for (int d = 0; d < dim; ++d) depth = std::min({depth, p[d] - b.box.min[d], b.box.max[d] - p[d]});
  return depth;
}

TEST(BodyPoints, OuterLayerSitsHalfASpacingInsideAndTheSetIsSymmetric) {
  // A disc of R = 10 dp (the accelerated disc's) and R = 8 dp (the
  // submerged cylinder's), and a box: every site dp/2 to dp/2 + 3 dp under
  // the surface (1e-9 dp: round-off), the outer layer at dp/2 on the box's
  // faces, and the mirror image of every site through the centre a site
  // too (1e-9 dp), so a uniform pressure pushes the body nowhere.
  const double dp = 0.005;
  std::vector<fsi::BodySpec> bodies(3);
  bodies[0].shape = bodies[1].shape = fsi::BodySpec::Shape::Cylinder;
  bodies[0].centre = {0.5, 0.25, 0.0};
  bodies[0].radius = 0.05;
  bodies[1].centre = {0.2, 0.09, 0.0};
  bodies[1].radius = 0.04;
  bodies[2].box.min = {0.15, 0.06, 0.0};
  bodies[2].box.max = {0.25, 0.12, 0.0};
  for (const fsi::BodySpec& b : bodies) {
    const fsi::BodyPoints pts = fsi::bodyPoints<2>(b, dp);
    const Vec3 c =
        b.shape == fsi::BodySpec::Shape::Cylinder
            ? b.centre
            : Vec3{0.5 * (b.box.min[0] + b.box.max[0]), 0.5 * (b.box.min[1] + b.box.max[1]), 0.0};
    double shallowest = 1e300;
    for (const Vec3& p : pts.position) {
      const double depth = depthIn(b, p, 2);
      shallowest = std::min(shallowest, depth);
      EXPECT_GE(depth, 0.5 * dp - 1e-9 * dp);
      EXPECT_LT(depth, 3.5 * dp);
      const Vec3 m{2.0 * c[0] - p[0], 2.0 * c[1] - p[1], 0.0};
      const bool mirrored =
          std::any_of(pts.position.begin(), pts.position.end(), [&](const Vec3& q) {
            return std::abs(q[0] - m[0]) < 1e-9 * dp && std::abs(q[1] - m[1]) < 1e-9 * dp;
          });
      EXPECT_TRUE(mirrored) << "site (" << p[0] << ", " << p[1] << ") has no mirror image";
    }
    EXPECT_NEAR(shallowest, 0.5 * dp, b.shape == fsi::BodySpec::Shape::Box ? 1e-9 * dp : 0.5 * dp);
  }
  // The box keeps its three full layers: (20 x 12) - (14 x 6) sites.
  EXPECT_EQ(fsi::bodyPoints<2>(bodies[2], dp).position.size(), 20u * 12u - 14u * 6u);
}

TEST(BodyParticles, ASubmergedBodyStartsAtTheWallsHydrostaticDensity) {
  // A box body under 0.5 m of water in a tank, and one above it: every
  // structure particle starts at the density the walls' particles get at
  // its height (hydrostatic under the water's top, rho0 above it), so the
  // pressure inside the body matches the water's around it at t = 0. With
  // rho0 the submerged body's particles started at p = 0 against 2.4 kPa of
  // water, which collapsed onto them in the first steps.
  const double dp = 0.01;
  sph::CaseParams p = sphtest::params(2, dp);
  p.gravity = {0.0, -9.81, 0.0};
  sph::FluidBlock water;
  water.box.min = {0.0, 0.0, 0.0};
  water.box.max = {1.0, 0.5, 0.0};
  p.fluid_blocks.push_back(water);
  sph::WallSpec tank;
  tank.shape = sph::WallSpec::Shape::Tank;
  tank.box.min = {0.0, 0.0, 0.0};
  tank.box.max = {1.0, 0.8, 0.0};
  p.walls.push_back(tank);
  std::vector<fsi::BodySpec> bodies(2);
  bodies[0].name = "under";
  bodies[0].density = bodies[1].density = 500.0;
  bodies[0].box.min = {0.4, 0.2, 0.0};
  bodies[0].box.max = {0.6, 0.3, 0.0};
  bodies[1].name = "above";
  bodies[1].box.min = {0.4, 0.6, 0.0};
  bodies[1].box.max = {0.6, 0.7, 0.0};
  std::vector<std::unique_ptr<fsi::Structure>> structures;
  for (const auto& b : bodies) structures.push_back(fsi::makeRigidStructure<2>(b, p));
  const sph::Murnaghan eos = sph::makeEos(p.fluid);
  const sph::Particles<2> P = fsi::particlesWithBodies<2>(p, bodies, structures);
  std::size_t under = 0, above = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != static_cast<std::int32_t>(sph::Kind::Structure)) continue;
    const double y = P.x[1][i];
    const double expected = y < 0.5 ? eos.density(eos.rho0 * 9.81 * (0.5 - y)) : eos.rho0;
    // The same formula in the same order: equal to round-off.
    EXPECT_NEAR(P.rho[i], expected, 1e-12 * eos.rho0) << "structure particle at y = " << y;
    ++(y < 0.5 ? under : above);
  }
  EXPECT_GT(under, 0u);
  EXPECT_GT(above, 0u);
  // And the walls at one height have that density too: the tank's left
  // wall particles beside the submerged body.
  std::size_t walls = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != static_cast<std::int32_t>(sph::Kind::Wall) || P.x[0][i] > 0.0 ||
        P.x[1][i] < 0.2 || P.x[1][i] > 0.3)
      continue;
    EXPECT_NEAR(P.rho[i], eos.density(eos.rho0 * 9.81 * (0.5 - P.x[1][i])), 1e-12 * eos.rho0);
    ++walls;
  }
  EXPECT_GT(walls, 0u);
}

TEST(RigidStructure, SaveAndRestoreRepeatAStepBitForBit) {
  fsi::RigidBodyParams p = springBody(2.0, 50.0, 0.5);
  p.dofs[5] = {Dof::Mode::Free, 0.0, 0.0, {}};
  p.angular_velocity = {0.0, 0.0, 3.0};
  fsi::RigidStructure s(p, {{0.1, 0.0, 0.0}, {0.0, 0.1, 0.0}}, {{0.0, 0.0, 0.0}, {0, 0, 0}});
  fsi::InterfaceLoads L;
  L.point = {0, 1};
  L.position = {{0.1, 0.0, 0.0}, {0.0, 0.1, 0.0}};
  L.pressure = {{0.0, 2.0, 0.0}, {1.0, 0.0, 0.0}};
  L.viscous = {{0.0, 0.1, 0.0}, {0.0, 0.0, 0.0}};
  s.setLoads(L);
  s.advance(0.01);
  const fsi::Structure::State saved = s.saveState();
  fsi::InterfaceState a, b;
  s.advance(0.01);
  s.advance(0.02);
  s.interfaceState(a);
  const double t = s.time();
  s.restoreState(saved);
  EXPECT_EQ(s.time(), 0.01);
  s.advance(0.01);
  s.advance(0.02);
  s.interfaceState(b);
  EXPECT_EQ(s.time(), t);
  for (std::size_t k = 0; k < 2; ++k)
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(a.position[k][d], b.position[k][d]);
      EXPECT_EQ(a.velocity[k][d], b.velocity[k][d]);
    }
  // The load is part of the state: a different load after the save is undone.
  s.restoreState(saved);
  L.pressure[0][1] = -50.0;
  s.setLoads(L);
  s.restoreState(saved);
  s.advance(0.01);
  s.advance(0.02);
  s.interfaceState(b);
  EXPECT_EQ(a.position[0][1], b.position[0][1]);
  EXPECT_THROW(s.restoreState({1.0, 2.0}), fsi::Error);
}

TEST(RigidStructure, InterfacePointsMoveRigidly) {
  fsi::RigidBodyParams p;
  p.name = "turning";
  p.mass = 1.0;
  p.inertia = fsi::boxInertia(1.0, {0.2, 0.2, 0.2});
  p.position = {1.0, 2.0, 0.0};
  p.velocity = {0.5, 0.0, 0.0};
  p.angular_velocity = {0.0, 0.0, 2.0};
  const std::vector<Vec3> pts{{1.1, 2.0, 0.0}, {1.0, 2.3, 0.0}};
  fsi::RigidStructure s(p, pts, {{0.1, 0.0, 0.0}, {0.0, 0.2, 0.0}});
  for (int k = 0; k < 50; ++k) s.advance(0.01);  // free, torque free: 1 rad, 0.25 m
  fsi::InterfaceState st;
  s.interfaceState(st);
  const Vec3 c = s.loadReference();
  EXPECT_NEAR(c[0], 1.25, 1e-12);  // uniform motion: round-off only
  for (std::size_t k = 0; k < 2; ++k) {
    const double rx = st.position[k][0] - c[0], ry = st.position[k][1] - c[1];
    const double r0 = std::hypot(pts[k][0] - 1.0, pts[k][1] - 2.0);
    EXPECT_NEAR(std::hypot(rx, ry), r0, 1e-12);  // rotation keeps lengths
    // Its angle grew by omega t = 1 rad (RK4 on a quaternion: ~1e-9).
    const double a0 = std::atan2(pts[k][1] - 2.0, pts[k][0] - 1.0);
    EXPECT_NEAR(std::remainder(std::atan2(ry, rx) - a0 - 1.0, 2 * M_PI), 0.0, 1e-8);
    // v = V + omega x r.
    EXPECT_NEAR(st.velocity[k][0], 0.5 - 2.0 * ry, 1e-9);
    EXPECT_NEAR(st.velocity[k][1], 2.0 * rx, 1e-9);
    // The ghost offset turns with the body, length kept.
    EXPECT_NEAR(std::hypot(st.ghost[k][0], st.ghost[k][1]), k == 0 ? 0.1 : 0.2, 1e-12);
    EXPECT_NEAR(rx * st.ghost[k][1] - ry * st.ghost[k][0], 0.0, 1e-12);  // still radial
  }
}

TEST(RigidStructure, LoadsActAsTheirForceAndMoment) {
  fsi::RigidBodyParams p;
  p.name = "pushed";
  p.mass = 2.0;
  p.inertia = fsi::boxInertia(2.0, {0.2, 0.2, 0.2});  // I = m (a^2 + b^2) / 12 = 0.01333
  fsi::RigidStructure s(p, {{0.1, 0.0, 0.0}, {-0.1, 0.0, 0.0}}, {{0, 0, 0}, {0, 0, 0}});
  fsi::InterfaceLoads L;
  L.point = {1, 0};  // the fluid's order, not the points'
  L.position = {{-0.1, 0.0, 0.0}, {0.1, 0.0, 0.0}};
  L.pressure = {{0.0, -1.0, 0.0}, {0.0, 2.0, 0.0}};  // net 1 N up, moment 0.3 N m about z
  L.viscous = {{0.0, 0.0, 0.0}, {0.0, 0.5, 0.0}};    // +0.5 N, +0.05 N m
  s.setLoads(L);
  s.advance(0.1);
  const fsi::RigidBody& b = s.body();
  // Constant load: RK4 exact for a linear velocity (round-off).
  EXPECT_NEAR(b.velocity()[1], 1.5 / 2.0 * 0.1, 1e-14);
  const double I = 2.0 * (0.04 + 0.04) / 12.0;
  EXPECT_NEAR(b.angularVelocity()[2], 0.35 / I * 0.1, 1e-12);
}

TEST(RigidBody, StableDtBoundsTheSpring) {
  const double m = 2.0, k = 800.0;  // omega = 20 rad/s
  fsi::RigidBody free(springBody(m, 0.0, 0.0));
  EXPECT_TRUE(std::isinf(free.stableDt()));
  auto p = springBody(m, k, 0.0);
  p.substeps = 3;
  const double limit = fsi::RigidBody(p).stableDt();
  EXPECT_NEAR(limit, 3 * 2.5 / 20.0, 1e-15);
  // The bound is real: one RK4 step per advance at the limit keeps the
  // undamped oscillator's amplitude (RK4 damps at |lambda dt| = 2.5), 30 %
  // beyond RK4's imaginary-axis limit of 2.83 it grows.
  auto amplitude = [&](double dt) {
    auto q = springBody(m, k, 0.0);
    fsi::RigidBody b(q);
    double worst = 0.0;
    for (int n = 0; n < 200; ++n) {
      b.advance(dt);
      worst = std::max(worst, std::abs(b.position()[1]) * 20.0 + std::abs(b.velocity()[1]));
    }
    return worst;  // in units of the initial velocity 1 m/s
  };
  const double at = limit / 3.0;
  EXPECT_LT(amplitude(at), 2.0);
  EXPECT_GT(amplitude(1.3 * 2.83 / 20.0), 100.0);
  // Overdamped: the larger root c/2m + sqrt((c/2m)^2 - w^2) sets it.
  const double c = 200.0;  // c/2m = 50, w = 20: root 50 + 45.83
  EXPECT_NEAR(fsi::RigidBody(springBody(m, k, c)).stableDt(),
              2.5 / (50.0 + std::sqrt(2500.0 - 400.0)), 1e-15);
}

/// A 2D box of fluid with one box body: the case the coupler tests below use.
sph::CaseParams smallCase() {
  auto p = sphtest::params(2, 0.05);
  sph::FluidBlock fb;
  fb.box.max = {0.6, 0.6, 0.0};
  p.fluid_blocks = {fb};
  p.gravity = std::array<double, 3>{0.0, -9.81, 0.0};
  return p;
}
fsi::BodySpec smallBody(double stiffness) {
  fsi::BodySpec b;
  b.box.min = {0.2, 0.2, 0.0};
  b.box.max = {0.35, 0.35, 0.0};
  b.density = 800.0;
  b.layers = 2;
  b.dofs[0].mode = Dof::Mode::Fixed;
  b.dofs[5].mode = Dof::Mode::Fixed;
  b.dofs[1] = {Dof::Mode::Spring, stiffness, 0.0, {}};
  return b;
}

TEST(CouplerStep, SubcyclesAStiffStructure) {
  const auto p = smallCase();
  // Soft spring: one advance per fluid step.
  fsi::Coupler<2> soft(p, {smallBody(10.0)});
  soft.step();
  EXPECT_EQ(soft.subcycles(0), 1);
  // Mass 800 x 0.15^2 = 18 kg/m; k = 1e10 N/m: omega = 23570 rad/s, stable
  // dt 0.11 ms against the fluid's ~0.6 ms (c0 = 20 m/s, h = 0.065 m).
  fsi::Coupler<2> stiff(p, {smallBody(1e10)});
  const double limit = stiff.structure(0).stableDt();
  ASSERT_LT(limit, 0.5 * stiff.fluid().nextDt());
  const double y0 = stiff.body(0).position()[1];
  double worst = 0.0;
  for (int k = 0; k < 30; ++k) {
    const double dt = stiff.fluid().nextDt();
    stiff.step();
    EXPECT_EQ(stiff.subcycles(0), static_cast<int>(std::ceil(dt / limit)));
    worst = std::max(worst, std::abs(stiff.body(0).position()[1] - y0));
  }
  // The static deflection under the body's net weight (~ 18 kg/m x 9.81 / 1e10)
  // is 0.02 um; one RK4 step of the fluid's dt (|lambda dt| ~ 7) would grow
  // the spring's motion by orders of magnitude each step.
  EXPECT_LT(worst, 1e-6);
}

TEST(SimulationPhases, StepIsItsPhasesAndTheOrderIsEnforced) {
  auto p = smallCase();
  sph::Simulation<2> a(p), b(p);
  for (int k = 0; k < 5; ++k) {
    a.step();
    const double dt = b.beginStep();
    EXPECT_THROW(b.beginStep(), sph::Error);
    EXPECT_THROW(b.endStep(), sph::Error);
    b.drift();
    EXPECT_THROW(b.drift(), sph::Error);
    b.placeStructure([](sph::Particles<2>&) {});
    b.endStep();
    EXPECT_EQ(a.time(), b.time());
    EXPECT_GT(dt, 0.0);
  }
  EXPECT_THROW(b.placeStructure([](sph::Particles<2>&) {}), sph::Error);
  EXPECT_THROW(b.drift(), sph::Error);
  const auto &A = a.particles(), &B = b.particles();
  ASSERT_EQ(A.size(), B.size());
  for (std::size_t i = 0; i < A.size(); ++i) {
    EXPECT_EQ(A.rho[i], B.rho[i]);
    for (int d = 0; d < 2; ++d) EXPECT_EQ(A.x[d][i], B.x[d][i]);
  }
}

TEST(SimulationStops, StepsLandOnStopsAndOnTheEndTime) {
  auto p = smallCase();
  p.numerics.end_time = 0.02;
  sph::Simulation<2> sim(p);
  int landed = 0;
  for (int k = 1; k <= 3; ++k) {
    const double stop = 0.0055 * k;  // not a multiple of any dt
    sim.setStop(stop);
    while (sim.time() < stop) {
      const double limit = sim.dtLimits().dt(), dt = sim.nextDt();
      // Never longer than the limit, never shorter than half of it.
      EXPECT_LE(dt, limit);
      EXPECT_GE(dt, 0.5 * limit);
      sim.step();
    }
    EXPECT_EQ(sim.time(), stop);  // exactly, not the first step past it
    landed += sim.time() == stop;
  }
  EXPECT_EQ(landed, 3);
  while (sim.time() < p.numerics.end_time) sim.step();
  EXPECT_EQ(sim.time(), p.numerics.end_time);
}

}  // namespace
