// The coupled elastic solids against their references, the shipped cases
// through the driver (solids/<solid>.csv, its probes, read back):
//  - the rubber gate (Antoci et al. 2007; data/validation/elastic_gate2d):
//    the shipped case at dp = 2.5 mm (the full run is 1 mm), the free end's
//    motion against the experiment through the metrics of
//    docs/validation/elastic_gate2d.md;
//  - the plate under a water column (data/validation/plate_under_column2d):
//    the mean mid-span deflection over 0.25-0.5 s against the analytical
//    value.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "support/Validation.hpp"

namespace {

struct TipSeries {
  std::vector<double> t, ux, uy;
};

/// Probe `probe` of the run's solid `solid` (solids/<solid>.csv).
TipSeries probeSeries(const sphtest::ShippedRun& r, const std::string& solid,
                      const std::string& probe) {
  const sphtest::Table t = sphtest::readCsv((r.dir / "solids" / (solid + ".csv")).string());
  return {sphtest::column(t, "t"), sphtest::column(t, probe + "_ux"),
          sphtest::column(t, probe + "_uy")};
}

/// A reference curve as displacement from its first point.
void reference(const std::string& file, std::vector<double>& t, std::vector<double>& x) {
  const sphtest::Table r =
      sphtest::readCsv(sphtest::sourcePath("data/validation/elastic_gate2d/" + file));
  t = r.cols.at(0);
  x = r.cols.at(1);
  const double x0 = x.front();
  for (double& v : x) v -= x0;
}

struct GateFigures {
  double peak, tPeak, peakY, rms;  // rms as a fraction of the experiment's peak
  double peakExp, tPeakExp, peakYExp;
};

GateFigures gateFigures(const TipSeries& s) {
  std::vector<double> te, xe, ty, ye;
  reference("antoci_2007_exp_gate_tip_x.csv", te, xe);
  reference("antoci_2007_exp_gate_tip_y.csv", ty, ye);
  GateFigures g{};
  const auto ke = static_cast<std::size_t>(std::max_element(xe.begin(), xe.end()) - xe.begin());
  g.peakExp = xe[ke];
  g.tPeakExp = te[ke];
  g.peakYExp = *std::max_element(ye.begin(), ye.end());
  const auto k =
      static_cast<std::size_t>(std::max_element(s.ux.begin(), s.ux.end()) - s.ux.begin());
  g.peak = s.ux[k];
  g.tPeak = s.t[k];
  g.peakY = *std::max_element(s.uy.begin(), s.uy.end());
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < te.size(); ++i) {
    if (te[i] > 0.36) continue;
    const double e = sphtest::interpolate(s.t, s.ux, te[i]) - xe[i];
    sum += e * e;
    ++n;
  }
  g.rms = std::sqrt(sum / n) / g.peakExp;
  return g;
}

// Bounds (data/validation/elastic_gate2d/README.md): the largest horizontal
// displacement within 15 %, its time 0.16 +- 0.03 s, the largest vertical
// within 25 %, the RMS error of the horizontal over 0-0.36 s at most 15 %
// of the experiment's peak.
TEST(ElasticGate2D, FreeEndFollowsTheExperiment) {
  const sphtest::ShippedRun r = sphtest::runShipped("elastic_gate2d", {.spacing = 0.0025});
  ASSERT_TRUE(r.complete);
  ASSERT_GE(r.c.fluid.numerics.end_time, 0.36);  // the RMS window
  const GateFigures g = gateFigures(probeSeries(r, "gate", "tip"));
  sphtest::check(r, sphtest::relative("largest horizontal displacement", g.peak, g.peakExp, 0.15,
                                      "the experiment's 46.3 mm"));
  sphtest::check(r, sphtest::absolute("time of the largest horizontal displacement", g.tPeak, 0.16,
                                      0.03, "s"));
  sphtest::check(r, sphtest::relative("largest vertical displacement", g.peakY, g.peakYExp, 0.25,
                                      "the experiment's 17.4 mm"));
  sphtest::check(r, sphtest::atMost("RMS horizontal error over 0-0.36 s, of the experiment's peak",
                                    g.rms, 0.15));
}

// Regression guards at 2.5 mm (the code's own figures; the validation
// above holds the experiment's): the largest opening comes at 0.120 s
// (+-0.01 s: the peak is flat to 1 % over +-0.01 s), the RMS is 15.9 %
// (+-2 points), and the water leaves through the open end only.
TEST(ElasticGate2DRegression, TimingAndRmsAtCoarseResolution) {
  const sphtest::ShippedRun r = sphtest::runShipped("elastic_gate2d", {.spacing = 0.0025});
  ASSERT_TRUE(r.complete);
  const GateFigures g = gateFigures(probeSeries(r, "gate", "tip"));
  EXPECT_NEAR(g.tPeak, 0.120, 0.01);
  EXPECT_NEAR(g.rms, 0.159, 0.02);
  const sphtest::Table diag = sphtest::readCsv((r.dir / "diagnostics.csv").string());
  EXPECT_EQ(sphtest::column(diag, "lost_fluid").back(), 0.0);
  EXPECT_GT(sphtest::column(diag, "outflow_fluid").back(), 0.0);  // over the end of the floor
}

TEST(PlateUnderColumn2D, MidSpanDeflectionIsTheAnalyticalOne) {
  const sphtest::ShippedRun r = sphtest::runShipped("plate_under_column2d");
  ASSERT_TRUE(r.complete);
  const fsi::SolidSpec& solid = r.c.solids.at(0);
  const TipSeries s = probeSeries(r, solid.solid.name, solid.probes.at(0).name);
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < s.t.size(); ++i)
    if (s.t[i] >= 0.25) sum += s.uy[i], ++n;
  const double w = sum / n;
  const fsi::MaterialParams& m = solid.solid.material;
  const double t = 0.05, H = 2.0, g = 9.81;
  const double Dp =
      m.youngs_modulus * t * t * t / (12.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
  const double ref = -0.0026 * g * (r.c.fluid.fluid.rho0 * H + m.density * t) / Dp;
  // 5 % (data/validation/plate_under_column2d/README.md). The analytical
  // coefficient 0.0026 is the Euler-Bernoulli clamped beam's 1/384; the 2D
  // solid also deflects in shear, Timoshenko's 8 (t/L)^2 / ((1 - nu) kappa)
  // = +3.4 % more at t/L = 0.05, kappa = 5/6, which this bound leaves room
  // for.
  sphtest::check(r, sphtest::relative("mean mid-span deflection over 0.25-0.5 s", w, ref, 0.05,
                                      "the clamped plate's"));
}

}  // namespace
