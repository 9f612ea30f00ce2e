#pragma once
/// \file Error.hpp
/// The user-error type of libfsi (PETSc failures arrive as fsi::Error too,
/// with PETSc's own message).
#include <stdexcept>
#include <string>

namespace fsi {

class Error : public std::runtime_error {
 public:
  /// What went wrong, for callers that branch on it (the C API's codes).
  enum class Kind {
    Run,      ///< the simulation failed (unstable, PETSc, I/O)
    Input,    ///< a bad case file, mesh or parameter
    Order,    ///< a call out of order (fsi::Participant)
    Size,     ///< a buffer of the wrong size
    Value,    ///< a NaN or infinite input value
    Diverged  ///< a structure's solver did not converge (Newton diverged)
  };
  explicit Error(const std::string& what, Kind kind = Kind::Run)
      : std::runtime_error(what), kind_(kind) {}
  Kind kind() const noexcept { return kind_; }

 private:
  Kind kind_;
};

/// Starts PETSc with the program's arguments if nobody has (so that options
/// such as -structure_ts_type reach the structure solvers); a no-op when
/// PETSc is already initialised. Without this call the first structure
/// object starts PETSc without arguments.
void initialize(int* argc, char*** argv);

/// Adds options to PETSc's database, e.g. "-structure_ts_type rk".
void insertOptions(const std::string& options);

}  // namespace fsi
