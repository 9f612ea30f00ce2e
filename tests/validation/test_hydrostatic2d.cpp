// The hydrostatic tank (2D), released at uniform density, through the
// driver as sphfsi run runs it (at dp = 1 cm, 20 particles over the depth,
// for CI; the shipped case is 5 mm): after settling (the last 0.5 s of
// probes.csv) the bed carries rho0 g H and the pressure falls at rho0 g
// with height; the start-up's kinetic energy has decayed (diagnostics.csv)
// and no fluid has left.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "support/Validation.hpp"

namespace {

double meanAfter(const std::vector<double>& t, const std::vector<double>& v, double from) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= from) sum += v[i], ++n;
  return n > 0 ? sum / n : NAN;
}

TEST(Hydrostatic2D, SettlesToTheHydrostaticPressure) {
  const sphtest::ShippedRun r = sphtest::runShipped("hydrostatic2d", {.spacing = 0.01});
  ASSERT_TRUE(r.complete);
  const sph::CaseParams& p = r.c.fluid;
  ASSERT_FALSE(p.fluid_blocks.at(0).hydrostatic);  // the case starts out of equilibrium
  const double H = p.fluid_blocks.at(0).box.max[1], g = 9.81, rho0 = p.fluid.rho0;
  auto probeY = [&](const std::string& name) -> double {
    for (const auto& pr : p.probes)
      if (pr.name == name) return pr.position[1];
    ADD_FAILURE() << "no probe " << name;
    return NAN;
  };
  const sphtest::Table probes = sphtest::readCsv((r.dir / "probes.csv").string());
  const std::vector<double> t = sphtest::column(probes, "t");
  // The last 0.5 s: averages the column's remaining acoustic oscillation.
  const double bed = meanAfter(t, sphtest::column(probes, "p_bed"), 1.5);
  const double low = meanAfter(t, sphtest::column(probes, "p_bottom"), 1.5);
  const double mid = meanAfter(t, sphtest::column(probes, "p_mid"), 1.5);
  const double yLow = probeY("p_bottom"), yMid = probeY("p_mid");
  // 3 % (data/validation: weak compressibility lowers the column by
  // g H / c0^2 ~ 0.5 %, the wall's lattice puts its face within dp/2).
  sphtest::check(r, sphtest::relative("bed pressure (wall_pressure probe)", bed, rho0 * g * H, 0.03,
                                      "rho0 g H"));
  sphtest::check(r, sphtest::relative("pressure gradient (p_bottom to p_mid)",
                                      (mid - low) / (yMid - yLow), -rho0 * g, 0.03, "-rho0 g"));
  const sphtest::Table diag = sphtest::readCsv((r.dir / "diagnostics.csv").string());
  const std::vector<double> dt = sphtest::column(diag, "t");
  const std::vector<double> ke = sphtest::column(diag, "kinetic_energy");
  const std::vector<double> vmax = sphtest::column(diag, "max_speed");
  double early = 0, late = 0;
  for (std::size_t k = 0; k < dt.size(); ++k) {
    if (dt[k] < 0.5) early = std::max(early, ke[k]);
    if (dt[k] >= 1.5) late = std::max(late, ke[k]);
  }
  ASSERT_GT(early, 0.0);
  // The start-up's energy decays (the artificial viscosity and the walls'
  // density clamp damp the column's acoustic mode): 5 % of its peak.
  sphtest::check(
      r, sphtest::atMost("kinetic energy after 1.5 s, of its start-up peak", late / early, 0.05));
  sphtest::check(r, sphtest::atMost("max speed at the end, of sqrt(g H)",
                                    vmax.back() / std::sqrt(g * H), 0.05));
  sphtest::check(r, sphtest::absolute("fluid particles lost",
                                      sphtest::column(diag, "lost_fluid").back(), 0.0, 0.0, ""));
}

}  // namespace
