#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <sph/Error.hpp>
#include <sph/io/CsvWriter.hpp>
#include <sph/io/WriteGuard.hpp>
#include <sph/io/detail/FaultHooks.hpp>

namespace sph::io {

std::string CsvWriter::header(const std::vector<std::string>& columns) {
  std::string h = "t";
  for (const auto& c : columns) h += "," + c;
  return h + "\n";
}

CsvWriter::CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& columns)
    : path_(path), ncols_(columns.size()) {
  beforeWrite(path_);
  errno = 0;
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) throwWriteError(path_, "cannot open it");
  const std::string h = header(columns);
  out_ << h;
  out_.flush();
  if (!out_) throwWriteError(path_, "");
  bytes_ = h.size();
}

CsvWriter::CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& columns,
                     std::uintmax_t resumeAt)
    : path_(path), ncols_(columns.size()), bytes_(resumeAt) {
  const std::string h = header(columns);
  std::string head(h.size(), '\0');
  {
    std::ifstream in(path, std::ios::binary);
    if (!in.read(head.data(), static_cast<std::streamsize>(head.size())) || head != h)
      throw WriteError("cannot resume " + path.string() +
                       ": it is missing, or its columns are not this case's");
  }
  std::error_code ec;
  if (std::filesystem::file_size(path, ec) < resumeAt || ec || resumeAt < h.size())
    throw WriteError("cannot resume " + path.string() + ": it is shorter than the checkpoint's " +
                     std::to_string(resumeAt) + " bytes");
  std::filesystem::resize_file(path, resumeAt, ec);
  if (ec) throw WriteError("cannot resume " + path.string() + ": " + ec.message());
  out_.open(path, std::ios::binary | std::ios::app);
  if (!out_) throwWriteError(path_, "cannot open it");
}

void CsvWriter::row(double t, const std::vector<double>& values) {
  if (values.size() != ncols_) throw Error("CSV " + path_.string() + ": wrong number of values");
  std::string line = fmt::format("{:.9g}", t);
  for (double v : values) line += std::isnan(v) ? std::string(",nan") : fmt::format(",{:.9g}", v);
  line += '\n';
  beforeWrite(path_);
  errno = 0;
  out_ << line;
  out_.flush();
  if (!out_) throwWriteError(path_, "");
  bytes_ += line.size();
}

void CsvWriter::truncate(std::uintmax_t bytes) {
  if (bytes == bytes_) return;
  if (bytes > bytes_) throw Error("CSV " + path_.string() + ": cannot truncate beyond its end");
  out_.close();
  std::error_code ec;
  std::filesystem::resize_file(path_, bytes, ec);
  if (ec) throw WriteError("cannot cut " + path_.string() + " back: " + ec.message());
  errno = 0;
  out_.open(path_, std::ios::binary | std::ios::app);
  if (!out_) throwWriteError(path_, "cannot open it");
  bytes_ = bytes;
}

}  // namespace sph::io
