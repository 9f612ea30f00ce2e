// Dam-break bore on a square column (3D): the force on the column
// (loads/column.csv of the shipped case through the driver) against the
// Yeh-Petroff experiment, at a resolution CI affords (dp = 2 cm).
//
// The metric is the (data/validation/yeh_petroff/README.md): one
// alignment on the time the force first exceeds 5 N, both series smoothed
// over 0.04 s. At dp = 2 cm the 1 cm wet bed becomes one 2 cm layer and the
// column is 6 particles wide. The shipped case runs the recommended setup
// (docs/method.md: dynamic boundary, q1 = 0.1, q2 = 0.02, density diffusion
// 0.1); it is held to the bounds (the misses, the impact peak and
// the RMS at this resolution, are listed in known_misses.txt), and its own
// figures are guarded by the regression tests below, so that a change that
// makes a miss worse fails. The modified dynamic boundary, an option, keeps
// a regression guard of its impact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fsi/Coupler.hpp>
#include <fsi/Driver.hpp>

#include "support/Validation.hpp"

namespace {

struct Series {
  std::vector<double> t, f;
};

Series sorted(const sphtest::Table& tab) {
  std::vector<std::pair<double, double>> p;
  for (std::size_t k = 0; k < tab.cols[0].size(); ++k)
    p.emplace_back(tab.cols[0][k], tab.cols[1][k]);
  std::sort(p.begin(), p.end());
  Series s;
  for (auto [t, f] : p) s.t.push_back(t), s.f.push_back(f);
  return s;
}

/// Centred moving average over `w` seconds.
Series smooth(const Series& s, double w) {
  Series o{s.t, {}};
  for (double t : s.t) {
    double sum = 0, n = 0;
    for (std::size_t k = 0; k < s.t.size(); ++k)
      if (std::abs(s.t[k] - t) <= 0.5 * w) sum += s.f[k], n += 1;
    o.f.push_back(sum / n);
  }
  return o;
}

double firstAbove(const Series& s, double level) {
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (s.f[k] > level) return s.t[k];
  return NAN;
}

struct Metrics {
  double peak = -INFINITY, plateau = 0, fmin = INFINITY, tmin = 0;
};

Metrics metrics(const Series& s) {
  Metrics m;
  double n = 0;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    const double t = s.t[k], f = s.f[k];
    if (t <= 2.0) m.peak = std::max(m.peak, f);
    if (t >= 0.55 && t <= 0.9) m.plateau += f, n += 1;
    if (t >= 1.0 && t <= 2.0 && f < m.fmin) m.fmin = f, m.tmin = t;
  }
  m.plateau /= n;
  return m;
}

/// The streamwise load rows of a run (loads/column.csv: 5 ms means).
Series columnLoads(const std::filesystem::path& dir) {
  const sphtest::Table t = sphtest::readCsv((dir / "loads" / "column.csv").string());
  return {sphtest::column(t, "t"), sphtest::column(t, "Fx")};
}

Series experiment() {
  return sorted(sphtest::readCsv(sphtest::sourcePath(
      "data/validation/yeh_petroff/yeh_petroff_force_raad_bidoae_fig18_pysph.csv")));
}

/// The figures for `sim`, with the experiment's beside them.
struct Comparison {
  double shift = 0, rms = 0;
  Metrics m, e;
};

Comparison compare(const Series& sim) {
  const Series exp = experiment();
  const Series es = smooth(exp, 0.04);
  Series ss = smooth(sim, 0.04);
  Comparison c;
  c.shift = firstAbove(es, 5.0) - firstAbove(ss, 5.0);
  for (double& t : ss.t) t += c.shift;
  c.m = metrics(ss), c.e = metrics(es);
  double sq = 0, n = 0;
  for (std::size_t k = 0; k < exp.t.size(); ++k) {
    if (exp.t[k] < 0.0 || exp.t[k] > 2.0) continue;
    const double d = sphtest::interpolate(ss.t, ss.f, exp.t[k]) - exp.f[k];
    if (std::isfinite(d)) sq += d * d, n += 1;
  }
  c.rms = std::sqrt(sq / n);
  std::printf(
      "shift %+.3f s; peak %.1f N (exp. %.1f, %+.0f %%); plateau %.1f N (exp. %.1f, %+.0f %%); "
      "minimum %.1f N at %.2f s (exp. %.1f N at %.2f s); RMS %.1f N (%.0f %% of the peak)\n",
      c.shift, c.m.peak, c.e.peak, 100 * (c.m.peak / c.e.peak - 1), c.m.plateau, c.e.plateau,
      100 * (c.m.plateau / c.e.plateau - 1), c.m.fmin, c.m.tmin, c.e.fmin, c.e.tmin, c.rms,
      100 * c.rms / c.e.peak);
  return c;
}

// The physical bound on any 5 ms loads row: the whole upstream face (0.12 m
// wide, 0.3 m up, the reservoir's depth H) under the hydrostatic pressure of
// the reservoir plus the momentum flux of the fastest water, the Ritter
// front at u = 2 sqrt(g H): 1000 (g H + 4 g H) 0.036 = 530 N. A row above it
// is a particle pressed into the column (the AMD build of an earlier slip
// setting wrote a 21.6 MN row), not a load.
constexpr double kRowBound = 1000.0 * 5.0 * 9.81 * 0.3 * 0.12 * 0.3;

// The shipped case (the recommended setup) through the driver at 2 cm, to
// its end (2 s). Measured here (AMD EPYC, -march=native): see
// docs/validation/yeh_petroff3d.md. The bounds are the issue's
// (data/validation/yeh_petroff/README.md): peak 20 %, plateau 15 %, the
// minimum's time 0.1 s, RMS 25 % of the peak.
TEST(YehPetroff, ShippedCaseAtCoarseResolution) {
  const sphtest::ShippedRun r = sphtest::runShipped("yeh_petroff3d", {.spacing = 0.02});
  ASSERT_TRUE(r.complete);
  ASSERT_EQ(r.c.bodies.at(0).name, "column");
  ASSERT_EQ(r.c.fluid.output.probe_interval, 0.005);  // the rows the metric smooths
  const Series sim = columnLoads(r.dir);
  std::printf("Yeh-Petroff (%s): ", r.label.c_str());
  const Comparison c = compare(sim);
  sphtest::check(r, sphtest::absolute("arrival shift", c.shift, 0.0, 0.3, "s"));
  sphtest::check(r, sphtest::relative("force peak (smoothed 0.04 s)", c.m.peak, c.e.peak, 0.20,
                                      "the experiment's"));
  sphtest::check(r, sphtest::relative("force plateau 0.55-0.9 s", c.m.plateau, c.e.plateau, 0.15,
                                      "the experiment's"));
  sphtest::check(r, sphtest::absolute("time of the force minimum", c.m.tmin, c.e.tmin, 0.1, "s"));
  sphtest::check(r, sphtest::atMost("RMS force error over 0-2 s, of the experiment's peak",
                                    c.rms / c.e.peak, 0.25));
  // A load row beyond the physical bound is a particle pressed into the
  // column, not a load.
  EXPECT_LT(*std::max_element(sim.f.begin(), sim.f.end()), kRowBound);
  EXPECT_GT(*std::min_element(sim.f.begin(), sim.f.end()), -kRowBound);
  EXPECT_LT(c.m.fmin, 0.0);  // the load turns negative
}

// Regression guards at 2 cm (the code's own figures; the validation above
// holds the experiment's bounds): the dynamic boundary holds the bore's
// front 1.2-1.3 dp off the face and meets it with a spike of about 30 ms,
// so the smoothed peak is about twice the experiment's, and the spike
// carries most of the RMS. A change that moves them is seen: the peak
// within [1.6, 2.3] x the experiment's (measured 1.94), the RMS at most
// 35 % of its peak (measured 29 %), and no fluid particle reaching a face.
TEST(YehPetroffRegression, ImpactAndRmsOfTheDynamicBoundaryAtCoarseResolution) {
  const sphtest::ShippedRun r = sphtest::runShipped("yeh_petroff3d", {.spacing = 0.02});
  ASSERT_TRUE(r.complete);
  const Comparison c = compare(columnLoads(r.dir));
  EXPECT_GT(c.m.peak, 1.6 * c.e.peak);
  EXPECT_LT(c.m.peak, 2.3 * c.e.peak);
  EXPECT_LT(c.rms, 0.35 * c.e.peak);
  const sphtest::Table diag = sphtest::readCsv((r.dir / "diagnostics.csv").string());
  EXPECT_EQ(sphtest::column(diag, "penetrations").back(), 0.0);
  EXPECT_EQ(sphtest::column(diag, "lost_fluid").back(), 0.0);
}

// The modified dynamic boundary (an option, English et al. 2022), the rest
// of the shipped case unchanged, through the driver to 0.6 s (the impact):
// the cushion in front of the face is gone and the smoothed impact peak
// comes within 25 % above the experiment's at this resolution (the coarse
// bed layer is 2 cm, twice the experiment's). A regression guard of the
// option: its own figure, measured +13 %.
TEST(YehPetroffRegression, ImpactPeakWithMdbcAtCoarseResolution) {
  fsi::Case c = fsi::loadFullCase(sphtest::sourcePath("data/cases/yeh_petroff3d.toml"));
  c.fluid.numerics.spacing = 0.02;
  c.fluid.numerics.end_time = 0.6;
  c.fluid.numerics.boundary = sph::BoundaryType::Modified;
  sph::validate(c.fluid);
  const std::filesystem::path dir =
      std::filesystem::path(SPHFSI_BINARY_DIR) / "validation-runs" / "yeh_petroff3d_mdbc";
  std::filesystem::remove_all(dir);
  fsi::RunOptions o;
  o.output = dir;
  fsi::Driver(c, o).run();
  const Series sim = columnLoads(dir);
  const Series es = smooth(experiment(), 0.04);
  const Series ss = smooth(sim, 0.04);
  const double peak = *std::max_element(ss.f.begin(), ss.f.end());
  const double epeak = metrics(es).peak;
  std::printf("Yeh-Petroff (dp = 2 cm, mDBC): peak %.1f N (exp. %.1f, %+.0f %%)\n", peak, epeak,
              100 * (peak / epeak - 1));
  EXPECT_LT(peak, 1.25 * epeak);
  EXPECT_GT(peak, epeak);
  EXPECT_LT(*std::max_element(sim.f.begin(), sim.f.end()), kRowBound);
}

}  // namespace
