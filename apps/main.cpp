// sphfsi: runs a case file end to end.
//
//   sphfsi run CASE.toml [--output DIR] [--threads N] [--checkpoint-every STEPS]
//                        [--checkpoint-wall SECONDS] [--spacing DP] [--end-time T]
//                        [--max-steps N]
//   sphfsi restart CHECKPOINT.h5|RUN_DIR [--case CASE.toml] [--threads N]
//   sphfsi check CASE.toml          (builds the whole set-up, writes nothing)
//   sphfsi bench CASE.toml [--steps N] [--repeat R] [--threads 1,2] [--spacing DP ...]
//   sphfsi export-loads RUN --mesh MESH --format calculix [--time T] [--name N] [-o FILE]
//                      [--deck static|dynamic --material E,nu,rho --fix SET,... [--print SET]]
//
// Exit codes: 0 success, 1 command-line error, 2 bad case file or
// checkpoint, 3 run failed otherwise, 4 a NaN or infinite value, 5
// particles left the domain, 6 dt collapsed, 7 a structure's solver
// diverged, 8 output could not be written (disk full); 130 and 143 stopped
// by SIGINT and SIGTERM (a checkpoint written).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fsi/Case.hpp>
#include <fsi/Error.hpp>
#include <fsi/StateBag.hpp>
#include <fstream>
#include <sph/Error.hpp>
#include <sph/io/WriteGuard.hpp>
#include <sstream>
#include <string>

#include "ExportLoads.hpp"
#include "Run.hpp"

namespace {

fsi::Case validated(fsi::Case c, const std::string& path) {
  try {
    sph::validate(c.fluid);
  } catch (const sph::Error& e) {
    throw fsi::CaseError(path + ": error: " + e.what());
  }
  return c;
}

/// Prints the message of the exception being handled (`where`: the case
/// file or checkpoint it concerns) and returns the exit code.
int failed(const std::string& where) {
  std::fflush(stdout);
  try {
    throw;
  } catch (const fsi::CaseError& e) {
    fmt::print(stderr, "{}\n", e.what());
    return 2;
  } catch (const fsi::RunFailure& e) {
    fmt::print(stderr, "{}: {}: {}\n", where, e.code() >= 128 ? "stopped" : "error", e.what());
    return e.code();
  } catch (const fsi::Error& e) {
    fmt::print(stderr, "{}: error: {}\n", where, e.what());
    return e.kind() == fsi::Error::Kind::Input ? 2 : 3;
  } catch (const sph::io::WriteError& e) {
    fmt::print(stderr, "{}: error: {}\n", where, e.what());
    return fsi::kWriteExit;
  } catch (const sph::Error& e) {
    fmt::print(stderr, "{}: error: {}\n", where, e.what());
    return 3;
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}: internal error: {}\n", where, e.what());
    return 3;
  }
}

std::string fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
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
  run->add_option("--progress", runOpt.run.progress_seconds, "seconds between progress lines")
      ->check(CLI::PositiveNumber);
  run->add_option("--petsc", runOpt.run.petsc_options,
                  "PETSc options for the structure solvers, e.g. \"-structure_ts_type rk\"");
  run->add_option("--checkpoint-every", runOpt.run.checkpoint_steps,
                  "write a checkpoint every STEPS steps (0: not by steps; default: the case's "
                  "run.checkpoint_steps)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--checkpoint-wall", runOpt.run.checkpoint_seconds,
                  "write a checkpoint every SECONDS of wall time (0: not by time; default: the "
                  "case's run.checkpoint_seconds)")
      ->check(CLI::NonNegativeNumber);

  double spacing = 0.0, endTime = 0.0;
  run->add_option("--spacing", spacing,
                  "run the case at this particle spacing dp [m] instead of its numerics.spacing")
      ->check(CLI::PositiveNumber);
  run->add_option("--end-time", endTime,
                  "run the case to this time [s] instead of its numerics.end_time")
      ->check(CLI::PositiveNumber);
  run->add_option("--max-steps", runOpt.run.max_steps,
                  "stop after this many steps, writing the end state as at the end time (a smoke "
                  "test of a case)")
      ->check(CLI::PositiveNumber);

  std::string checkpointPath, restartCase;
  auto* restart =
      app.add_subcommand("restart", "continue a run from a checkpoint, appending to its outputs");
  restart
      ->add_option("checkpoint", checkpointPath,
                   "a checkpoint (RUN/checkpoints/checkpoint_N.h5), or a run's folder (its newest)")
      ->required();
  restart->add_option("--case", restartCase,
                      "a changed case file to continue with (default: the one the checkpoint "
                      "holds); its particles and structures must be the checkpoint's");
  restart->add_option("-t,--threads", runOpt.threads, "OpenMP threads (default: all)")
      ->check(CLI::Range(1, 1024));
  restart->add_option("--progress", runOpt.run.progress_seconds, "seconds between progress lines")
      ->check(CLI::PositiveNumber);
  restart
      ->add_option("--checkpoint-every", runOpt.run.checkpoint_steps,
                   "write a checkpoint every STEPS steps")
      ->check(CLI::NonNegativeNumber);
  restart
      ->add_option("--checkpoint-wall", runOpt.run.checkpoint_seconds,
                   "write a checkpoint every SECONDS of wall time")
      ->check(CLI::NonNegativeNumber);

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
  exportLoads
      ->add_option("--deck", exportOpt.deck,
                   "a complete ccx deck: static (one instant, --time or the end) or dynamic "
                   "(*DYNAMIC, DIRECT at the history's interval); the loads go beside it")
      ->check(CLI::IsMember({"static", "dynamic"}));
  exportLoads->add_option("--material", exportOpt.material,
                          "the deck's material: E,nu,rho [Pa, -, kg/m^3]");
  exportLoads->add_option("--fix", exportOpt.fix, "the deck's fixed node sets (the mesh's)")
      ->delimiter(',');
  exportLoads->add_option("--print", exportOpt.print,
                          "the deck's node set printed to the .dat (default NALL)");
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
    } catch (const fsi::CaseError& e) {
      fmt::print(stderr, "{}\n", e.what());
      return 2;
    } catch (const std::exception& e) {
      fmt::print(stderr, "export-loads: error: {}\n", e.what());
      return 3;
    }
  }
  if (*restart) {
    std::string where = checkpointPath;
    try {
      const std::filesystem::path ck = fsi::findCheckpoint(checkpointPath);
      where = ck.string();
      const fsi::StateBag bag = fsi::readStateBag(where);
      const std::string path = restartCase.empty() ? bag.text("case/path") : restartCase;
      const std::string text = restartCase.empty() ? bag.text("case/text") : fileText(restartCase);
      if (!restartCase.empty() && !std::filesystem::exists(restartCase))
        throw fsi::CaseError(restartCase + ": error: cannot open the case file");
      const fsi::Case c = validated(fsi::parseFullCase(text, path), path);
      if (c.fluid.dimension != bag.int1("case/dimension"))
        throw fsi::CaseError(path + ": error: the case is " + std::to_string(c.fluid.dimension) +
                             "D, the checkpoint " + std::to_string(bag.int1("case/dimension")) +
                             "D");
      runOpt.run.output = std::filesystem::absolute(ck).parent_path().parent_path();
      runOpt.run.case_path = path;
      runOpt.run.case_text = text;
      runOpt.run.petsc_options = bag.text("case/petsc");
      runOpt.resume = &bag;
      sphfsi::app::runCase(c, runOpt);
      return 0;
    } catch (...) {
      return failed(where);
    }
  }
  try {
    fsi::Case c = fsi::loadFullCase(casePath);
    if (spacing > 0.0) c.fluid.numerics.spacing = spacing;
    if (endTime > 0.0) c.fluid.numerics.end_time = endTime;
    c = validated(std::move(c), casePath);
    const sph::CaseParams& params = c.fluid;
    if (*check) {
      // The whole set-up as run makes it (particles, structures, load
      // meshes), reported; nothing is written.
      struct Printer final : fsi::RunObserver {
        void line(const std::string& text) override { fmt::print("{}\n", text); }
      } printer;
      const fsi::Driver setUp(c, fsi::RunOptions{}, &printer);
      setUp.report();
      fmt::print(
          "{}: ok ({}D case '{}', {} fluid block(s), {} wall(s), {} gate(s), {} body(ies), {} "
          "solid(s), {} load mesh(es), {} probe(s){})\n",
          casePath, params.dimension, params.name, params.fluid_blocks.size(), params.walls.size(),
          params.gates.size(), c.bodies.size(), c.solids.size(), c.load_meshes.size(),
          params.probes.size(),
          c.warnings.empty() ? std::string() : fmt::format("; {} warning(s)", c.warnings.size()));
      return 0;
    }
    if (*run) {
      runOpt.run.output = outDir.empty() ? std::filesystem::path("output") / params.name
                                         : std::filesystem::path(outDir);
      runOpt.run.case_path = std::filesystem::absolute(casePath).lexically_normal().string();
      runOpt.run.case_text = fileText(casePath);
      sphfsi::app::runCase(c, runOpt);
      return 0;
    }
    sphfsi::app::benchCase(c, benchOpt);
    return 0;
  } catch (...) {
    return failed(casePath);
  }
}
