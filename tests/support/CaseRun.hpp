#pragma once
// Test support: shipped cases, reference CSV files and probe time series.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fsi/Case.hpp>
#include <fstream>
#include <sph/Probes.hpp>
#include <sph/Simulation.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sphtest {

inline std::string sourcePath(const std::string& rel) {
  return std::string(SPHFSI_SOURCE_DIR) + "/" + rel;
}

/// The numerics the validation tests run: the shipped cases' (the
/// recommended setup), or with SPHFSI_SETUP=paper in the environment the
/// seed paper's (no linear artificial viscosity, no density diffusion), so
/// that `SPHFSI_SETUP=paper ctest -L validation -V` prints the paper's
/// figures next to the recommended ones (its bounds are the recommended
/// setup's: a miss there is a figure, not a defect).
inline void applySetup(sph::CaseParams& p) {
  // SPHFSI_BOUNDARY = dynamic | mdbc | generalized: every case with that
  // boundary model (the comparison of the candidates on the same cases,
  // docs/method.md#boundaries; runs go to their own folders).
  if (const char* b = std::getenv("SPHFSI_BOUNDARY")) {
    const std::string v(b);
    if (v == "dynamic")
      p.numerics.boundary = sph::BoundaryType::Dynamic;
    else if (v == "mdbc")
      p.numerics.boundary = sph::BoundaryType::Modified;
    else if (v == "generalized")
      p.numerics.boundary = sph::BoundaryType::Generalized;
    else
      throw std::runtime_error("SPHFSI_BOUNDARY: \"dynamic\", \"mdbc\" or \"generalized\", got \"" +
                               v + "\"");
  }
  const char* setup = std::getenv("SPHFSI_SETUP");
  if (setup == nullptr || std::string(setup) == "recommended") return;
  if (std::string(setup) != "paper")
    throw std::runtime_error("SPHFSI_SETUP: \"recommended\" or \"paper\", got \"" +
                             std::string(setup) + "\"");
  p.numerics.boundary = sph::BoundaryType::Dynamic;
  sph::applySetup(p, sph::Setup::Paper);
}

/// A case shipped in data/cases/, read and validated as the application
/// does, with applySetup's numerics.
inline sph::CaseParams shippedCase(const std::string& name) {
  sph::CaseParams p = fsi::loadCase(sourcePath("data/cases/" + name + ".toml"));
  applySetup(p);
  sph::validate(p);
  return p;
}

/// Columns of a CSV file whose comment lines start with '#'; the first
/// other line is the header.
struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;
};

inline Table readCsv(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  Table t;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string cell;
    std::size_t k = 0;
    while (std::getline(ss, cell, ',')) {
      if (header) {
        t.names.push_back(cell);
        t.cols.emplace_back();
      } else {
        t.cols.at(k++).push_back(std::stod(cell));
      }
    }
    header = false;
  }
  return t;
}

/// Linear interpolation in a table sorted by x; NaN outside it.
inline double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    if (x[i] <= at && at <= x[i + 1])
      return y[i] + (y[i + 1] - y[i]) * (at - x[i]) / (x[i + 1] - x[i]);
  return std::nan("");
}

/// Runs a simulation to t_end, sampling its probes every `interval`.
struct Series {
  std::vector<double> t;
  std::vector<std::vector<double>> probe;  ///< probe[column][sample], columns of probeColumns()
};

template <int D, class OnSample>
Series runSampled(sph::Simulation<D>& sim, double tEnd, double interval, OnSample&& onSample) {
  Series s;
  s.probe.resize(sph::probeColumns(sim.params()).size());
  auto sample = [&] {
    const auto v = sph::evaluateProbes(sim);
    s.t.push_back(sim.time());
    for (std::size_t k = 0; k < v.size(); ++k) s.probe[k].push_back(v[k]);
    onSample(sim);
  };
  sample();
  double next = interval;
  while (sim.time() < tEnd) {
    sim.step();
    if (sim.time() >= next) {
      sample();
      next += interval;
    }
  }
  return s;
}

template <int D>
Series runSampled(sph::Simulation<D>& sim, double tEnd, double interval) {
  return runSampled(sim, tEnd, interval, [](const sph::Simulation<D>&) {});
}

}  // namespace sphtest
