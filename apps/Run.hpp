#pragma once
/// \file Run.hpp
/// The `run` and `bench` commands of sphfsi.
#include <filesystem>
#include <sph/Params.hpp>
#include <string>
#include <vector>

namespace sphfsi::app {

struct RunOptions {
  std::filesystem::path output;   ///< output directory
  int threads = 0;                ///< 0 = OpenMP default
  double progress_seconds = 2.0;  ///< wall time between progress lines
};

/// Runs a validated case to its end time; throws sph::Error on failure.
void runCase(const sph::CaseParams& params, const RunOptions& opt);

struct BenchOptions {
  int steps = 20;  ///< timed steps per repetition
  int repeat = 3;  ///< repetitions (the median is reported)
  std::vector<int> threads{1, 2};
  std::vector<double> spacings;  ///< empty: the case's own spacing
};

/// Times the solver's step on the case: particle-steps per second and bytes
/// per particle, for each spacing and thread count.
void benchCase(const sph::CaseParams& params, const BenchOptions& opt);

}  // namespace sphfsi::app
