#pragma once
/// \file LoadsH5.hpp
/// A load history in HDF5: one file, one extendible 2D dataset `loads`
/// (rows = samples, columns as named by the string attribute `columns`,
/// comma-separated, first column `t`), appended during the run and flushed
/// after every row, so a running or crashed case leaves a readable file.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace fsi {

class LoadsH5 {
 public:
  /// A new file (an earlier one is replaced).
  LoadsH5(const std::string& path, const std::vector<std::string>& columns);
  /// Resumes a file an earlier writer left with at least `rows` rows (a
  /// restart): later rows are cut off and appending goes on from there.
  /// Throws sph::io::WriteError when the file is not that writer's.
  LoadsH5(const std::string& path, const std::vector<std::string>& columns, std::uint64_t rows);
  ~LoadsH5();
  LoadsH5(const LoadsH5&) = delete;
  LoadsH5& operator=(const LoadsH5&) = delete;
  /// Appends one row: t, then one value per column after `t`.
  void append(double t, const std::vector<double>& values);
  /// Rows written so far.
  std::uint64_t rows() const;
  /// Cuts the history back to its first `rows` rows (at most rows()).
  void truncate(std::uint64_t rows);
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reads a file LoadsH5 wrote: its column names (`t` first) and rows.
/// Throws fsi::Error naming the file when it is not one.
void readLoadsH5(const std::string& path, std::vector<std::string>& columns,
                 std::vector<std::vector<double>>& rows);

}  // namespace fsi
