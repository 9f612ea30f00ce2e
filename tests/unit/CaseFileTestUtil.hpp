#pragma once
// Shared by the case-file reader's tests: a minimal case, text edits, and
// the message and position of the error a text raises.
#include <gtest/gtest.h>

#include <fsi/Case.hpp>
#include <string>
#include <string_view>

namespace casetest {

using fsi::CaseError;
using fsi::loadCase;
using fsi::parseCase;

inline constexpr std::string_view kMinimal2D = R"([case]
name = "base"
dimension = 2

[fluid]
sound_speed = 20.0

[numerics]
spacing = 0.02
end_time = 1.0

[[fluid_block]]
min = [0.0, 0.0]
max = [1.0, 0.5]
)";

inline constexpr const char* kFile = "t.toml";

/// `text` with the first occurrence of `from` replaced by `to` (which must exist).
inline std::string replaced(std::string_view text, std::string_view from, std::string_view to) {
  std::string s(text);
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << "test bug: '" << from << "' not in the text";
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

/// `text` plus `extra` at its end.
inline std::string appended(std::string_view text, std::string_view extra) {
  return std::string(text) + std::string(extra);
}

/// 1-based line of the first occurrence of `what` in `text` (0 if absent).
inline int lineOf(std::string_view text, std::string_view what) {
  const auto pos = text.find(what);
  if (pos == std::string_view::npos) return 0;
  int line = 1;
  for (std::size_t i = 0; i < pos; ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

/// "t.toml:LINE:" with the line of `what`.
inline std::string at(std::string_view text, std::string_view what) {
  return std::string(kFile) + ":" + std::to_string(lineOf(text, what)) + ":";
}

/// The message of the CaseError thrown by parsing `text` ("" and a failure if none).
inline std::string errorOf(const std::string& text) {
  try {
    parseCase(text, kFile);
  } catch (const CaseError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a CaseError: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

#define EXPECT_CONTAINS(haystack, needle)                          \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) \
      << "  message: " << (haystack) << "\n  lacks:   " << (needle)

}  // namespace casetest
