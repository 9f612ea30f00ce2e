#include <fmt/format.h>

#include <cmath>
#include <sph/Error.hpp>
#include <sph/io/CsvWriter.hpp>

namespace sph::io {

CsvWriter::CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& columns)
    : out_(path), path_(path), ncols_(columns.size()) {
  if (!out_) throw Error("cannot write " + path.string());
  out_ << "t";
  for (const auto& c : columns) out_ << ',' << c;
  out_ << '\n';
  out_.flush();
}

void CsvWriter::row(double t, const std::vector<double>& values) {
  if (values.size() != ncols_) throw Error("CSV " + path_.string() + ": wrong number of values");
  std::string line = fmt::format("{:.9g}", t);
  for (double v : values) line += std::isnan(v) ? std::string(",nan") : fmt::format(",{:.9g}", v);
  out_ << line << '\n';
  out_.flush();
  if (!out_) throw Error("error writing " + path_.string());
}

}  // namespace sph::io
