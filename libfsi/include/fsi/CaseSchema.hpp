#pragma once
/// \file CaseSchema.hpp
/// The case file's schema: one declarative table per section, each key with
/// its type, range, default, unit and meaning. The reader (CaseFile.cpp)
/// takes from it the keys a section may hold, each number's range and
/// default and each choice's options; docs/case-files.md is generated from
/// it (`sphfsi-case-doc`), and a test fails when the checked-in page
/// differs. The ranges of the fluid's parameters are sph::paramRanges()'s,
/// the library's one table of them.
#include <array>
#include <optional>
#include <sph/Params.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace fsi::schema {

enum class Type {
  String,
  Integer,  ///< in `range`
  Number,   ///< finite, in `range`
  Boolean,
  Choice,   ///< one of the strings `choices`
  Vector,   ///< an array of numbers; `count` says how many
  Strings,  ///< an array of strings
  Table,    ///< a sub-table [name] (a section of its own)
  Tables    ///< an array of tables [[name]] (a section of its own)
};

struct Key {
  std::string_view name;
  Type type;
  /// As the page shows it, and for numbers, booleans and choices the value
  /// taken when the key is absent; "" where there is none (then `required`
  /// or a condition in `meaning` says what happens).
  std::string_view dflt;
  std::string_view unit;     ///< "" when none
  std::string_view meaning;  ///< Markdown
  sph::Range range{};        ///< Integer and Number
  std::vector<std::string_view> choices{};
  bool required = false;
  std::string_view count{};  ///< Vector: "`dimension`", "`dimension` − 1"

  /// The default as a number (Number, Integer); requires one.
  double number() const;
};

struct Section {
  std::string_view name;      ///< "fluid", "wall", "body.spring"
  bool array;                 ///< [[name]] rather than [name]
  std::string_view presence;  ///< "required", "one or more", "zero or more", "" (optional)
  std::string_view summary;   ///< after the heading's name, "" for none
  std::vector<Key> keys;
  std::string_view notes;  ///< Markdown after the key table
};

/// A rigid body's degrees of freedom as the case file names them, in the
/// order of fsi::Dof's index: translations x, y, z, rotations about them.
inline constexpr std::array<std::string_view, 6> kDofNames{"x", "y", "z", "rx", "ry", "rz"};

/// Every section, in the page's order; the top-level keys are the names of
/// the sections without a dot.
const std::vector<Section>& sections();
/// The section named `name` ("" for none: the top level is not a section).
const Section* section(std::string_view name);
/// The key `key` of section `s`; nullptr if it has none.
const Key* key(const Section& s, std::string_view key);

/// The page's opening paragraphs.
std::string_view intro();
/// docs/case-files.md (CaseSchemaDoc.cpp).
std::string markdown();

}  // namespace fsi::schema
