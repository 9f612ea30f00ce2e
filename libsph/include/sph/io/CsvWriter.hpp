#pragma once
/// \file CsvWriter.hpp
/// A CSV time series written row by row (flushed, so a running case can be
/// watched): a header `t,<name>...` and one row per call.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace sph::io {

class CsvWriter {
 public:
  /// A new file (an earlier one is replaced).
  CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& columns);
  /// Resumes a file at `bytes()` of an earlier writer of it (a restart):
  /// the rows written after that (by a run killed later) are cut off, and
  /// rows append from there. Throws WriteError when the file is shorter or
  /// its header is not this writer's.
  CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& columns,
            std::uintmax_t resumeAt);
  void row(double t, const std::vector<double>& values);
  /// Cuts the file back to `bytes` (at least the header, at most bytes()),
  /// rows appending from there (a rollback to an earlier length).
  void truncate(std::uintmax_t bytes);
  /// Bytes written to the file so far (header included).
  std::uintmax_t bytes() const { return bytes_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  static std::string header(const std::vector<std::string>& columns);
  std::ofstream out_;
  std::filesystem::path path_;
  std::size_t ncols_;
  std::uintmax_t bytes_ = 0;
};

}  // namespace sph::io
