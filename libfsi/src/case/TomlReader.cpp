/// \file TomlReader.cpp
#include "TomlReader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <fsi/Case.hpp>
#include <limits>
#include <stdexcept>

namespace fsi {

/// "FILE:LINE:COL", or "FILE" where toml++ has no position.
std::string location(const std::string& file, const toml::source_position& pos) {
  if (pos.line == 0) return file;
  return fmt::format("{}:{}:{}", file, pos.line, pos.column);
}

bool before(const toml::source_position& a, const toml::source_position& b) {
  return a.line < b.line || (a.line == b.line && a.column < b.column);
}

/// `s` with control characters escaped, so that a message stays on one line.
std::string escaped(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
    } else {
      out += c;
    }
  }
  return out;
}

std::string_view typeName(toml::node_type t) {
  switch (t) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

/// Whether `s` is non-empty and made of [A-Za-z0-9_] (and '-' if `dash`).
bool isIdentifier(std::string_view s, bool dash) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [dash](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           (dash && c == '-');
  });
}

namespace {
std::string quotedList(const std::vector<std::string_view>& items) {
  std::string out;
  for (std::string_view s : items) {
    if (!out.empty()) out += ", ";
    out += fmt::format("\"{}\"", s);
  }
  return out;
}

/// The schema section of the table `key` of `parent`: "wall", "body.spring".
std::string sectionOf(const Table& parent, std::string_view key) {
  return parent.section.empty() ? std::string(key) : parent.section + "." + std::string(key);
}
}  // namespace

toml::source_position Table::keyPos(std::string_view key) const {
  auto it = tbl->find(key);
  const toml::source_position pos = it->first.source().begin;
  return pos.line != 0 ? pos : it->second.source().begin;
}

void TomlReader::fail(const toml::source_position& pos, std::string_view msg) const {
  throw CaseError(fmt::format("{}: error: {}", location(file_, pos), msg));
}
void TomlReader::failKey(const toml::node& n, std::string_view key, std::string_view msg) const {
  fail(n.source().begin, fmt::format("key '{}': {}", key, msg));
}
void TomlReader::wrongType(const toml::node& n, std::string_view key,
                           std::string_view expected) const {
  failKey(n, key, fmt::format("expected {}, got {}", expected, typeName(n.type())));
}
void TomlReader::missing(const Table& t, std::string_view key, std::string_view meaning) const {
  // Top-level keys have no enclosing table written in the file.
  const toml::source_position pos =
      (t.tbl != nullptr && !t.path.empty()) ? t.tbl->source().begin : toml::source_position{};
  fail(pos, fmt::format("missing key '{}' ({})", t.keyOf(key), meaning));
}
void TomlReader::forbid(const Table& t, std::string_view key, std::string_view why) const {
  if (t.get(key) != nullptr) fail(t.keyPos(key), fmt::format("key '{}': {}", t.keyOf(key), why));
}

std::string TomlReader::perDimension() const {
  return fmt::format("one per dimension; dimension = {}", dim_);
}

const schema::Key& TomlReader::spec(const Table& t, std::string_view key) const {
  const schema::Section* s = schema::section(t.section);
  const schema::Key* k = s != nullptr ? schema::key(*s, key) : nullptr;
  if (k == nullptr)
    throw std::logic_error(fmt::format("case schema: no key '{}' in '{}'", key, t.section));
  return *k;
}

std::string_view nearestName(std::string_view key, const std::vector<std::string_view>& known) {
  // Optimal string alignment distance (edits, and swaps of neighbours),
  // letter case ignored: a misspelling is within a third of the key's
  // length (at least 1); the first nearest in the schema's order wins.
  auto lower = [](std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
  };
  const std::string a = lower(key);
  std::string_view best;
  std::size_t bestDistance = std::max<std::size_t>(1, a.size() / 3) + 1;
  for (std::string_view candidate : known) {
    const std::string b = lower(candidate);
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i)
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
        d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
        if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
          d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    if (d[a.size()][b.size()] < bestDistance) {
      bestDistance = d[a.size()][b.size()];
      best = candidate;
    }
  }
  return best;
}

void TomlReader::checkKeys(const Table& t) const {
  if (t.tbl == nullptr) return;
  std::vector<std::string_view> known;
  if (t.section.empty()) {
    for (const schema::Section& s : schema::sections())
      if (s.name.find('.') == std::string_view::npos) known.push_back(s.name);
  } else {
    const schema::Section* s = schema::section(t.section);
    if (s == nullptr) throw std::logic_error("case schema: no section '" + t.section + "'");
    for (const schema::Key& k : s->keys) known.push_back(k.name);
  }
  // toml++ iterates in key order; report the first unknown key in file order.
  const toml::key* first = nullptr;
  for (auto&& [k, v] : *t.tbl) {
    if (std::find(known.begin(), known.end(), k.str()) != known.end()) continue;
    if (first == nullptr || before(k.source().begin, first->source().begin)) first = &k;
  }
  if (first == nullptr) return;
  std::string names;
  for (std::string_view s : known) names += fmt::format("{}{}", names.empty() ? "" : ", ", s);
  const std::string_view where = t.path.empty() ? "at top level" : "in ";
  const std::string_view guess = nearestName(first->str(), known);
  fail(t.keyPos(first->str()),
       fmt::format("unknown key '{}' {}{} (known: {}){}", escaped(t.keyOf(first->str())), where,
                   t.path.empty() ? "" : t.title, names,
                   guess.empty() ? "" : fmt::format("; did you mean '{}'?", guess)));
}

Table TomlReader::subTable(const Table& parent, std::string_view key) const {
  Table t{nullptr, parent.keyOf(key), "", sectionOf(parent, key)};
  t.title = fmt::format("[{}]", t.path);
  if (const toml::node* n = parent.get(key)) {
    t.tbl = n->as_table();
    if (t.tbl == nullptr) wrongType(*n, t.path, "a table");
  }
  return t;
}

std::vector<Table> TomlReader::entries(const Table& parent, std::string_view key) const {
  std::vector<Table> out;
  const toml::node* n = parent.get(key);
  if (n == nullptr) return out;
  const std::string name = parent.keyOf(key);
  const toml::array* arr = n->as_array();
  if (arr == nullptr) wrongType(*n, name, fmt::format("an array of tables ([[{}]])", name));
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& e = *arr->get(i);
    const std::string path = fmt::format("{}[{}]", name, i);
    if (!e.is_table()) wrongType(e, path, "a table");
    out.push_back(Table{e.as_table(), path, fmt::format("[[{}]]", name), sectionOf(parent, key)});
  }
  return out;
}

double TomlReader::toNumber(const toml::node& n, std::string_view key) const {
  double v = 0.0;
  if (const auto* i = n.as_integer()) {
    v = static_cast<double>(i->get());
  } else if (const auto* f = n.as_floating_point()) {
    v = f->get();
  } else {
    wrongType(n, key, "a number");
  }
  if (!std::isfinite(v)) failKey(n, key, fmt::format("must be a finite number, got {}", v));
  return v;
}

namespace {
/// ": <the physical reason>" of a fluid parameter's range, or "".
std::string why(const Table& t, std::string_view key) {
  if (t.section.empty()) return "";
  const std::string_view r = sph::paramReason(t.section + "." + std::string(key));
  return r.empty() ? std::string() : ": " + std::string(r);
}
}  // namespace

std::optional<double> TomlReader::number(const Table& t, std::string_view key) const {
  const sph::Range& r = spec(t, key).range;
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  const double v = toNumber(*n, t.keyOf(key));
  if (!r.contains(v))
    failKey(*n, t.keyOf(key), fmt::format("must be {}, got {}{}", r.describe(), v, why(t, key)));
  return v;
}

double TomlReader::requiredNumber(const Table& t, std::string_view key,
                                  std::string_view meaning) const {
  const std::optional<double> v = number(t, key);
  if (!v) missing(t, key, meaning);
  return *v;
}

std::optional<std::int64_t> TomlReader::integer(const Table& t, std::string_view key) const {
  const sph::Range& r = spec(t, key).range;
  // The bounds as integers; an infinite one (kNonNegative) is no bound. (Its
  // conversion was undefined behaviour: on x86-64 it gave INT64_MIN, so that
  // every [run] checkpoint_steps was refused.)
  auto bound = [](double x) {
    if (x >= 0x1p63) return std::numeric_limits<std::int64_t>::max();
    if (x <= -0x1p63) return std::numeric_limits<std::int64_t>::min();
    return static_cast<std::int64_t>(x);
  };
  const std::int64_t lo = bound(r.lo), hi = bound(r.hi);
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  const auto* i = n->as_integer();
  if (i == nullptr) wrongType(*n, t.keyOf(key), "an integer");
  const std::int64_t v = i->get();
  if (v < lo || v > hi) {
    const std::string range =
        ((hi == INT_MAX || hi == std::numeric_limits<std::int64_t>::max()) && v < lo)
            ? fmt::format(">= {}", lo)
            : fmt::format("in [{}, {}]", lo, hi);
    failKey(*n, t.keyOf(key), fmt::format("must be {}, got {}{}", range, v, why(t, key)));
  }
  return v;
}

int TomlReader::integerOr(const Table& t, std::string_view key) const {
  const std::optional<std::int64_t> v = integer(t, key);  // in the key's range
  if (v && (*v > INT_MAX || *v < INT_MIN)) {
    const sph::Range& r = spec(t, key).range;
    failKey(*t.get(key), t.keyOf(key),
            fmt::format("must be in [{}, {}], got {}", std::max(r.lo, double(INT_MIN)),
                        std::min(r.hi, double(INT_MAX)), *v));
  }
  return static_cast<int>(v.value_or(std::int64_t(spec(t, key).number())));
}

std::optional<bool> TomlReader::boolean(const Table& t, std::string_view key) const {
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  const auto* b = n->as_boolean();
  if (b == nullptr) wrongType(*n, t.keyOf(key), "a boolean");
  return b->get();
}

std::optional<std::string> TomlReader::string(const Table& t, std::string_view key) const {
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  const auto* s = n->as_string();
  if (s == nullptr) wrongType(*n, t.keyOf(key), "a string");
  return s->get();
}

std::string TomlReader::uniqueName(const Table& t, std::string_view meaning,
                                   const std::vector<std::string>& taken, std::string_view what,
                                   std::string_view note) const {
  const auto name = string(t, "name");
  if (!name) missing(t, "name", meaning);
  if (!isIdentifier(*name, false))
    failKey(*t.get("name"), t.keyOf("name"), "must be made of letters, digits and '_'");
  for (const std::string& other : taken)
    if (other == *name)
      failKey(*t.get("name"), t.keyOf("name"),
              fmt::format("duplicate {} \"{}\"{}", what, *name, note));
  return *name;
}

std::optional<std::size_t> TomlReader::choice(const Table& t, std::string_view key) const {
  const std::vector<std::string_view>& options = spec(t, key).choices;
  const std::optional<std::string> s = string(t, key);
  if (!s) return std::nullopt;
  const auto it = std::find(options.begin(), options.end(), *s);
  if (it == options.end()) {
    failKey(*t.get(key), t.keyOf(key),
            fmt::format("must be {}{}, got \"{}\"", options.size() == 2 ? "" : "one of ",
                        options.size() == 2 ? fmt::format("\"{}\" or \"{}\"", *options.begin(),
                                                          *(options.begin() + 1))
                                            : quotedList(options),
                        escaped(*s)));
  }
  return static_cast<std::size_t>(it - options.begin());
}

std::size_t TomlReader::choiceOr(const Table& t, std::string_view key) const {
  if (const auto c = choice(t, key)) return *c;
  const schema::Key& k = spec(t, key);
  const auto it = std::find(k.choices.begin(), k.choices.end(), k.dflt);
  if (it == k.choices.end())
    throw std::logic_error(fmt::format("case schema: key '{}' has no default option", key));
  return static_cast<std::size_t>(it - k.choices.begin());
}

std::optional<std::array<double, 3>> TomlReader::vector(const Table& t, std::string_view key,
                                                        std::size_t n,
                                                        std::string_view what) const {
  const toml::node* node = t.get(key);
  if (node == nullptr) return std::nullopt;
  const std::string name = t.keyOf(key);
  const toml::array* arr = node->as_array();
  if (arr == nullptr) wrongType(*node, name, fmt::format("an array of numbers ({})", what));
  std::array<double, 3> v{};
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const double x = toNumber(*arr->get(i), fmt::format("{}[{}]", name, i));
    if (i < v.size()) v[i] = x;
  }
  if (arr->size() != n) {
    failKey(
        *node, name,
        fmt::format("must have {} number{} ({}), got {}", n, n == 1 ? "" : "s", what, arr->size()));
  }
  return v;
}

std::array<double, 3> TomlReader::requiredVector(const Table& t, std::string_view key,
                                                 std::size_t n, std::string_view what,
                                                 std::string_view meaning) const {
  const auto v = vector(t, key, n, what);
  if (!v) missing(t, key, fmt::format("{}, {}", meaning, what));
  return *v;
}

sph::Box TomlReader::box(const Table& t) const {
  const auto d = static_cast<std::size_t>(dim_);
  sph::Box b;
  b.min = requiredVector(t, "min", d, perDimension(), "lower corner of the box");
  b.max = requiredVector(t, "max", d, perDimension(), "upper corner of the box");
  for (std::size_t i = 0; i < d; ++i) {
    if (!(b.min[i] < b.max[i])) {
      failKey(*t.get("max"), t.keyOf("max"),
              fmt::format("must be greater than min in every component, got max[{}] = {} <= "
                          "min[{}] = {}",
                          i, b.max[i], i, b.min[i]));
    }
  }
  return b;
}

std::vector<std::string> TomlReader::strings(const Table& t, std::string_view key) const {
  std::vector<std::string> out;
  const toml::node* n = t.get(key);
  if (n == nullptr) return out;
  const auto* arr = n->as_array();
  if (arr == nullptr) wrongType(*n, t.keyOf(key), "an array of strings");
  for (const toml::node& e : *arr) {
    const auto* s = e.as_string();
    if (s == nullptr) wrongType(e, t.keyOf(key), "a string");
    out.push_back(s->get());
  }
  return out;
}

}  // namespace fsi
