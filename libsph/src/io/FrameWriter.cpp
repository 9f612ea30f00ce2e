#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTypeInt64Array.h>
#include <vtkXMLPolyDataWriter.h>

#include <cerrno>
#include <fstream>
#include <set>
#include <sph/Error.hpp>
#include <sph/io/FrameWriter.hpp>
#include <sph/io/WriteGuard.hpp>
#include <sph/io/detail/FaultHooks.hpp>

namespace sph::io {

namespace fs = std::filesystem;

FrameWriter::FrameWriter(fs::path dir, std::string base)
    : dir_(std::move(dir)), base_(std::move(base)) {
  std::error_code ec;
  fs::create_directories(dir_ / "frames", ec);
  if (ec) throw Error("cannot create " + (dir_ / "frames").string() + ": " + ec.message());
  // Frames of an earlier run into the same folder would otherwise sit
  // beside this run's (and after them, where that run had more).
  const std::string prefix = base_ + "_";
  for (const auto& e : fs::directory_iterator(dir_ / "frames")) {
    const std::string name = e.path().filename().string();
    const auto ext = e.path().extension();
    if (name.rfind(prefix, 0) == 0 && (ext == ".vtp" || ext == ".vtu")) {
      fs::remove(e.path(), ec);
      if (ec) throw Error("cannot remove the earlier frame " + e.path().string());
      ++removed_;
    }
  }
}

FrameWriter::FrameWriter(fs::path dir, std::string base, Continue)
    : dir_(std::move(dir)), base_(std::move(base)) {
  std::error_code ec;
  fs::create_directories(dir_ / "frames", ec);
  if (ec) throw Error("cannot create " + (dir_ / "frames").string() + ": " + ec.message());
}

void FrameWriter::resume(std::vector<Entry> entries, std::size_t frames) {
  entries_ = std::move(entries);
  particleFrames_ = frames;
  std::set<std::string> listed;
  for (const Entry& e : entries_) listed.insert(fs::path(e.file).filename().string());
  const std::string prefix = base_ + "_";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_ / "frames")) {
    const std::string name = e.path().filename().string();
    const auto ext = e.path().extension();
    const bool ours =
        name.rfind(prefix, 0) == 0 && (ext == ".vtp" || ext == ".vtu" || ext == ".tmp");
    if (ours && !listed.count(name)) {
      fs::remove(e.path(), ec);
      if (ec)
        throw Error("cannot remove the frame " + e.path().string() +
                    " written after the "
                    "checkpoint: " +
                    ec.message());
    }
  }
  writeCollection();
}

template <int D>
void FrameWriter::write(const Simulation<D>& sim) {
  const auto& P = sim.particles();
  const auto n = static_cast<vtkIdType>(P.size());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  vtkNew<vtkDoubleArray> vel, pres, dens;
  vel->SetName("velocity");
  vel->SetNumberOfComponents(3);
  vel->SetNumberOfTuples(n);
  pres->SetName("pressure");
  pres->SetNumberOfTuples(n);
  dens->SetName("density");
  dens->SetNumberOfTuples(n);
  vtkNew<vtkIntArray> kind;
  kind->SetName("kind");
  kind->SetNumberOfTuples(n);
  vtkNew<vtkTypeInt64Array> ids;
  ids->SetName("id");
  ids->SetNumberOfTuples(n);
  vtkNew<vtkIntArray> body;  // the [[body]] a structure particle belongs to, else -1
  body->SetName("body");
  body->SetNumberOfTuples(n);
  vtkNew<vtkCellArray> verts;
  verts->AllocateExact(n, n);
  for (vtkIdType i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    double x[3] = {0, 0, 0}, v[3] = {0, 0, 0};
    for (int d = 0; d < D; ++d) {
      x[d] = P.x[d][k];
      v[d] = P.v[d][k];
    }
    points->SetPoint(i, x);
    vel->SetTuple(i, v);
    pres->SetValue(i, sim.eos().pressure(P.rho[k]));
    dens->SetValue(i, P.rho[k]);
    kind->SetValue(i, P.kind[k]);
    ids->SetValue(i, P.id[k]);
    body->SetValue(i, P.isStructure(k) ? P.group[k] : -1);
    verts->InsertNextCell(1, &i);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetVerts(verts);
  poly->GetPointData()->AddArray(vel);
  poly->GetPointData()->AddArray(pres);
  poly->GetPointData()->AddArray(dens);
  poly->GetPointData()->AddArray(kind);
  poly->GetPointData()->AddArray(ids);
  poly->GetPointData()->AddArray(body);
  // The simulated time, which ParaView reads when frames/*.vtp is opened
  // as a file series (the .pvd carries it too).
  vtkNew<vtkDoubleArray> time;
  time->SetName("TimeValue");
  time->SetNumberOfTuples(1);
  time->SetValue(0, sim.time());
  poly->GetFieldData()->AddArray(time);

  const std::string rel = fmt::format("frames/{}_{:06d}.vtp", base_, particleFrames_);
  // Written to a temporary name, then renamed: a frame is complete or absent.
  const fs::path tmp = dir_ / (rel + ".tmp");
  beforeWrite(dir_ / rel);
  vtkNew<vtkXMLPolyDataWriter> w;
  w->SetFileName(tmp.string().c_str());
  w->SetInputData(poly);
  w->SetDataModeToAppended();
  w->SetCompressorTypeToZLib();
  std::error_code ec;
  if (w->Write() != 1) {
    fs::remove(tmp, ec);
    throw WriteError("cannot write frame " + (dir_ / rel).string() +
                     " (the disk full, or the folder not writable?)");
  }
  fs::rename(tmp, dir_ / rel, ec);
  if (ec) throw WriteError("cannot rename " + tmp.string() + ": " + ec.message());
  entries_.push_back({sim.time(), 0, rel});
  ++particleFrames_;
  writeCollection();
}

void FrameWriter::addDataset(double t, int part, const std::string& rel) {
  entries_.push_back({t, part, rel});
  writeCollection();
}

void FrameWriter::writeCollection() const {
  const fs::path final = collectionPath();
  const fs::path tmp = final.string() + ".tmp";
  beforeWrite(final);
  {
    errno = 0;
    std::ofstream o(tmp);
    if (!o) throwWriteError(tmp, "cannot open it");
    o << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
    for (const Entry& e : entries_)
      o << fmt::format("    <DataSet timestep=\"{:.9g}\" group=\"\" part=\"{}\" file=\"{}\"/>\n",
                       e.t, e.part, e.file);
    o << "  </Collection>\n</VTKFile>\n";
    o.flush();
    if (!o) {
      const int e = errno;
      o.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      errno = e;
      throwWriteError(final, "");
    }
  }
  std::error_code ec;
  fs::rename(tmp, final, ec);
  if (ec) throw WriteError("cannot rename " + tmp.string() + ": " + ec.message());
}

template void FrameWriter::write<2>(const Simulation<2>&);
template void FrameWriter::write<3>(const Simulation<3>&);

}  // namespace sph::io
