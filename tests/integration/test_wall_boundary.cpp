// The generalized wall boundary (numerics.boundary = "generalized", Adami,
// Hu & Adams 2012): the settled water sits on the wall's face, and the
// bed's wall pressure is hydrostatic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "support/CaseRun.hpp"

namespace {

/// The mean height above the bed (y = 0) of the lowest fluid particle of
/// each column over the middle half of the settled hydrostatic tank, over
/// its last 0.5 s, in spacings. The bed's particles sit dp/2 below its face
/// and the fluid was created dp/2 above it: a boundary that holds the water
/// on the face keeps it there.
double lowestLayer(sph::BoundaryType boundary) {
  sph::CaseParams p = sphtest::shippedCase("hydrostatic2d");
  p.numerics.boundary = boundary;
  p.numerics.spacing = 0.01;
  const double dp = p.numerics.spacing, L = 0.4;
  sph::Simulation<2> sim(p);
  double sum = 0.0;
  int n = 0;
  sphtest::runSampled(sim, 2.0, 0.01, [&](const sph::Simulation<2>& s) {
    if (s.time() < 1.5) return;
    const auto& P = s.particles();
    const int cols = static_cast<int>(L / dp);
    std::vector<double> low(static_cast<std::size_t>(cols), 1e9);
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (!P.isFluid(i)) continue;
      const int c = static_cast<int>(P.x[0][i] / dp);
      if (c < cols / 4 || c >= 3 * cols / 4) continue;
      low[static_cast<std::size_t>(c)] = std::min(low[static_cast<std::size_t>(c)], P.x[1][i]);
    }
    for (int c = cols / 4; c < 3 * cols / 4; ++c) sum += low[static_cast<std::size_t>(c)], ++n;
  });
  return sum / n / dp;
}

TEST(WallBoundary, GeneralizedWallHoldsTheWaterOnTheFace) {
  const double gen = lowestLayer(sph::BoundaryType::Generalized);
  std::printf("lowest fluid layer above the bed: generalized %.3f dp\n", gen);
  // On the face the layer's centre is dp/2 above it. 0.1 dp: the settled
  // column is compressed by rho0 g H / (gamma k0) ~ 0.5 % (0.1 dp over its
  // 20 layers at most), and the layer's particles oscillate by less. (At
  // rest the dynamic boundary holds it there too, 0.498 dp; its gap opens
  // in flowing water, docs/method.md#boundaries.)
  EXPECT_NEAR(gen, 0.5, 0.1);
}

TEST(Hydrostatic, SettlesWithTheGeneralizedWall) {
  // (The hydrostatic pressure fit and the rest, as for the other models,
  // in test_hydrostatic.cpp's settles(); here the bed's wall probes.)
  sph::CaseParams p = sphtest::shippedCase("hydrostatic2d");
  p.numerics.boundary = sph::BoundaryType::Generalized;
  p.numerics.spacing = 0.01;
  p.probes.clear();
  sph::ProbeSpec pr;
  pr.name = "bed";
  pr.type = sph::ProbeSpec::Type::WallPressure;
  pr.position = {0.2, 0.0, 0.0};
  pr.radius = 0.025;
  p.probes.push_back(pr);
  const double H = 0.2, g = 9.81, rho0 = p.fluid.rho0;
  sph::Simulation<2> sim(p);
  const sphtest::Series s = sphtest::runSampled(sim, 2.0, 0.01);
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < s.t.size(); ++i)
    if (s.t[i] >= 1.5) sum += s.probe[0][i], ++n;
  const double mean = sum / n;
  std::printf("generalized wall: bed pressure %.1f Pa, rho0 g H = %.1f Pa (%+.2f %%)\n", mean,
              rho0 * g * H, 100.0 * (mean / (rho0 * g * H) - 1.0));
  // 3 % of rho0 g H, the hydrostatic tests' bound (weak compressibility
  // ~0.5 %, the lattice's dp/2 = 2.5 % of H).
  EXPECT_NEAR(mean, rho0 * g * H, 0.03 * rho0 * g * H);
  EXPECT_EQ(sim.diagnostics().lost_fluid, 0u);
  EXPECT_EQ(sim.diagnostics().penetrations, 0u);
}

}  // namespace
