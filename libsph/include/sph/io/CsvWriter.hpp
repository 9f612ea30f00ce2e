#pragma once
/// \file CsvWriter.hpp
/// A CSV time series written row by row (flushed, so a running case can be
/// watched): a header `t,<name>...` and one row per call.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace sph::io {

class CsvWriter {
 public:
  CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& columns);
  void row(double t, const std::vector<double>& values);

 private:
  std::ofstream out_;
  std::filesystem::path path_;
  std::size_t ncols_;
};

}  // namespace sph::io
