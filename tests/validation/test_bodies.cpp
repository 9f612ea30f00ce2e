// Rigid bodies in water, the shipped cases through the driver: the
// hydrostatic force on a fixed submerged box and disc (their loads/<body>.csv
// after the start's pressure waves, t >= 0.5 s), and a floating box settling
// at Archimedes' draft (its loads/<body>_motion.csv and the still-water
// level far from it, probes.csv, over the last second).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "support/Validation.hpp"

namespace {

/// The loads rows (interval means) from `from` on, averaged.
struct MeanLoads {
  double fx = 0, fy = 0, mz = 0;
};
MeanLoads meanLoads(const sphtest::ShippedRun& r, double from) {
  const sphtest::Table t =
      sphtest::readCsv((r.dir / "loads" / (r.c.bodies.at(0).name + ".csv")).string());
  const auto time = sphtest::column(t, "t"), fx = sphtest::column(t, "Fx"),
             fy = sphtest::column(t, "Fy"), mz = sphtest::column(t, "Mz");
  MeanLoads m;
  double n = 0;
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (time[i] < from) continue;
    m.fx += fx[i], m.fy += fy[i], m.mz += mz[i], n += 1;
  }
  m.fx /= n, m.fy /= n, m.mz /= n;
  return m;
}

TEST(Bodies, FixedSubmergedBoxFeelsBuoyancy) {
  const sphtest::ShippedRun r = sphtest::runShipped("submerged_box2d");
  ASSERT_TRUE(r.complete);
  const auto& box = r.c.bodies.at(0).box;
  const double area = (box.max[0] - box.min[0]) * (box.max[1] - box.min[1]);
  const double buoyancy = r.c.fluid.fluid.rho0 * 9.81 * area;
  const MeanLoads m = meanLoads(r, 0.5);  // pressure waves of the start settle first
  // 3 %: the body surface is resolved to dp/2 (0.25 cm on a 10 x 6 cm box)
  // and the force still carries acoustic oscillations.
  sphtest::check(r, sphtest::relative("vertical force", m.fy, buoyancy, 0.03, "rho g A"));
  // Symmetric: no net side force (1 % of the buoyancy).
  sphtest::check(r,
                 sphtest::atMost("side force, of the buoyancy", std::abs(m.fx) / buoyancy, 0.01));
  // Fixed stays fixed, exactly.
  const sphtest::Table motion =
      sphtest::readCsv((r.dir / "loads" / (r.c.bodies.at(0).name + "_motion.csv")).string());
  for (double y : sphtest::column(motion, "y")) ASSERT_EQ(y, 0.5 * (box.min[1] + box.max[1]));
}

TEST(Bodies, FixedSubmergedCylinderFeelsBuoyancy) {
  // A disc (2D cylinder) of radius 8 dp: off the lattice, its hole in the
  // fluid is whatever lattice sites lie inside it. The fluid pushes on that
  // hole, so its area (the fluid particles the body displaces, times dp^2)
  // is the reference; it differs from pi r^2 by the lattice's count of a
  // circle (+3.5 % here), which the test reports.
  const sphtest::ShippedRun r = sphtest::runShipped("submerged_cylinder2d");
  ASSERT_TRUE(r.complete);
  const auto& spec = r.c.bodies.at(0);
  ASSERT_EQ(spec.shape, fsi::BodySpec::Shape::Cylinder);
  const sph::Simulation<2> free(r.c.fluid);  // the same water without the body, counted
  const double dp = r.c.fluid.numerics.spacing, rho0 = r.c.fluid.fluid.rho0;
  const sphtest::Table diag = sphtest::readCsv((r.dir / "diagnostics.csv").string());
  const double withBody = sphtest::column(diag, "fluid_mass").front() / (rho0 * dp * dp);
  const double displaced =
      static_cast<double>(free.diagnostics().fluid_particles) - std::round(withBody);
  const double area = displaced * dp * dp;
  const double exact = std::numbers::pi * spec.radius * spec.radius;
  const double buoyancy = rho0 * 9.81 * area;
  const MeanLoads m = meanLoads(r, 0.5);
  std::printf("submerged cylinder: displaced lattice area %+.1f %% over pi r^2\n",
              100.0 * (area / exact - 1.0));
  sphtest::check(r, sphtest::relative("vertical force", m.fy, buoyancy, 0.03,
                                      "rho g A (the displaced lattice area)"));
  sphtest::check(r,
                 sphtest::atMost("side force, of the buoyancy", std::abs(m.fx) / buoyancy, 0.01));
  // A pressure field acts along the normals of a circle, through its centre,
  // so the moment about it is the discretisation's: the pair forces act
  // along x_ij, not the normal, and on the lattice's count of a circle
  // their lever arms do not cancel. It grows with density diffusion, which
  // acts between fluid particles only, so one-sidedly next to the disc
  // (0.04 % of F r without it, 0.5 % with the recommended delta = 0.1,
  // when the disc's particle set was lopsided; 0.0 % since it is
  // symmetric).
  // Held to 1 % of F r.
  sphtest::check(r, sphtest::atMost("moment about the centre, of F r",
                                    std::abs(m.mz) / (buoyancy * spec.radius), 0.01));
}

TEST(Bodies, AcceleratedDiscFeelsThePotentialFlowAddedMass) {
  // CI: R = 10 dp (the case: 20 dp). data/validation/accelerated_disc2d.
  const sphtest::ShippedRun r = sphtest::runShipped("accelerated_disc2d", {0.005});
  ASSERT_TRUE(r.complete);
  const auto& spec = r.c.bodies.at(0);
  ASSERT_EQ(spec.shape, fsi::BodySpec::Shape::Cylinder);
  const fsi::MotionLaw& law = spec.dofs[0].law;
  const sphtest::Table t = sphtest::readCsv((r.dir / "loads" / (spec.name + ".csv")).string());
  const auto time = sphtest::column(t, "t"), fx = sphtest::column(t, "Fx");
  // Each row is the interval mean of the force since the previous one: the
  // law's mean acceleration over the same interval is its velocity change.
  double sfa = 0.0, saa = 0.0;
  for (std::size_t i = 1; i < time.size(); ++i) {
    if (time[i - 1] < 0.05) continue;
    const double a = (law.rate(time[i]) - law.rate(time[i - 1])) / (time[i] - time[i - 1]);
    sfa += fx[i] * a;
    saa += a * a;
  }
  ASSERT_GT(saa, 0.0);
  const double added = -sfa / saa;
  const double exact = r.c.fluid.fluid.rho0 * std::numbers::pi * spec.radius * spec.radius;
  sphtest::check(r, sphtest::relative("added mass, fitted over 0.05-0.2 s", added, exact, 0.05,
                                      "rho pi R^2 (potential flow)"));
}

TEST(Bodies, FloatingBoxSettlesAtArchimedesDraft) {
  const sphtest::ShippedRun r = sphtest::runShipped("floating_box2d");
  ASSERT_TRUE(r.complete);
  const auto& spec = r.c.bodies.at(0);
  const double height = spec.box.max[1] - spec.box.min[1];
  const double y0 = 0.5 * (spec.box.min[1] + spec.box.max[1]);
  const double x0 = 0.5 * (spec.box.min[0] + spec.box.max[0]);
  const double draftExact = spec.density / r.c.fluid.fluid.rho0 * height;
  const double dp = r.c.fluid.numerics.spacing, tEnd = r.c.fluid.numerics.end_time;
  const sphtest::Table motion =
      sphtest::readCsv((r.dir / "loads" / (spec.name + "_motion.csv")).string());
  const sphtest::Table probes = sphtest::readCsv((r.dir / "probes.csv").string());
  const auto t = sphtest::column(motion, "t"), x = sphtest::column(motion, "x"),
             y = sphtest::column(motion, "y"), qw = sphtest::column(motion, "qw"),
             qz = sphtest::column(motion, "qz");
  const auto surface = sphtest::column(probes, "surface_far");
  ASSERT_EQ(surface.size(), t.size());  // one row of each per sample
  double draft = 0, n = 0, ymin = INFINITY, ymax = -INFINITY, early = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 1.0) early = std::max(early, std::abs(y[i] - y0));
    if (t[i] < tEnd - 1.0) continue;
    draft += surface[i] - (y[i] - 0.5 * height);
    n += 1;
    ymin = std::min(ymin, y[i]);
    ymax = std::max(ymax, y[i]);
  }
  draft /= n;
  const double angle = 2.0 * std::atan2(qz.back(), qw.back());
  // 2 % of Archimedes' draft.
  sphtest::check(
      r, sphtest::relative("draft over the last second", draft, draftExact, 0.02, "Archimedes'"));
  // The heave has decayed, the box neither drifts nor tilts.
  sphtest::check(r, sphtest::atMost("heave amplitude over the last second, of the first's",
                                    0.5 * (ymax - ymin) / early, 0.2));
  sphtest::check(r, sphtest::absolute("horizontal drift", x.back() - x0, 0.0, dp, "m"));
  sphtest::check(r, sphtest::absolute("tilt", angle, 0.0, 0.05, "rad"));
}

}  // namespace
