#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <fsi/Error.hpp>
#include <fsi/StructuralMesh.hpp>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>

#include "GmshCheck.hpp"

namespace fsi {

namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

/// Comma-separated fields (an .inp data line).
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(trim(f));
  if (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

struct Fail {
  std::string path;
  [[noreturn]] void operator()(std::size_t line, const std::string& what) const {
    throw Error(path + ":" + std::to_string(line) + ": error: " + what);
  }
};

/// The element type of an .inp TYPE, or false.
bool inpType(const std::string& t, int dim, ElementType& out) {
  static const std::map<std::string, ElementType> two{
      {"CPS3", ElementType::Tri3},   {"CPE3", ElementType::Tri3},  {"CPS6", ElementType::Tri6},
      {"CPE6", ElementType::Tri6},   {"CPS4", ElementType::Quad4}, {"CPE4", ElementType::Quad4},
      {"CPS4R", ElementType::Quad4}, {"CPE4R", ElementType::Quad4}};
  static const std::map<std::string, ElementType> three{{"C3D4", ElementType::Tet4},
                                                        {"C3D10", ElementType::Tet10},
                                                        {"C3D8", ElementType::Hex8},
                                                        {"C3D8R", ElementType::Hex8},
                                                        {"C3D8I", ElementType::Hex8}};
  const auto& m = dim == 2 ? two : three;
  const auto it = m.find(t);
  if (it == m.end()) return false;
  out = it->second;
  return true;
}

/// Node ids -> indices, and the elements' connectivity in indices.
struct Builder {
  StructuralMesh m;
  std::unordered_map<std::int64_t, std::size_t> index;
  std::vector<std::int64_t> elementIds;  ///< node ids, elementNodes(type) each
  std::vector<std::size_t> elementLine;  ///< the line of each of elementIds
  bool typed = false;

  void node(std::int64_t id, const Vec3& x, std::size_t line, const Fail& fail) {
    if (!index.emplace(id, m.nodes.size()).second)
      fail(line, "node " + std::to_string(id) + " is defined twice");
    m.ids.push_back(id);
    m.nodes.push_back(x);
  }
  void setType(ElementType t, std::size_t line, const Fail& fail) {
    if (typed && t != m.type)
      fail(line, std::string("a second element type (") + elementName(t) + " after " +
                     elementName(m.type) + "): the loads mesh takes one type");
    m.type = t;
    typed = true;
  }
  void finish(const Fail& fail) {
    if (!typed || elementIds.empty()) fail(0, "no elements of dimension " + std::to_string(m.dim));
    for (std::size_t i = 0; i < elementIds.size(); ++i)
      m.connectivity.push_back(nodeIndex(i, fail));
  }
  std::size_t nodeIndex(std::size_t i, const Fail& fail) const {
    const auto it = index.find(elementIds[i]);
    if (it == index.end())
      fail(elementLine[i], "an element names node " + std::to_string(elementIds[i]) +
                               ", which no node block defines");
    return it->second;
  }
};

StructuralMesh readInp(std::istream& in, const std::string& path, int dim) {
  const Fail fail{path};
  Builder b;
  b.m.dim = dim;
  enum class Block { None, Node, Element, Skip } block = Block::None;
  std::string raw;
  std::size_t lineNo = 0;
  std::vector<std::string> pending;  // an element's entries over continuation lines
  std::size_t per = 0, pendingLine = 0;
  auto unfinished = [&]() {
    fail(pendingLine, "an element line has " + std::to_string(pending.size() - 1) +
                          " nodes; its type has " + std::to_string(per));
  };
  while (std::getline(in, raw)) {
    ++lineNo;
    const std::string line = trim(raw);
    if (line.empty() || line.rfind("**", 0) == 0) continue;
    if (line[0] == '*') {
      if (!pending.empty()) unfinished();
      const std::vector<std::string> f = fields(upper(line));
      if (f[0] == "*NODE") {
        block = Block::Node;
      } else if (f[0] == "*ELEMENT") {
        std::string type;
        for (const std::string& p : f)
          if (p.rfind("TYPE=", 0) == 0) type = trim(p.substr(5));
        ElementType t{};
        if (inpType(type, dim, t)) {
          b.setType(t, lineNo, fail);
          per = static_cast<std::size_t>(elementNodes(t));
          block = Block::Element;
        } else {
          block = Block::Skip;  // another dimension's elements, or springs, masses...
          if (type.rfind(dim == 2 ? "CP" : "C3D", 0) == 0)
            fail(lineNo,
                 "element type " + type + " is not supported (" +
                     (dim == 2 ? "CPS3/CPE3, CPS6/CPE6, CPS4/CPE4[R]" : "C3D4, C3D10, C3D8[R|I]") +
                     ")");
        }
      } else {
        block = Block::Skip;
      }
      continue;
    }
    if (block == Block::Node) {
      const std::vector<std::string> f = fields(line);
      if (f.size() < static_cast<std::size_t>(dim) + 1)
        fail(lineNo, "a node line needs its number and " + std::to_string(dim) + " coordinates");
      Vec3 x{};
      try {
        for (int d = 0; d < dim; ++d) x[d] = std::stod(f[static_cast<std::size_t>(d) + 1]);
        b.node(std::stoll(f[0]), x, lineNo, fail);
      } catch (const std::logic_error&) {
        fail(lineNo, "a node line must be numbers: \"" + line + "\"");
      }
    } else if (block == Block::Element) {
      if (pending.empty()) pendingLine = lineNo;
      for (const std::string& e : fields(line)) pending.push_back(e);
      if (pending.size() < per + 1) continue;  // continued on the next line
      if (pending.size() > per + 1)
        fail(lineNo, "an element line has " + std::to_string(pending.size() - 1) +
                         " nodes; its type has " + std::to_string(per));
      try {
        for (std::size_t j = 1; j <= per; ++j) {
          b.elementIds.push_back(std::stoll(pending[j]));
          b.elementLine.push_back(pendingLine);
        }
      } catch (const std::logic_error&) {
        fail(lineNo, "an element line must be numbers");
      }
      pending.clear();
    }
  }
  if (!pending.empty()) unfinished();
  b.finish(fail);
  return b.m;
}

/// The nodes of an element of Gmsh type `type` (0: a type this table lacks).
std::size_t gmshNodes(std::int64_t type) {
  static const std::map<std::int64_t, std::size_t> nodes{
      {1, 2},  {2, 3},  {3, 4},   {4, 4},   {5, 8},   {6, 6},   {7, 5},
      {8, 3},  {9, 6},  {10, 9},  {11, 10}, {12, 27}, {13, 18}, {14, 14},
      {15, 1}, {16, 8}, {17, 20}, {18, 15}, {19, 13}};
  const auto it = nodes.find(type);
  return it == nodes.end() ? 0 : it->second;
}

/// Reads the elements of dimension `dim` of a Gmsh file; with dim = 0, only
/// checks the file (checkGmsh): the elements of every dimension.
StructuralMesh readMsh(std::istream& in, const std::string& path, int dim) {
  const Fail fail{path};
  const bool check = dim == 0;
  Builder b;
  b.m.dim = dim;
  std::string line;
  std::size_t lineNo = 0;
  auto next = [&]() -> std::string {
    if (!std::getline(in, line)) fail(lineNo, "the file ends inside a section");
    ++lineNo;
    return trim(line);
  };
  // A section's end marker, right after the entries its counts announce
  // (PETSc's reader reads by the counts: with a count that does not match,
  // it read other sections' numbers as counts and sizes, and allocated
  // gigabytes for one such file, the mesh fuzz target's).
  auto endOf = [&](const char* marker) {
    if (next() != marker)
      fail(lineNo, std::string("expected ") + marker + ": the section holds other entries than " +
                       "its counts say");
  };
  // The whole numbers of a line (a count, tags, an element's nodes).
  auto integers = [&](const std::string& s) {
    std::istringstream ss(s);
    std::vector<std::int64_t> out;
    for (std::string t; ss >> t;) {
      std::int64_t v = 0;
      const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      if (ec != std::errc() || end != t.data() + t.size())
        fail(lineNo, "expected whole numbers, got \"" + t + "\"");
      out.push_back(v);
    }
    return out;
  };
  // The `k`th number of a line, at least `lo`.
  auto field = [&](const std::vector<std::int64_t>& v, std::size_t k, std::int64_t lo,
                   const char* what) {
    if (v.size() <= k) fail(lineNo, std::string("a line without its ") + what);
    if (v[k] < lo) fail(lineNo, std::string(what) + " " + std::to_string(v[k]) + " is negative");
    return v[k];
  };
  auto count = [&](const std::vector<std::int64_t>& v, std::size_t k, const char* what) {
    return static_cast<std::size_t>(field(v, k, 0, what));
  };
  // The three coordinates next on a node line (z = 0 in 2D).
  auto coordinates = [&](std::istringstream& c) {
    Vec3 x{};
    if (!(c >> x[0] >> x[1] >> x[2])) fail(lineNo, "a node line without its three coordinates");
    if (dim == 2) x[2] = 0.0;
    return x;
  };
  // Gmsh element types: Tri3 2, Tri6 9, Quad4 3, Tet4 4, Tet10 11, Hex8 5.
  static const std::map<std::int64_t, std::pair<int, ElementType>> gmsh{
      {2, {2, ElementType::Tri3}}, {9, {2, ElementType::Tri6}},   {3, {2, ElementType::Quad4}},
      {4, {3, ElementType::Tet4}}, {11, {3, ElementType::Tet10}}, {5, {3, ElementType::Hex8}}};
  bool format = false, legacy = false;
  // An element of any type and dimension, checked (dim = 0).
  auto checked = [&](std::int64_t type, const std::vector<std::int64_t>& ns) {
    const std::size_t k = gmshNodes(type);
    if (k != 0 && ns.size() != k)
      fail(lineNo, "an element of Gmsh type " + std::to_string(type) + " has " +
                       std::to_string(ns.size()) + " nodes; the type has " + std::to_string(k));
    for (std::int64_t x : ns) {
      b.elementIds.push_back(x);
      b.elementLine.push_back(lineNo);
    }
  };
  auto element = [&](std::vector<std::int64_t>& ns) {
    if (ns.size() != static_cast<std::size_t>(elementNodes(b.m.type)))
      fail(lineNo, "an element has " + std::to_string(ns.size()) + " nodes");
    if (b.m.type == ElementType::Tet10) std::swap(ns[8], ns[9]);  // Gmsh: 30, 32, 31
    for (std::int64_t x : ns) {
      b.elementIds.push_back(x);
      b.elementLine.push_back(lineNo);
    }
  };
  // PETSc's reader (the elastic solid's, after checkGmsh) reads a
  // $PhysicalNames section that follows $EndMeshFormat, and copies each name
  // from its first quote to its last (or to a ':') into 130 bytes: an entry
  // that is not `dim tag "name"` of at most 127 characters made it copy a
  // negative length or past the buffer (the mesh fuzz target), and a count
  // the file does not hold, allocate that many. Such a section is an error.
  bool namesNext = false;  // the section after $EndMeshFormat
  while (std::getline(in, line)) {
    ++lineNo;
    const std::string s = trim(line);
    const bool names = namesNext && s == "$PhysicalNames";
    if (!s.empty()) namesNext = s == "$EndMeshFormat";
    if (names) {
      const std::size_t n = count(integers(next()), 0, "physical name count");
      for (std::size_t j = 0; j < n; ++j) {
        std::istringstream e(next());
        std::int64_t edim = 0, tag = 0;
        std::string name;
        if (!(e >> edim >> tag) || !std::getline(e >> std::ws, name))
          fail(lineNo, "a physical name line is not: dimension tag \"name\"");
        name = trim(name);
        if (name.size() < 2 || name.front() != '"' || name.find('"', 1) != name.size() - 1)
          fail(lineNo, "a physical name is not one name in double quotes");
        if (name.size() - 2 > 127)
          fail(lineNo, "a physical name is longer than Gmsh's 127 characters");
      }
      endOf("$EndPhysicalNames");
    } else if (!legacy && format && s == "$Entities") {
      // Points, curves, surfaces and volumes: one line each.
      const std::vector<std::int64_t> c = integers(next());
      std::size_t lines = 0;
      for (std::size_t k = 0; k < 4; ++k) lines += count(c, k, "entity count");
      for (std::size_t j = 0; j < lines; ++j) next();
      endOf("$EndEntities");
    } else if (s == "$MeshFormat") {
      std::istringstream f(next());
      double version = 0;
      int binary = 0;
      f >> version >> binary;
      // The check leaves other formats (binary, 4.0) to PETSc's reader.
      if (check && (binary != 0 || !(version >= 2.0 && (version < 3.0 || version == 4.1))))
        return {};
      if (version < 2.0 || version >= 5.0 || binary != 0)
        fail(lineNo, "Gmsh formats 2.2 and 4.1 ASCII are read; this file is " +
                         std::to_string(version) + (binary ? " binary" : ""));
      format = true;
      legacy = version < 3.0;
    } else if (legacy && s == "$Nodes") {
      // Counts are read as numbers and only ever bound a loop reading lines,
      // so that a bad count is an error at the end of the file, not an
      // allocation.
      const std::size_t n = count(integers(next()), 0, "node count");
      for (std::size_t j = 0; j < n; ++j) {
        std::istringstream c(next());
        std::int64_t tag = 0;
        if (!(c >> tag)) fail(lineNo, "a node line without its number");
        b.node(tag, coordinates(c), lineNo, fail);
      }
      endOf("$EndNodes");
    } else if (legacy && s == "$Elements") {
      const std::size_t n = count(integers(next()), 0, "element count");
      for (std::size_t j = 0; j < n; ++j) {
        const std::vector<std::int64_t> e = integers(next());
        const std::int64_t type = field(e, 1, 0, "element type");
        const std::size_t ntags = count(e, 2, "tag count");
        const auto it = gmsh.find(type);
        const bool take = it != gmsh.end() && it->second.first == dim;  // else lower-dimensional
        if (!take && !check) continue;
        if (take) b.setType(it->second.second, lineNo, fail);
        if (ntags > e.size() - 3) fail(lineNo, "an element line shorter than its tags");
        std::vector<std::int64_t> ns(e.begin() + 3 + static_cast<std::ptrdiff_t>(ntags), e.end());
        if (check)
          checked(type, ns);
        else
          element(ns);
      }
      endOf("$EndElements");
    } else if (s == "$Nodes") {
      const std::size_t blocks = count(integers(next()), 0, "block count");
      for (std::size_t k = 0; k < blocks; ++k) {
        const std::size_t n = count(integers(next()), 3, "node count");
        std::vector<std::int64_t> tags;
        for (std::size_t j = 0; j < n; ++j)
          tags.push_back(field(integers(next()), 0, INT64_MIN, "node tag"));
        for (std::size_t j = 0; j < n; ++j) {
          std::istringstream c(next());
          b.node(tags[j], coordinates(c), lineNo, fail);
        }
      }
      endOf("$EndNodes");
    } else if (s == "$Elements") {
      const std::size_t blocks = count(integers(next()), 0, "block count");
      for (std::size_t k = 0; k < blocks; ++k) {
        const std::vector<std::int64_t> bh = integers(next());
        const std::int64_t edim = field(bh, 0, 0, "entity dimension");
        const std::int64_t type = field(bh, 2, 0, "element type");
        const std::size_t n = count(bh, 3, "element count");
        const auto it = gmsh.find(type);
        const bool take = edim == dim;
        if (take && (it == gmsh.end() || it->second.first != dim))
          fail(lineNo, "Gmsh element type " + std::to_string(type) + " is not supported");
        if (take) b.setType(it->second.second, lineNo, fail);
        for (std::size_t j = 0; j < n; ++j) {
          const std::string e = next();
          if (!take && !check) continue;
          std::vector<std::int64_t> ns = integers(e);
          if (ns.empty()) fail(lineNo, "an element line without its number");
          ns.erase(ns.begin());  // the element's number
          if (check)
            checked(type, ns);
          else
            element(ns);
        }
      }
      endOf("$EndElements");
    }
  }
  if (check) {  // the nodes the elements name (a file that is no Gmsh file: PETSc says so)
    for (std::size_t i = 0; format && i < b.elementIds.size(); ++i) b.nodeIndex(i, fail);
    return {};
  }
  if (!format) fail(lineNo, "no $MeshFormat section: not a Gmsh .msh file");
  b.finish(fail);
  return b.m;
}

/// The element's boundary faces by local corner numbers (positive
/// orientation: outward normals), quads as two triangles.
std::vector<std::vector<int>> faces(ElementType t) {
  switch (t) {
    case ElementType::Tri3:
    case ElementType::Tri6:
      return {{0, 1}, {1, 2}, {2, 0}};
    case ElementType::Quad4:
    case ElementType::Quad9:
      return {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
    case ElementType::Tet4:
    case ElementType::Tet10:
      return {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
    default:
      return {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  }
}

/// Whether the file is an .inp (else a .msh), by its extension.
bool isInp(const std::string& path) {
  const std::string ext = upper(path.size() > 4 ? path.substr(path.size() - 4) : "");
  if (ext != ".INP" && ext != ".MSH")
    throw Error(path + ": error: a structural mesh is a CalculiX/Abaqus .inp or a Gmsh .msh file");
  return ext == ".INP";
}

}  // namespace

StructuralMesh readStructuralMesh(const std::string& path, int dim) {
  isInp(path);  // a wrong extension is reported before the file is opened
  std::ifstream in(path);
  if (!in) throw Error(path + ": error: cannot open the mesh file");
  return readStructuralMesh(in, path, dim);
}

StructuralMesh readStructuralMesh(std::istream& in, const std::string& path, int dim) {
  StructuralMesh m = isInp(path) ? readInp(in, path, dim) : readMsh(in, path, dim);
  m.path = path;
  // Boundary faces: those no other element shares.
  std::map<std::vector<std::size_t>, std::pair<int, std::vector<std::size_t>>> count;
  const std::size_t per = static_cast<std::size_t>(elementNodes(m.type));
  for (std::size_t e = 0; e < m.elementCount(); ++e)
    for (const auto& f : faces(m.type)) {
      std::vector<std::size_t> nodes;
      for (int j : f) nodes.push_back(m.connectivity[e * per + static_cast<std::size_t>(j)]);
      std::vector<std::size_t> key = nodes;
      std::sort(key.begin(), key.end());
      auto& c = count[key];
      ++c.first;
      c.second = nodes;
    }
  for (const auto& [key, c] : count) {
    if (c.first != 1) continue;
    const auto& f = c.second;
    if (dim == 2) {
      m.surface.push_back({f[0], f[1], 0});
    } else {
      m.surface.push_back({f[0], f[1], f[2]});
      if (f.size() == 4) m.surface.push_back({f[0], f[2], f[3]});
    }
  }
  return m;
}

void detail::checkGmsh(std::istream& in, const std::string& path) { readMsh(in, path, 0); }

SolidMesh solidMesh(const StructuralMesh& m) {
  SolidMesh s;
  s.dim = m.dim;
  s.type = m.type;
  s.nodes = m.nodes;
  s.connectivity = m.connectivity;
  return s;
}

}  // namespace fsi
