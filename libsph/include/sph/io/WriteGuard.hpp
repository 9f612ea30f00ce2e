#pragma once
/// \file WriteGuard.hpp
/// Output that could not be written (a full disk, a folder without write
/// permission).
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

/// WriteError for `path` with the reason in errno (or `what` when errno is 0).
[[noreturn]] void throwWriteError(const std::filesystem::path& path, const std::string& what);

}  // namespace sph::io
