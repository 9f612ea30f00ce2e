#pragma once
/// \file Run.hpp
/// The `run`, `restart` and `bench` commands of sphfsi. A run is
/// fsi::Driver's (libfsi): here are only its printing and its signals.
#include <fsi/Case.hpp>
#include <fsi/Driver.hpp>
#include <fsi/StateBag.hpp>
#include <vector>

namespace sphfsi::app {

using fsi::Case;
using fsi::CaseError;

struct RunOptions {
  fsi::RunOptions run;
  int threads = 0;  ///< 0 = OpenMP default
  /// Continue from this checkpoint (sphfsi restart): run.output is its run's folder.
  const fsi::StateBag* resume = nullptr;
};

/// Runs a validated case to its end time, or from a checkpoint on,
/// printing what the run says; SIGINT and SIGTERM write a checkpoint and
/// stop it. Throws fsi::RunFailure when it stops early, fsi::Error or
/// sph::Error on other failures.
void runCase(const Case& c, const RunOptions& opt);

struct BenchOptions {
  int steps = 20;  ///< timed steps per repetition
  int repeat = 3;  ///< repetitions (the median is reported)
  std::vector<int> threads{1, 2};
  std::vector<double> spacings;  ///< empty: the case's own spacing
};

/// Times the solver's step on the case: particle-steps per second and bytes
/// per particle, for each spacing and thread count (medians over the
/// repetitions). With bodies, the coupled step is timed and the median
/// share of its wall time spent in the coupling is reported too.
void benchCase(const Case& c, const BenchOptions& opt);

}  // namespace sphfsi::app
