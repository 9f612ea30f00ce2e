#pragma once
/// \file StateBag.hpp
/// A checkpoint's contents: named arrays of numbers and named texts, which
/// each part of a run (fluid, structures, coupler, outputs) fills with its
/// own state under its own prefix ("fluid/x0", "structure/2/state",
/// "run/next_frame"). Kept in memory (the last good state of a run) or
/// written to an HDF5 file, one dataset per name (the prefixes become
/// groups), through a temporary file renamed when complete: a checkpoint
/// file is whole or absent.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace fsi {

struct StateBag {
  std::map<std::string, std::vector<double>> reals;
  std::map<std::string, std::vector<std::int64_t>> ints;
  std::map<std::string, std::string> texts;

  void put(const std::string& name, std::vector<double> v) { reals[name] = std::move(v); }
  void putInts(const std::string& name, std::vector<std::int64_t> v) { ints[name] = std::move(v); }
  void putText(const std::string& name, std::string s) { texts[name] = std::move(s); }
  void putReal(const std::string& name, double x) { reals[name] = {x}; }
  void putInt(const std::string& name, std::int64_t x) { ints[name] = {x}; }

  /// The entry; throws fsi::Error (kind Input) naming it when it is
  /// missing, or, with `size` given, when it has another length.
  const std::vector<double>& real(const std::string& name, std::size_t size = npos) const;
  const std::vector<std::int64_t>& integers(const std::string& name, std::size_t size = npos) const;
  const std::string& text(const std::string& name) const;
  double real1(const std::string& name) const { return real(name, 1)[0]; }
  std::int64_t int1(const std::string& name) const { return integers(name, 1)[0]; }
  bool has(const std::string& name) const {
    return reals.count(name) || ints.count(name) || texts.count(name);
  }
  /// Bytes of the numbers and texts held.
  std::size_t bytes() const;

  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  /// Where the bag came from, for messages ("checkpoint FILE").
  std::string source = "checkpoint";
};

/// Writes the bag to `path` as HDF5: to `path`.tmp, flushed to the disk
/// (fsync), then renamed over `path`. On any failure (a full disk) the
/// temporary file is removed, an earlier file at `path` is left as it
/// was, and fsi::Error is thrown naming the file and the system's reason.
void writeStateBag(const StateBag& bag, const std::string& path);

/// Reads a file writeStateBag() wrote; throws fsi::Error (kind Input)
/// naming the file when it is not one.
StateBag readStateBag(const std::string& path);

}  // namespace fsi
