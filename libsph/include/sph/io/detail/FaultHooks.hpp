#pragma once
/// \file FaultHooks.hpp
/// The test hooks of the writers and the step (internal to the project:
/// not installed, cmake/Install.cmake leaves sph/io/detail out). They let
/// the tests show what a run does on a full disk or a NaN; without their
/// environment variables they do nothing.
#include <filesystem>

namespace sph::io {

/// Called by every writer before it writes to `path` (a row, a frame, a
/// checkpoint). Test hook: with the environment variable
/// SPHFSI_FAULT_WRITES_AFTER=N, the first N calls pass and every later one
/// throws WriteError as a full disk would (ENOSPC), so that a test can
/// show what a run does when the disk fills. With
/// SPHFSI_FAULT_WRITE_MATCHING=TEXT every write to a path holding TEXT
/// fails so (one file of a run's, say). Without either, a no-op.
void beforeWrite(const std::filesystem::path& path);

/// Test hook: with SPHFSI_FAULT_NAN_AT_STEP=N in the environment, the step
/// that ends as step N sets the velocity of the first fluid particle to NaN
/// (Simulation::endStep), so that a test can show the run's NaN check;
/// -1 without it.
long faultNanStep();

}  // namespace sph::io
