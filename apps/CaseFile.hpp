#pragma once
#include <sph/Params.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
namespace sphfsi::app {
/// A user error in a case file; what() is the full message, ready to print.
class CaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// Reads and validates a case file; throws CaseError (also if the file cannot be opened).
sph::CaseParams loadCase(const std::string& path);
/// Same, from text; `source` is the name used in messages.
sph::CaseParams parseCase(std::string_view text, const std::string& source);
}  // namespace sphfsi::app
