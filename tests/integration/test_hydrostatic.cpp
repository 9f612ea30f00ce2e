// Hydrostatic tank (2D), released at uniform density: after settling the
// bottom pressure is rho0 g H, no fluid leaves the tank, and the kinetic
// energy of the start-up has decayed; with either boundary treatment.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "support/CaseRun.hpp"

namespace {

/// `decay`: the bound on the late kinetic energy as a share of the start-up
/// peak (the decay is numerical: the water column's acoustic mode is
/// damped by the artificial viscosity and, with the dynamic boundary, by
/// the walls' density clamp at rho0).
void settles(sph::BoundaryType boundary, double decay) {
  sph::CaseParams p = sphtest::shippedCase("hydrostatic2d");
  p.numerics.boundary = boundary;
  p.numerics.spacing = 0.01;                       // 20 particles over H: coarse enough for CI
  ASSERT_FALSE(p.fluid_blocks.at(0).hydrostatic);  // the case starts out of equilibrium
  const double H = 0.2, L = 0.4, g = 9.81, rho0 = p.fluid.rho0;
  sph::Simulation<2> sim(p);

  // Kinetic energy over time, and the particle pressure fitted linearly in
  // depth over the middle half of the tank during the last 0.5 s (which
  // also averages the remaining acoustic oscillation of the column).
  std::vector<double> t, ke;
  double sxx = 0, sx = 0, sy = 0, sxy = 0, sn = 0;
  auto onSample = [&](const sph::Simulation<2>& s) {
    t.push_back(s.time());
    ke.push_back(s.diagnostics().kinetic_energy);
    if (s.time() < 1.5) return;
    const auto& P = s.particles();
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (!P.isFluid(i) || P.x[0][i] < 0.25 * L || P.x[0][i] > 0.75 * L) continue;
      // Below the top two layers, where the kernel is not truncated by the surface.
      if (P.x[1][i] > H - 2.0 * p.numerics.spacing) continue;
      const double y = P.x[1][i], pr = s.eos().pressure(P.rho[i]);
      sx += y, sy += pr, sxx += y * y, sxy += y * pr, sn += 1;
    }
  };
  sphtest::runSampled(sim, 2.0, 0.01, onSample);

  const double slope = (sn * sxy - sx * sy) / (sn * sxx - sx * sx);
  const double bottom = (sy - slope * sx) / sn;
  std::printf(
      "hydrostatic: p(y=0) = %.1f Pa (rho0 g H = %.1f), dp/dy = %.1f Pa/m (-rho0 g = %.1f)\n",
      bottom, rho0 * g * H, slope, -rho0 * g);
  // 3 %: the bound; weak compressibility alone lowers the column by
  // g H / c0^2 ~ 0.5 %, the dynamic-boundary wall offset adds ~dp/(2H).
  EXPECT_NEAR(bottom, rho0 * g * H, 0.03 * rho0 * g * H);
  EXPECT_NEAR(slope, -rho0 * g, 0.03 * rho0 * g);

  // No fluid outside the walls (their inner faces bound [0, L] x [0, ...]).
  const auto& P = sim.particles();
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!P.isFluid(i)) continue;
    EXPECT_GT(P.x[0][i], 0.0);
    EXPECT_LT(P.x[0][i], L);
    EXPECT_GT(P.x[1][i], 0.0);
  }
  EXPECT_EQ(sim.diagnostics().lost_fluid, 0u);

  // Kinetic energy decays: the late level is well below the start-up peak.
  double early = 0, late = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < 0.5) early = std::max(early, ke[k]);
    if (t[k] >= 1.5) late = std::max(late, ke[k]);
  }
  std::printf("hydrostatic: kinetic energy peak %.3g J (t < 0.5 s), %.3g J (t > 1.5 s)\n", early,
              late);
  EXPECT_GT(early, 0.0);
  EXPECT_LT(late, decay * early);
  // And the water is nearly at rest: v_max < 0.05 sqrt(g H) (start-up sloshing decayed).
  EXPECT_LT(sim.diagnostics().max_speed, 0.05 * std::sqrt(g * H));
}

TEST(Hydrostatic, SettlesToHydrostaticPressure) { settles(sph::BoundaryType::Dynamic, 0.05); }

// The same with the modified dynamic boundary: the walls' density is
// extrapolated from the water, and the pressure and rest bounds are the
// same. Its walls follow the water's density down as well as up (no clamp
// at rho0), so they no longer damp the column's vertical acoustic mode:
// the start-up energy falls to 14 % of its peak by t = 1.5 s, against 2 %
// with the dynamic boundary; it is held to 25 %.
TEST(Hydrostatic, SettlesToHydrostaticPressureWithMdbc) {
  settles(sph::BoundaryType::Modified, 0.25);
}

/// Wall-pressure probes on the bed and on both side walls of the settled
/// tank, with either boundary model: each reads rho0 g (H - y) at its point
/// of the face, averaged over the last 0.5 s (the column's remaining
/// acoustic oscillation is ~1 % at the bottom).
/// `width`: the tank's (and the water's) width in the case file, 0.4 m as
/// shipped; at 40.5 dp the lattice rounds it to 41 dp (sites at
/// min + (i + 1/2) dp), and the probe on the far wall, given at the case's
/// face, reads the face the particles make 0.5 dp further out.
void wallProbes(sph::BoundaryType boundary, double width = 0.4) {
  sph::CaseParams p = sphtest::shippedCase("hydrostatic2d");
  p.numerics.boundary = boundary;
  p.numerics.spacing = 0.01;
  p.probes.clear();
  p.walls.at(0).box.max[0] = width;
  p.fluid_blocks.at(0).box.max[0] = width;
  const double H = 0.2, g = 9.81, rho0 = p.fluid.rho0;
  const std::vector<std::array<double, 3>> at{
      {0.2, 0.0, 0.0}, {0.0, 0.05, 0.0}, {width, 0.1, 0.0}, {0.0, 0.15, 0.0}, {0.1, 0.005, 0.0}};
  for (std::size_t k = 0; k < at.size(); ++k) {
    sph::ProbeSpec pr;
    pr.name = "w";
    pr.name.append(std::to_string(k));  // (operator+ trips g++ 12's -Wrestrict)
    pr.type = sph::ProbeSpec::Type::WallPressure;
    pr.position = at[k];
    p.probes.push_back(pr);
  }
  p.probes.back().radius = 0.025;  // a wider patch, 5 columns, 0.5 dp above the bed
  sph::Simulation<2> sim(p);
  const sphtest::Series s = sphtest::runSampled(sim, 2.0, 0.01);
  for (std::size_t k = 0; k < at.size(); ++k) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < s.t.size(); ++i)
      if (s.t[i] >= 1.5) sum += s.probe[k][i], ++n;
    const double y = k == at.size() - 1 ? 0.0 : at[k][1];  // the bed probe reads the bed
    const double expect = rho0 * g * (H - y), mean = sum / n;
    std::printf("wall pressure at (%.3f, %.3f): %.1f Pa, rho0 g (H - y) = %.1f Pa (%+.1f %%)\n",
                at[k][0], at[k][1], mean, expect, 100.0 * (mean / expect - 1.0));
    // 3 % of rho0 g H, the bound of the particle-pressure fit above: weak
    // compressibility lowers the column by ~0.5 %, the wall's lattice
    // offsets the face by up to dp/2 = 2.5 % of H.
    EXPECT_NEAR(mean, expect, 0.03 * rho0 * g * H) << "probe " << k;
  }
}

TEST(Hydrostatic, WallPressureProbesReadTheHydrostaticPressure) {
  wallProbes(sph::BoundaryType::Dynamic);
}
TEST(Hydrostatic, WallPressureProbesReadTheHydrostaticPressureWithMdbc) {
  wallProbes(sph::BoundaryType::Modified);
}
// A tank 40.5 dp wide: its far face, where the particles put it, is
// 0.5 dp beyond the case's `max`; the probe given on the case's face reads
// it (it read nan, no first layer found, before the faces followed the
// lattice).
TEST(Hydrostatic, WallPressureProbesReadAFaceTheLatticeRounded) {
  wallProbes(sph::BoundaryType::Dynamic, 0.405);
}

}  // namespace
