#pragma once
/// \file WriteGuard.hpp
/// Output that could not be written (a full disk, a folder without write
/// permission), and the test hook that simulates it.
#include <filesystem>
#include <sph/Error.hpp>
#include <string>

namespace sph::io {

/// An output file could not be written; what() names the file and the
/// system's reason. A run stops on it with its own exit code.
class WriteError : public Error {
 public:
  explicit WriteError(const std::string& what) : Error(what) {}
};

/// Called by every writer before it writes to `path` (a row, a frame, a
/// checkpoint). Test hook: with the environment variable
/// SPHFSI_FAULT_WRITES_AFTER=N, the first N calls pass and every later one
/// throws WriteError as a full disk would (ENOSPC), so that a test can
/// show what a run does when the disk fills. Without it, a no-op.
void beforeWrite(const std::filesystem::path& path);

/// Test hook: with SPHFSI_FAULT_NAN_AT_STEP=N in the environment, the step
/// that ends as step N sets the velocity of the first fluid particle to NaN
/// (Simulation::endStep), so that a test can show the run's NaN check;
/// -1 without it.
long faultNanStep();

/// WriteError for `path` with the reason in errno (or `what` when errno is 0).
[[noreturn]] void throwWriteError(const std::filesystem::path& path, const std::string& what);

}  // namespace sph::io
