// Rigid bodies in water: the hydrostatic force on a fixed submerged box and
// cylinder, and a floating box settling at Archimedes' draft.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fsi/Coupler.hpp>
#include <numbers>

#include "support/CaseRun.hpp"

namespace {

fsi::Case shippedFullCase(const std::string& name) {
  auto c = fsi::loadFullCase(sphtest::sourcePath("data/cases/" + name + ".toml"));
  sphtest::applySetup(c.fluid);
  sph::validate(c.fluid);
  return c;
}

TEST(Bodies, FixedSubmergedBoxFeelsBuoyancy) {
  const auto c = shippedFullCase("submerged_box2d");
  fsi::Coupler<2> coupler(c.fluid, c.bodies);
  const auto& box = c.bodies.at(0).box;
  const double area = (box.max[0] - box.min[0]) * (box.max[1] - box.min[1]);
  const double buoyancy = c.fluid.fluid.rho0 * 9.81 * area;
  double fx = 0, fy = 0, n = 0;
  while (coupler.time() < c.fluid.numerics.end_time) {
    coupler.step();
    if (coupler.time() < 0.5) continue;  // pressure waves of the start settle first
    fx += coupler.loads(0).force[0];
    fy += coupler.loads(0).force[1];
    n += 1;
  }
  fx /= n, fy /= n;
  std::printf("submerged box: Fy = %.3f N/m (rho g A = %.3f), Fx = %.4f N/m\n", fy, buoyancy, fx);
  // 3 %: the bound; the body surface is resolved to dp/2 (0.25 cm on
  // a 10 x 6 cm box) and the force still carries acoustic oscillations.
  EXPECT_NEAR(fy, buoyancy, 0.03 * buoyancy);
  EXPECT_LT(std::abs(fx), 0.01 * buoyancy);        // symmetric: no net side force
  EXPECT_EQ(coupler.body(0).position()[1], 0.09);  // fixed stays fixed, exactly
}

TEST(Bodies, FixedSubmergedCylinderFeelsBuoyancy) {
  // A disc (2D cylinder) of radius 8 dp: off the lattice, its hole in the
  // fluid is whatever lattice sites lie inside it. The fluid pushes on that
  // hole, so its area (the fluid particles the body displaces, times dp^2)
  // is the reference; it differs from pi r^2 by the lattice's count of a
  // circle (+3.5 % here), which the test reports.
  const auto c = shippedFullCase("submerged_cylinder2d");
  const auto& spec = c.bodies.at(0);
  ASSERT_EQ(spec.shape, fsi::BodySpec::Shape::Cylinder);
  fsi::Coupler<2> coupler(c.fluid, c.bodies);
  const sph::Simulation<2> free(c.fluid);  // the same water without the body
  const double dp = c.fluid.numerics.spacing;
  const double displaced = static_cast<double>(free.diagnostics().fluid_particles -
                                               coupler.fluid().diagnostics().fluid_particles);
  const double area = displaced * dp * dp;
  const double exact = std::numbers::pi * spec.radius * spec.radius;
  const double buoyancy = c.fluid.fluid.rho0 * 9.81 * area;
  double fx = 0, fy = 0, mz = 0, n = 0;
  while (coupler.time() < c.fluid.numerics.end_time) {
    coupler.step();
    if (coupler.time() < 0.5) continue;  // pressure waves of the start settle first
    fx += coupler.loads(0).force[0];
    fy += coupler.loads(0).force[1];
    mz += coupler.loads(0).moment[2];
    n += 1;
  }
  fx /= n, fy /= n, mz /= n;
  std::printf(
      "submerged cylinder: Fy = %.3f N/m; rho g A = %.3f for the displaced lattice area "
      "(%+.1f %% over pi r^2, rho g pi r^2 = %.3f); Fx = %.4f N/m, Mz = %.5f N\n",
      fy, buoyancy, 100.0 * (area / exact - 1.0), c.fluid.fluid.rho0 * 9.81 * exact, fx, mz);
  // 3 %: the bound, as for the box.
  EXPECT_NEAR(fy, buoyancy, 0.03 * buoyancy);
  EXPECT_LT(std::abs(fx), 0.01 * buoyancy);  // symmetric: no net side force
  // A pressure field acts along the normals of a circle, through its centre,
  // so the moment about it is the discretisation's: the pair forces act
  // along x_ij, not the normal, and on the lattice's count of a circle
  // their lever arms do not cancel. It grows with density diffusion, which
  // acts between fluid particles only, so one-sidedly next to the disc
  // (submerged_cylinder2d, 0.5-1.0 s: 0.04 % of F r without it, 0.5 % with
  // the recommended delta = 0.1, almost all of it the pressure part). Held
  // to 1 % of F r.
  EXPECT_LT(std::abs(mz), 1e-2 * buoyancy * spec.radius);
}

TEST(Bodies, FloatingBoxSettlesAtArchimedesDraft) {
  const auto c = shippedFullCase("floating_box2d");
  const auto& spec = c.bodies.at(0);
  const double height = spec.box.max[1] - spec.box.min[1];
  const double draftExact = spec.density / c.fluid.fluid.rho0 * height;
  const double dp = c.fluid.numerics.spacing;
  ASSERT_EQ(c.fluid.probes.at(0).name, "surface_far");
  fsi::Coupler<2> coupler(c.fluid, c.bodies);
  const double x0 = coupler.body(0).position()[0];
  const double tEnd = c.fluid.numerics.end_time;
  double draft = 0, n = 0, ymin = INFINITY, ymax = -INFINITY, early = 0;
  double next = 0.0;
  while (coupler.time() < tEnd) {
    coupler.step();
    if (coupler.time() < next) continue;
    next += 0.01;
    const double y = coupler.body(0).position()[1];
    if (coupler.time() < 1.0) early = std::max(early, std::abs(y - 0.21));
    if (coupler.time() < tEnd - 1.0) continue;
    const double surface = sph::evaluateProbes(coupler.fluid()).at(0);
    draft += surface - (y - 0.5 * height);
    n += 1;
    ymin = std::min(ymin, y);
    ymax = std::max(ymax, y);
  }
  draft /= n;
  const auto q = coupler.body(0).orientation();
  const double angle = 2.0 * std::atan2(q[3], q[0]);
  std::printf(
      "floating box: draft %.5f m over the last 1 s (Archimedes %.5f), heave amplitude "
      "%.5f m (first second %.5f), x drift %.5f m, angle %.4f rad\n",
      draft, draftExact, 0.5 * (ymax - ymin), early, coupler.body(0).position()[0] - x0, angle);
  // 2 % of the draft or one particle spacing, whichever is larger (the bound).
  EXPECT_NEAR(draft, draftExact, std::max(0.02 * draftExact, dp));
  EXPECT_LT(0.5 * (ymax - ymin), 0.2 * early);                  // the heave has decayed
  EXPECT_LT(std::abs(coupler.body(0).position()[0] - x0), dp);  // no drift
  EXPECT_LT(std::abs(angle), 0.05);
}

}  // namespace
