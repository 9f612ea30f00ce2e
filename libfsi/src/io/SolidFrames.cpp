#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <fsi/Error.hpp>
#include <fsi/SolidFrames.hpp>
#include <sph/io/WriteGuard.hpp>
#include <sph/io/detail/FaultHooks.hpp>

namespace fsi {

double vonMises(const Sym6& s) {
  const double a = s[0] - s[1], b = s[1] - s[2], c = s[2] - s[0];
  return std::sqrt(0.5 * (a * a + b * b + c * c) + 3.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]));
}

void writeSolidFrame(const ElasticSolid& solid, const std::filesystem::path& file) {
  const SolidMesh& m = solid.mesh();
  const std::size_t D = static_cast<std::size_t>(m.dim);
  const auto& u = solid.displacement();
  const auto& v = solid.velocity();
  const auto nn = static_cast<vtkIdType>(m.nodes.size());
  std::vector<Sym6> strain, stress;
  solid.nodalStrainStress(strain, stress);

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(nn);
  auto vec = [&](const char* name, int comps) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfComponents(comps);
    a->SetNumberOfTuples(nn);
    return a;
  };
  auto disp = vec("displacement", 3), vel = vec("velocity", 3);
  auto eps = vec("green_lagrange_strain", 6), sig = vec("cauchy_stress", 6);
  auto vm = vec("von_mises", 1);
  for (vtkIdType i = 0; i < nn; ++i) {
    const auto a = static_cast<std::size_t>(i);
    double x[3] = {m.nodes[a][0], m.nodes[a][1], m.nodes[a][2]}, du[3] = {0, 0, 0},
           dv[3] = {0, 0, 0};
    for (std::size_t d = 0; d < D; ++d) {
      du[d] = u[a * D + d];
      dv[d] = v[a * D + d];
      x[d] += du[d];
    }
    points->SetPoint(i, x);
    disp->SetTuple(i, du);
    vel->SetTuple(i, dv);
    eps->SetTuple(i, strain[a].data());
    sig->SetTuple(i, stress[a].data());
    vm->SetValue(i, vonMises(stress[a]));
  }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  const int npe = elementNodes(m.type);
  grid->Allocate(static_cast<vtkIdType>(m.elementCount()));
  std::vector<vtkIdType> ids(static_cast<std::size_t>(npe));
  for (std::size_t e = 0; e < m.elementCount(); ++e) {
    const std::size_t* c = m.element(e);
    for (int k = 0; k < npe; ++k) ids[static_cast<std::size_t>(k)] = static_cast<vtkIdType>(c[k]);
    grid->InsertNextCell(vtkCellType(m.type), npe, ids.data());
  }
  for (auto* a : {disp.Get(), vel.Get(), eps.Get(), sig.Get(), vm.Get()})
    grid->GetPointData()->AddArray(a);
  vtkNew<vtkDoubleArray> time;
  time->SetName("TimeValue");
  time->SetNumberOfTuples(1);
  time->SetValue(0, solid.time());
  grid->GetFieldData()->AddArray(time);

  const std::filesystem::path tmp = file.string() + ".tmp";
  sph::io::beforeWrite(file);
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetFileName(tmp.string().c_str());
  w->SetInputData(grid);
  w->SetDataModeToAppended();
  w->SetCompressorTypeToZLib();
  std::error_code ec;
  if (w->Write() != 1) {
    std::filesystem::remove(tmp, ec);
    throw sph::io::WriteError("cannot write solid frame " + file.string() +
                              " (the disk full, or the folder not writable?)");
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw sph::io::WriteError("cannot rename " + tmp.string() + ": " + ec.message());
}

}  // namespace fsi
