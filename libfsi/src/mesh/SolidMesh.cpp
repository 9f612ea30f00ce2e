#include <petscdmplex.h>

#include <algorithm>
#include <cmath>
#include <fsi/Error.hpp>
#include <fsi/SolidMesh.hpp>
#include <fstream>
#include <map>
#include <sstream>

#include "../petsc/Petsc.hpp"
#include "GmshCheck.hpp"

namespace fsi {

int elementDim(ElementType t) {
  switch (t) {
    case ElementType::Tri3:
    case ElementType::Tri6:
    case ElementType::Quad4:
    case ElementType::Quad9:
      return 2;
    default:
      return 3;
  }
}

int elementNodes(ElementType t) {
  static constexpr int n[] = {3, 6, 4, 9, 4, 10, 8, 27};
  return n[static_cast<int>(t)];
}

int elementOrder(ElementType t) {
  static constexpr int n[] = {1, 2, 1, 2, 1, 2, 1, 2};
  return n[static_cast<int>(t)];
}

int vtkCellType(ElementType t) {
  // VTK_TRIANGLE 5, VTK_QUADRATIC_TRIANGLE 22, VTK_QUAD 9,
  // VTK_BIQUADRATIC_QUAD 28, VTK_TETRA 10, VTK_QUADRATIC_TETRA 24,
  // VTK_HEXAHEDRON 12, VTK_TRIQUADRATIC_HEXAHEDRON 29.
  static constexpr int n[] = {5, 22, 9, 28, 10, 24, 12, 29};
  return n[static_cast<int>(t)];
}

const char* elementName(ElementType t) {
  static constexpr const char* n[] = {"tri3", "tri6",  "quad4", "quad9",
                                      "tet4", "tet10", "hex8",  "hex27"};
  return n[static_cast<int>(t)];
}

namespace {

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

/// Whether point p lies on the line (2D) or plane (3D) of a facet.
bool onFacet(const SolidMesh& m, const Facet& f, const Vec3& p, double tol) {
  const Vec3& a = m.nodes[f.corners[0]];
  const Vec3& b = m.nodes[f.corners[1]];
  if (m.dim == 2) {
    const Vec3 t = sub(b, a);
    const Vec3 n{-t[1], t[0], 0.0};
    return std::abs(dot(sub(p, a), n)) <= tol * norm(n);
  }
  const Vec3 n = cross(sub(b, a), sub(m.nodes[f.corners[2]], a));
  return std::abs(dot(sub(p, a), n)) <= tol * norm(n);
}

}  // namespace

std::vector<std::size_t> SolidMesh::groupNodes(const std::string& group) const {
  std::vector<std::size_t> out;
  const auto it = groups.find(group);
  if (it == groups.end()) return out;
  const int n = elementNodes(type);
  for (const Facet& f : it->second) {
    const std::size_t* c = element(f.element);
    const double size = norm(sub(nodes[f.corners[1]], nodes[f.corners[0]]));
    for (int a = 0; a < n; ++a)
      if (onFacet(*this, f, nodes[c[a]], 1e-9 * size)) out.push_back(c[a]);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string SolidMesh::groupList() const {
  std::string s;
  for (const auto& [name, facets] : groups) s += (s.empty() ? "" : ", ") + name;
  return s.empty() ? "(none)" : s;
}

SolidMesh plateMesh(const Vec3& lo, const Vec3& hi, int nx, int ny, int order) {
  if (nx < 1 || ny < 1) throw Error("plate mesh: at least one element per direction");
  if (order != 1 && order != 2) throw Error("plate mesh: element order must be 1 or 2");
  SolidMesh m;
  m.dim = 2;
  m.type = order == 1 ? ElementType::Quad4 : ElementType::Quad9;
  const int mx = order * nx + 1, my = order * ny + 1;
  for (int j = 0; j < my; ++j)
    for (int i = 0; i < mx; ++i)
      m.nodes.push_back(
          {lo[0] + (hi[0] - lo[0]) * i / (mx - 1), lo[1] + (hi[1] - lo[1]) * j / (my - 1), 0.0});
  auto id = [&](int i, int j) { return static_cast<std::size_t>(j * mx + i); };
  static const int ref2[9][2] = {{-1, -1}, {1, -1}, {1, 1},  {-1, 1}, {0, -1},
                                 {1, 0},   {0, 1},  {-1, 0}, {0, 0}};
  const int n = elementNodes(m.type);
  for (int ej = 0; ej < ny; ++ej)
    for (int ei = 0; ei < nx; ++ei) {
      for (int a = 0; a < n; ++a)
        m.connectivity.push_back(id(order * ei + (ref2[a][0] + 1) * order / 2,
                                    order * ej + (ref2[a][1] + 1) * order / 2));
      const std::size_t e = static_cast<std::size_t>(ej * nx + ei);
      const std::size_t* c = m.element(e);
      if (ei == 0) m.groups["xmin"].push_back({e, {c[3], c[0]}});
      if (ei == nx - 1) m.groups["xmax"].push_back({e, {c[1], c[2]}});
      if (ej == 0) m.groups["ymin"].push_back({e, {c[0], c[1]}});
      if (ej == ny - 1) m.groups["ymax"].push_back({e, {c[2], c[3]}});
    }
  return m;
}

SolidMesh boxMesh(const Vec3& lo, const Vec3& hi, int nx, int ny, int nz, int order) {
  if (nx < 1 || ny < 1 || nz < 1) throw Error("box mesh: at least one element per direction");
  if (order != 1 && order != 2) throw Error("box mesh: element order must be 1 or 2");
  SolidMesh m;
  m.dim = 3;
  m.type = order == 1 ? ElementType::Hex8 : ElementType::Hex27;
  const int mx = order * nx + 1, my = order * ny + 1, mz = order * nz + 1;
  for (int k = 0; k < mz; ++k)
    for (int j = 0; j < my; ++j)
      for (int i = 0; i < mx; ++i)
        m.nodes.push_back({lo[0] + (hi[0] - lo[0]) * i / (mx - 1),
                           lo[1] + (hi[1] - lo[1]) * j / (my - 1),
                           lo[2] + (hi[2] - lo[2]) * k / (mz - 1)});
  auto id = [&](int i, int j, int k) { return static_cast<std::size_t>((k * my + j) * mx + i); };
  // Reference coordinates of Hex27 in VTK order (the first 8: Hex8).
  static const int ref3[27][3] = {
      {-1, -1, -1}, {1, -1, -1}, {1, 1, -1},  {-1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1},
      {-1, 1, 1},   {0, -1, -1}, {1, 0, -1},  {0, 1, -1},  {-1, 0, -1}, {0, -1, 1}, {1, 0, 1},
      {0, 1, 1},    {-1, 0, 1},  {-1, -1, 0}, {1, -1, 0},  {1, 1, 0},   {-1, 1, 0}, {-1, 0, 0},
      {1, 0, 0},    {0, -1, 0},  {0, 1, 0},   {0, 0, -1},  {0, 0, 1},   {0, 0, 0}};
  const int n = elementNodes(m.type);
  for (int ek = 0; ek < nz; ++ek)
    for (int ej = 0; ej < ny; ++ej)
      for (int ei = 0; ei < nx; ++ei) {
        for (int a = 0; a < n; ++a)
          m.connectivity.push_back(id(order * ei + (ref3[a][0] + 1) * order / 2,
                                      order * ej + (ref3[a][1] + 1) * order / 2,
                                      order * ek + (ref3[a][2] + 1) * order / 2));
        const std::size_t e = static_cast<std::size_t>((ek * ny + ej) * nx + ei);
        const std::size_t* c = m.element(e);
        if (ei == 0) m.groups["xmin"].push_back({e, {c[0], c[4], c[7], c[3]}});
        if (ei == nx - 1) m.groups["xmax"].push_back({e, {c[1], c[2], c[6], c[5]}});
        if (ej == 0) m.groups["ymin"].push_back({e, {c[0], c[1], c[5], c[4]}});
        if (ej == ny - 1) m.groups["ymax"].push_back({e, {c[3], c[7], c[6], c[2]}});
        if (ek == 0) m.groups["zmin"].push_back({e, {c[0], c[3], c[2], c[1]}});
        if (ek == nz - 1) m.groups["zmax"].push_back({e, {c[4], c[5], c[6], c[7]}});
      }
  return m;
}

namespace {

/// $PhysicalNames of a Gmsh file: (dimension, tag) -> name.
std::map<std::pair<int, int>, std::string> physicalNames(const std::string& path) {
  std::map<std::pair<int, int>, std::string> names;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("$PhysicalNames", 0) != 0) continue;
    int n = 0;
    if (!(in >> n)) break;
    // Up to the count or the end of what can be read: a count the file does
    // not hold must not spin on a failed stream.
    for (int i = 0; i < n && in; ++i) {
      int d = 0, tag = 0;
      std::string name;
      in >> d >> tag;
      std::getline(in, name);
      const auto a = name.find('"'), b = name.rfind('"');
      if (a != std::string::npos && b > a) name = name.substr(a + 1, b - a - 1);
      names[{d, tag}] = name;
    }
    break;
  }
  return names;
}

/// Raises a Tri3/Tet4 mesh to Tri6/Tet10 by a node at each edge's middle.
void raiseToQuadratic(SolidMesh& m) {
  const bool tri = m.type == ElementType::Tri3;
  const int corners = tri ? 3 : 4;
  static constexpr int triEdges[3][2] = {{0, 1}, {1, 2}, {2, 0}};
  static constexpr int tetEdges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  const int edges = tri ? 3 : 6;
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> mid;
  std::vector<std::size_t> conn;
  const std::size_t ne = m.elementCount();
  for (std::size_t e = 0; e < ne; ++e) {
    const std::size_t* c = m.connectivity.data() + e * static_cast<std::size_t>(corners);
    std::vector<std::size_t> el(c, c + corners);
    for (int k = 0; k < edges; ++k) {
      std::size_t a = c[tri ? triEdges[k][0] : tetEdges[k][0]];
      std::size_t b = c[tri ? triEdges[k][1] : tetEdges[k][1]];
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it == mid.end()) {
        const Vec3& p = m.nodes[a];
        const Vec3& q = m.nodes[b];
        m.nodes.push_back({0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2])});
        it = mid.emplace(key, m.nodes.size() - 1).first;
      }
      el.push_back(it->second);
    }
    conn.insert(conn.end(), el.begin(), el.end());
  }
  m.connectivity = std::move(conn);
  m.type = tri ? ElementType::Tri6 : ElementType::Tet10;
}

}  // namespace

SolidMesh readGmshMesh(const std::string& path, int dim, int order) {
  using petsc::check;
  std::ifstream file(path);
  if (!file) throw Error("mesh file '" + path + "' cannot be opened");
  detail::checkGmsh(file, path);  // what would crash PETSc's reader is an error here
  file.close();
  petsc::ensureInitialized();
  DM dm = nullptr;
  if (DMPlexCreateGmshFromFile(PETSC_COMM_SELF, path.c_str(), PETSC_TRUE, &dm) != 0 || !dm) {
    if (dm) DMDestroy(&dm);  // what the reader built before its error
    throw Error("mesh file '" + path + "' is not a Gmsh mesh PETSc DMPlex can read");
  }
  struct Destroy {
    DM& dm;
    ~Destroy() { DMDestroy(&dm); }
  } destroy{dm};
  PetscInt mdim = 0;
  check(DMGetDimension(dm, &mdim), "DMGetDimension");
  if (mdim != dim)
    throw Error("mesh file '" + path + "' is a " + std::to_string(mdim) + "D mesh; the case is " +
                std::to_string(dim) + "D");
  PetscInt vStart = 0, vEnd = 0, cStart = 0, cEnd = 0;
  check(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd), "DMPlexGetDepthStratum");
  check(DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd), "DMPlexGetHeightStratum");
  PetscInt cdim = 0;
  check(DMGetCoordinateDim(dm, &cdim), "DMGetCoordinateDim");
  Vec coords = nullptr;
  check(DMGetCoordinatesLocal(dm, &coords), "DMGetCoordinatesLocal");
  const PetscScalar* xa = nullptr;
  check(VecGetArrayRead(coords, &xa), "VecGetArrayRead");
  SolidMesh m;
  m.dim = dim;
  m.type = dim == 2 ? ElementType::Tri3 : ElementType::Tet4;
  for (PetscInt v = vStart; v < vEnd; ++v) {
    Vec3 p{};
    for (PetscInt j = 0; j < std::min<PetscInt>(cdim, 3); ++j)
      p[static_cast<std::size_t>(j)] = xa[(v - vStart) * cdim + j];
    if (dim == 2) p[2] = 0.0;
    m.nodes.push_back(p);
  }
  check(VecRestoreArrayRead(coords, &xa), "VecRestoreArrayRead");
  auto closureVertices = [&](PetscInt point) {
    PetscInt n = 0, *pts = nullptr;
    check(DMPlexGetTransitiveClosure(dm, point, PETSC_TRUE, &n, &pts),
          "DMPlexGetTransitiveClosure");
    std::vector<std::size_t> vs;
    for (PetscInt i = 0; i < n; ++i)
      if (pts[2 * i] >= vStart && pts[2 * i] < vEnd)
        vs.push_back(static_cast<std::size_t>(pts[2 * i] - vStart));
    check(DMPlexRestoreTransitiveClosure(dm, point, PETSC_TRUE, &n, &pts),
          "DMPlexRestoreTransitiveClosure");
    return vs;
  };
  const std::size_t corners = static_cast<std::size_t>(dim + 1);
  std::map<PetscInt, std::size_t> cellIndex;
  for (PetscInt c = cStart; c < cEnd; ++c) {
    std::vector<std::size_t> vs = closureVertices(c);
    if (vs.size() != corners)
      throw Error("mesh file '" + path + "': only triangles (2D) and tetrahedra (3D) are read; " +
                  "use the built-in plate or box generator for quadrilaterals and hexahedra");
    // Positive orientation.
    const Vec3 a = sub(m.nodes[vs[1]], m.nodes[vs[0]]);
    const Vec3 b = sub(m.nodes[vs[2]], m.nodes[vs[0]]);
    const double vol =
        dim == 2 ? cross(a, b)[2] : dot(cross(a, b), sub(m.nodes[vs[3]], m.nodes[vs[0]]));
    if (vol < 0) std::swap(vs[1], vs[2]);
    cellIndex[c] = static_cast<std::size_t>(c - cStart);
    m.connectivity.insert(m.connectivity.end(), vs.begin(), vs.end());
  }
  if (m.connectivity.empty())
    throw Error("mesh file '" + path + "' holds no " + std::to_string(dim) + "D elements");
  // Boundary groups from the "Face Sets" label (physical groups of dim-1).
  const auto names = physicalNames(path);
  DMLabel label = nullptr;
  check(DMGetLabel(dm, "Face Sets", &label), "DMGetLabel");
  if (label) {
    IS values = nullptr;
    check(DMLabelGetValueIS(label, &values), "DMLabelGetValueIS");
    PetscInt nv = 0;
    const PetscInt* vals = nullptr;
    check(ISGetLocalSize(values, &nv), "ISGetLocalSize");
    check(ISGetIndices(values, &vals), "ISGetIndices");
    for (PetscInt k = 0; k < nv; ++k) {
      const auto it = names.find({dim - 1, static_cast<int>(vals[k])});
      const std::string name = it != names.end() ? it->second : std::to_string(vals[k]);
      IS faces = nullptr;
      check(DMLabelGetStratumIS(label, vals[k], &faces), "DMLabelGetStratumIS");
      PetscInt nf = 0;
      const PetscInt* fs = nullptr;
      check(ISGetLocalSize(faces, &nf), "ISGetLocalSize");
      check(ISGetIndices(faces, &fs), "ISGetIndices");
      for (PetscInt i = 0; i < nf; ++i) {
        PetscInt ns = 0;
        const PetscInt* supp = nullptr;
        check(DMPlexGetSupportSize(dm, fs[i], &ns), "DMPlexGetSupportSize");
        check(DMPlexGetSupport(dm, fs[i], &supp), "DMPlexGetSupport");
        if (ns < 1 || !cellIndex.count(supp[0])) continue;
        m.groups[name].push_back({cellIndex[supp[0]], closureVertices(fs[i])});
      }
      check(ISRestoreIndices(faces, &fs), "ISRestoreIndices");
      check(ISDestroy(&faces), "ISDestroy");
    }
    check(ISRestoreIndices(values, &vals), "ISRestoreIndices");
    check(ISDestroy(&values), "ISDestroy");
  }
  if (order == 2) raiseToQuadratic(m);
  return m;
}

}  // namespace fsi
