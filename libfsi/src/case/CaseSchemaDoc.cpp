/// \file CaseSchemaDoc.cpp
/// docs/case-files.md from the case schema.
#include <fmt/format.h>

#include <climits>
#include <fsi/CaseSchema.hpp>
#include <limits>

namespace fsi::schema {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string typeText(const Key& k) {
  auto range = [&](std::string_view what) {
    const bool any = k.range.lo == -kInf && k.range.hi == kInf;
    return any ? std::string(what) : fmt::format("{} {}", what, k.range.describe());
  };
  switch (k.type) {
    case Type::String:
      return "string";
    case Type::Integer:
      if (k.range.hi == INT_MAX) return fmt::format("integer >= {}", k.range.lo);
      return range("integer");
    case Type::Number:
      return range("number");
    case Type::Boolean:
      return "boolean";
    case Type::Choice: {
      std::string out;
      for (std::string_view c : k.choices)
        out += fmt::format("{}`\"{}\"`", out.empty() ? "" : ", ", c);
      return out;
    }
    case Type::Vector:
      return fmt::format("{} numbers", k.count);
    case Type::Strings:
      return "array of strings";
    case Type::Table:
      return "table";
    case Type::Tables:
      return "array of tables";
  }
  return "";
}

}  // namespace

std::string markdown() {
  std::string out = fmt::format(
      "# Case files\n\n<!-- Generated from apps/CaseSchema.cpp by build/apps/sphfsi-case-doc; "
      "edit that file and regenerate: a test fails when this page differs. -->\n\n{}\n",
      intro());
  for (const Section& s : sections()) {
    const bool sub = s.name.find('.') != std::string_view::npos;
    out += fmt::format("\n{} `{}{}{}`", sub ? "###" : "##", s.array ? "[[" : "[", s.name,
                       s.array ? "]]" : "]");
    if (!s.presence.empty()) out += fmt::format(" ({})", s.presence);
    if (!s.summary.empty()) out += fmt::format(": {}", s.summary);
    out += "\n| key | type | default | unit | meaning |\n|---|---|---|---|---|\n";
    for (const Key& k : s.keys) {
      std::string dflt = k.required ? "required" : k.dflt.empty() ? "—" : std::string(k.dflt);
      if (k.type == Type::Choice && !k.dflt.empty()) dflt = fmt::format("`\"{}\"`", k.dflt);
      out += fmt::format("| `{}` | {} | {} | {} | {} |\n", k.name, typeText(k), dflt,
                         k.unit.empty() ? "" : k.unit, k.meaning);
    }
    if (!s.notes.empty()) out += fmt::format("\n{}\n", s.notes);
  }
  return out;
}

}  // namespace fsi::schema
