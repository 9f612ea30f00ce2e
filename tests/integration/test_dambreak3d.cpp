// 3D dam break at a coarse resolution: mass is conserved exactly and no
// particle leaves the tank.
#include <gtest/gtest.h>

#include <cmath>

#include "support/CaseRun.hpp"

namespace {

TEST(DamBreak3D, ConservesMassAndKeepsParticles) {
  sph::CaseParams p = sphtest::shippedCase("dambreak3d");
  ASSERT_GE(p.numerics.end_time, 0.6);  // the front reaches the far wall (1.6 m) at ~0.55 s
  sph::Simulation<3> sim(p);
  const auto start = sim.diagnostics();
  ASSERT_GT(start.fluid_particles, 5000u);
  const auto series = sphtest::runSampled(sim, p.numerics.end_time, 0.05);
  const auto end = sim.diagnostics();

  // Mass: every particle keeps its mass and none is removed, so the total
  // differs only by the summation order (sorting): round-off.
  EXPECT_EQ(end.fluid_particles, start.fluid_particles);
  EXPECT_EQ(end.lost_fluid, 0u);
  EXPECT_NEAR(end.fluid_mass, start.fluid_mass, 1e-12 * start.fluid_mass);

  // No fluid particle outside the tank's inner box [0, 1.6] x [0, 0.66] x [0, ...).
  const auto& P = sim.particles();
  const auto& tank = p.walls.at(0).box;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!P.isFluid(i)) continue;
    for (int d = 0; d < 2; ++d) {
      EXPECT_GT(P.x[d][i], tank.min[d]) << "particle " << P.id[i] << " axis " << d;
      EXPECT_LT(P.x[d][i], tank.max[d]) << "particle " << P.id[i] << " axis " << d;
    }
    EXPECT_GT(P.x[2][i], tank.min[2]) << "particle " << P.id[i];
  }
  // The flow really happened: the front reached the far wall.
  const auto& front = series.probe.at(0);
  EXPECT_GT(front.back(), 0.9 * tank.max[0]);
}

}  // namespace
