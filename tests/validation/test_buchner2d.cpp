// The wall_pressure probe against Buchner's sensor (data/validation/
// buchner2d): the shipped buchner2d with the recommended setup at
// dp = 1 cm = H/30 (the shipped case is H/60), the probe p_wall on the far
// wall's face where the sensor is. Metrics as scripts/wall_pressure.py:
// the sustained pressure after the impact (mean p/(rho g H) over
// 4 <= T < 5.5, T = t sqrt(g/H)), the arrival (first T >= 2 at which it
// reaches 0.1), and that the impact is a peak above the sustained level.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sph/Probes.hpp>

#include "support/CaseRun.hpp"

namespace {

constexpr double kH = 0.3, kG = 9.81;

struct Metrics {
  double arrival = NAN, peak = -INFINITY, sustained = NAN;
};

Metrics metricsOf(const std::vector<double>& T, const std::vector<double>& p) {
  Metrics m;
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < T.size(); ++i) {
    if (std::isnan(p[i])) continue;
    if (T[i] >= 2.0 && std::isnan(m.arrival) && p[i] >= 0.1) m.arrival = T[i];
    if (T[i] >= 2.0 && T[i] < 3.5) m.peak = std::max(m.peak, p[i]);
    if (T[i] >= 4.0 && T[i] < 5.5) sum += p[i], ++n;
  }
  m.sustained = n > 0 ? sum / n : NAN;
  return m;
}

TEST(Buchner2D, WallPressureProbeReadsTheSensor) {
  sph::CaseParams p = sphtest::shippedCase("buchner2d");
  p.numerics.spacing = 0.01;
  const auto cols = sph::probeColumns(p);
  const auto k =
      static_cast<std::size_t>(std::find(cols.begin(), cols.end(), "p_wall") - cols.begin());
  ASSERT_LT(k, cols.size());
  sph::Simulation<2> sim(p);
  const sphtest::Series s = sphtest::runSampled(sim, p.numerics.end_time, 0.002);
  std::vector<double> T, pw;
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    T.push_back(s.t[i] * std::sqrt(kG / kH));
    pw.push_back(s.probe[k][i] / (p.fluid.rho0 * kG * kH));
  }
  const Metrics sim_ = metricsOf(T, pw);
  const sphtest::Table ref =
      sphtest::readCsv(sphtest::sourcePath("data/validation/buchner2d/buchner_2002_p_pysph.csv"));
  std::vector<std::pair<double, double>> pts;
  for (std::size_t i = 0; i < ref.cols.at(0).size(); ++i)
    pts.emplace_back(ref.cols[0][i], ref.cols[1][i]);
  std::sort(pts.begin(), pts.end());
  std::vector<double> Te, pe;
  for (const auto& [a, b] : pts) Te.push_back(a), pe.push_back(b);
  const Metrics exp = metricsOf(Te, pe);
  std::printf(
      "buchner2d dp = 1 cm, p_wall: arrival T %.2f (experiment %.2f), impact peak %.3f (%.3f), "
      "sustained %.3f (%.3f, %+.1f %%)\n",
      sim_.arrival, exp.arrival, sim_.peak, exp.peak, sim_.sustained, exp.sustained,
      100.0 * (sim_.sustained / exp.sustained - 1.0));
  EXPECT_EQ(sim.diagnostics().penetrations, 0u);
  // 15 %: three times the spread of this metric under perturbations that
  // change no physics (the shipped H/60 case read 0.580 and 0.565 before
  // and after the steps were made to land on frame times, +6 % and +3 %),
  // and above the experiment's own variation over the window (0.51-0.56).
  // The pressure probe dp in front of the wall reads 26 % low here: the
  // bound tells reading the wall from reading the water beside it.
  EXPECT_NEAR(sim_.sustained, exp.sustained, 0.15 * exp.sustained);
  // 0.3 in T (12 % of the arrival time): twice the ±5 % spread in time of
  // the dam-break front measurements (CASES.md) the water brings here.
  EXPECT_NEAR(sim_.arrival, exp.arrival, 0.3);
  // The impact is a peak: above the sustained level. Its height is not
  // bounded (a 2D WCSPH impact pressure depends on c0 and resolution: +67 %
  // at H/60, +147 % at H/30).
  EXPECT_GT(sim_.peak, 1.2 * sim_.sustained);
}

}  // namespace
