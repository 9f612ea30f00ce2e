// sphfsi: runs a case file end to end.
//
//   sphfsi run CASE.toml [--output DIR] [--threads N]
//   sphfsi check CASE.toml
//   sphfsi bench CASE.toml [--steps N] [--repeat R] [--threads 1,2] [--spacing DP ...]
//   sphfsi export-loads RUN --mesh MESH --format calculix [--time T] [--name N] [-o FILE]
//
// Exit codes: 0 success, 1 command-line error, 2 bad case file, 3 run failed.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fsi/Error.hpp>
#include <sph/Error.hpp>
#include <string>

#include "CaseFile.hpp"
#include "ExportLoads.hpp"
#include "Run.hpp"

namespace {

sphfsi::app::Case load(const std::string& path) {
  sphfsi::app::Case c = sphfsi::app::loadFullCase(path);
  try {
    sph::validate(c.fluid);
  } catch (const sph::Error& e) {
    throw sphfsi::app::CaseError(path + ": error: " + e.what());
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sphfsi: SPH fluid-structure interaction (LS-DYNA weakly compressible SPH fluid)"};
  app.set_version_flag("--version", std::string("sphfsi ") + SPHFSI_VERSION);
  app.require_subcommand(1);

  std::string casePath;
  sphfsi::app::RunOptions runOpt;
  std::string outDir;
  auto* run = app.add_subcommand("run", "run a case to its end time");
  run->add_option("case", casePath, "case file (TOML)")->required();
  run->add_option("-o,--output", outDir, "output directory (default: output/<case name>)");
  run->add_option("-t,--threads", runOpt.threads, "OpenMP threads (default: all)")
      ->check(CLI::Range(1, 1024));
  run->add_option("--progress", runOpt.progress_seconds, "seconds between progress lines")
      ->check(CLI::PositiveNumber);
  run->add_option("--petsc", runOpt.petsc_options,
                  "PETSc options for the structure solvers, e.g. \"-structure_ts_type rk\"");

  auto* check = app.add_subcommand("check", "validate a case file without running it");
  check->add_option("case", casePath, "case file (TOML)")->required();

  sphfsi::app::BenchOptions benchOpt;
  auto* bench = app.add_subcommand("bench", "time the solver step on a case");
  bench->add_option("case", casePath, "case file (TOML)")->required();
  bench->add_option("--steps", benchOpt.steps, "timed steps per repetition")
      ->check(CLI::Range(1, 1000000));
  bench->add_option("--repeat", benchOpt.repeat, "repetitions; the median is reported")
      ->check(CLI::Range(1, 1000));
  bench->add_option("--threads", benchOpt.threads, "thread counts")->delimiter(',');
  bench
      ->add_option("--spacing", benchOpt.spacings,
                   "particle spacings to time (default: the case's)")
      ->delimiter(',');

  sphfsi::app::ExportOptions exportOpt;
  auto* exportLoads = app.add_subcommand(
      "export-loads", "write a run's nodal load history ([[load_mesh]]) as a CalculiX fragment");
  exportLoads->add_option("run", exportOpt.run, "the run's output folder")->required();
  exportLoads
      ->add_option("--mesh", exportOpt.mesh,
                   "the structural mesh of the [[load_mesh]] (.inp, .msh)")
      ->required();
  exportLoads->add_option("--format", exportOpt.format, "calculix")
      ->check(CLI::IsMember({"calculix"}));
  exportLoads->add_option("--name", exportOpt.name, "the [[load_mesh]] (default: the mesh's)");
  exportLoads
      ->add_option("--time", exportOpt.time,
                   "one output time, as plain *CLOAD for a static step (default: the whole "
                   "history as *AMPLITUDE)")
      ->check(CLI::NonNegativeNumber);
  exportLoads->add_option("-o,--output", exportOpt.output,
                          "output file (default RUN/loads/<name>_calculix.inp)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }

  if (*exportLoads) {
    try {
      sphfsi::app::exportLoads(exportOpt);
      return 0;
    } catch (const sphfsi::app::CaseError& e) {
      fmt::print(stderr, "{}\n", e.what());
      return 2;
    } catch (const std::exception& e) {
      fmt::print(stderr, "export-loads: error: {}\n", e.what());
      return 3;
    }
  }
  try {
    const sphfsi::app::Case c = load(casePath);
    const sph::CaseParams& params = c.fluid;
    if (*check) {
      fmt::print(
          "{}: ok ({}D case '{}', {} fluid block(s), {} wall(s), {} gate(s), {} body(ies), {} "
          "probe(s))\n",
          casePath, params.dimension, params.name, params.fluid_blocks.size(), params.walls.size(),
          params.gates.size(), c.bodies.size(), params.probes.size());
      return 0;
    }
    if (*run) {
      runOpt.output = outDir.empty() ? std::filesystem::path("output") / params.name
                                     : std::filesystem::path(outDir);
      sphfsi::app::runCase(c, runOpt);
      return 0;
    }
    sphfsi::app::benchCase(c, benchOpt);
    return 0;
  } catch (const sphfsi::app::CaseError& e) {
    std::fflush(stdout);
    fmt::print(stderr, "{}\n", e.what());
    return 2;
  } catch (const sph::Error& e) {
    std::fflush(stdout);
    fmt::print(stderr, "{}: error: {}\n", casePath, e.what());
    return 3;
  } catch (const fsi::Error& e) {
    std::fflush(stdout);
    fmt::print(stderr, "{}: error: {}\n", casePath, e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fflush(stdout);
    fmt::print(stderr, "{}: internal error: {}\n", casePath, e.what());
    return 3;
  }
}
