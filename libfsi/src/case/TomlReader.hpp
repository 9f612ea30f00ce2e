#pragma once
/// \file TomlReader.hpp
/// Typed access to the tables of a TOML case file, checked against the
/// case schema (CaseSchema.hpp): the keys a section may hold, the range and
/// default of each number, the options of each choice. Every failure is a
/// CaseError "FILE:LINE:COL: error: key 'K': ..." at the offending value.
#include <toml++/toml.h>

#include <array>
#include <cstdint>
#include <fsi/CaseSchema.hpp>
#include <optional>
#include <sph/Params.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace fsi {

/// The known name a misspelt `key` most likely meant (within a third of its
/// length in edits, letter case ignored), or "" when none is that near.
std::string_view nearestName(std::string_view key, const std::vector<std::string_view>& known);

/// "FILE:LINE:COL", or "FILE" where toml++ has no position.
std::string location(const std::string& file, const toml::source_position& pos);
/// Whether position a comes before b in the file.
bool before(const toml::source_position& a, const toml::source_position& b);
/// `s` with control characters escaped, so that a message stays on one line.
std::string escaped(std::string_view s);
/// Whether `s` is non-empty and made of [A-Za-z0-9_] (and '-' if `dash`).
bool isIdentifier(std::string_view s, bool dash);

/// A table of the case file together with its names in messages and its
/// section of the schema.
struct Table {
  const toml::table* tbl = nullptr;  ///< null: the (optional) table is absent
  std::string path;                  ///< key prefix: "" (top level), "numerics", "wall[2]"
  std::string title;                 ///< "top level", "[numerics]", "[[wall]]"
  std::string section;               ///< schema section: "" (top level), "wall", "body.spring"

  [[nodiscard]] const toml::node* get(std::string_view key) const {
    return tbl != nullptr ? tbl->get(key) : nullptr;
  }
  [[nodiscard]] std::string keyOf(std::string_view key) const {
    return path.empty() ? std::string(key) : path + "." + std::string(key);
  }
  /// Where the key itself (not its value) is written.
  [[nodiscard]] toml::source_position keyPos(std::string_view key) const;
};

class TomlReader {
 public:
  explicit TomlReader(const std::string& file) : file_(file) {}

 protected:
  // ---- errors ----
  [[noreturn]] void fail(const toml::source_position& pos, std::string_view msg) const;
  [[noreturn]] void failKey(const toml::node& n, std::string_view key, std::string_view msg) const;
  [[noreturn]] void wrongType(const toml::node& n, std::string_view key,
                              std::string_view expected) const;
  [[noreturn]] void missing(const Table& t, std::string_view key, std::string_view meaning) const;
  /// `key` may not be given here; `why` completes "key 'K': ...".
  void forbid(const Table& t, std::string_view key, std::string_view why) const;

  // ---- structure ----
  /// Fails on the first key (in file order) that t's schema section lacks.
  void checkKeys(const Table& t) const;
  Table subTable(const Table& parent, std::string_view key) const;
  std::vector<Table> entries(const Table& parent, std::string_view key) const;
  /// The schema's entry for a key of t (a program error if it has none).
  const schema::Key& spec(const Table& t, std::string_view key) const;

  // ---- values: ranges, defaults and options from the schema ----
  double toNumber(const toml::node& n, std::string_view key) const;
  std::optional<double> number(const Table& t, std::string_view key) const;
  double numberOr(const Table& t, std::string_view key) const {
    return number(t, key).value_or(spec(t, key).number());
  }
  double requiredNumber(const Table& t, std::string_view key, std::string_view meaning) const;
  std::optional<std::int64_t> integer(const Table& t, std::string_view key) const;
  /// The key's integer (or its default) for an `int` field: a value beyond
  /// int is an error, not a truncation.
  int integerOr(const Table& t, std::string_view key) const;
  std::optional<bool> boolean(const Table& t, std::string_view key) const;
  bool booleanOr(const Table& t, std::string_view key) const {
    return boolean(t, key).value_or(spec(t, key).dflt == "true");
  }
  std::optional<std::string> string(const Table& t, std::string_view key) const;
  /// An array of strings (empty when the key is absent).
  std::vector<std::string> strings(const Table& t, std::string_view key) const;
  /// Key `name` of t: required (`meaning` completes the message), made of
  /// [A-Za-z0-9_], and none of `taken` (else "duplicate <what> \"NAME\"<note>").
  std::string uniqueName(const Table& t, std::string_view meaning,
                         const std::vector<std::string>& taken, std::string_view what,
                         std::string_view note = {}) const;
  /// Index of the value among the key's options, which are listed in the
  /// message otherwise.
  std::optional<std::size_t> choice(const Table& t, std::string_view key) const;
  /// The same, the default's index when absent.
  std::size_t choiceOr(const Table& t, std::string_view key) const;
  /// An array of exactly `n` numbers; `what` explains `n` in the message.
  std::optional<std::array<double, 3>> vector(const Table& t, std::string_view key, std::size_t n,
                                              std::string_view what) const;
  std::array<double, 3> requiredVector(const Table& t, std::string_view key, std::size_t n,
                                       std::string_view what, std::string_view meaning) const;
  /// Keys min and max, min below max in every component.
  sph::Box box(const Table& t) const;

  [[nodiscard]] std::string perDimension() const;

  const std::string& file_;
  int dim_ = 2;
};

}  // namespace fsi
