// 3D dam break at a coarse resolution, the shipped case through the driver:
// mass is conserved to round-off and no particle leaves the tank
// (diagnostics.csv, the last frame), the front reaching the far wall
// (probes.csv).
#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>

#include "support/Validation.hpp"

namespace {

TEST(DamBreak3D, ConservesMassAndKeepsParticles) {
  const sphtest::ShippedRun r = sphtest::runShipped("dambreak3d");
  ASSERT_TRUE(r.complete);
  const sph::CaseParams& p = r.c.fluid;
  ASSERT_GE(p.numerics.end_time, 0.6);  // the front reaches the far wall (1.6 m) at ~0.55 s
  const sphtest::Table diag = sphtest::readCsv((r.dir / "diagnostics.csv").string());
  const std::vector<double> mass = sphtest::column(diag, "fluid_mass");
  // Every particle keeps its mass and none is removed, so the total
  // differs only by the summation order: round-off (the CSV's 9 digits).
  sphtest::check(r, sphtest::relative("fluid mass at the end", mass.back(), mass.front(), 1e-8,
                                      "the start's"));
  sphtest::check(r, sphtest::absolute("fluid particles lost",
                                      sphtest::column(diag, "lost_fluid").back(), 0.0, 0.0, ""));
  // No fluid particle outside the tank's inner box in the last frame.
  const std::string last = "frames/dambreak3d_" + [&] {
    char b[16];
    std::snprintf(b, sizeof b, "%06d",
                  static_cast<int>(std::lround(p.numerics.end_time / p.output.frame_interval)));
    return std::string(b);
  }() + ".vtp";
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName((r.dir / last).string().c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  ASSERT_GT(poly->GetNumberOfPoints(), 5000) << last;
  vtkDataArray* kind = poly->GetPointData()->GetArray("kind");
  ASSERT_NE(kind, nullptr);
  const auto& tank = p.walls.at(0).box;
  std::size_t outside = 0;
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    if (kind->GetTuple1(i) != 0.0) continue;
    double x[3];
    poly->GetPoint(i, x);
    const bool in = x[0] > tank.min[0] && x[0] < tank.max[0] && x[1] > tank.min[1] &&
                    x[1] < tank.max[1] && x[2] > tank.min[2];
    outside += in ? 0 : 1;
  }
  sphtest::check(r, sphtest::absolute("fluid particles outside the tank at the end",
                                      static_cast<double>(outside), 0.0, 0.0, ""));
  // The flow really happened: the front reached the far wall.
  const sphtest::Table probes = sphtest::readCsv((r.dir / "probes.csv").string());
  EXPECT_GT(sphtest::column(probes, "front").back(), 0.9 * tank.max[0]);
}

}  // namespace
