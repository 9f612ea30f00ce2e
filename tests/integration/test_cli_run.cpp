// The sphfsi command end to end: frames ParaView opens (.vtp + .pvd with the
// simulated time), the arrays each frame carries, and the probe series.
#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "support/CaseRun.hpp"

namespace fs = std::filesystem;

namespace {

const char* kCase = R"(
[case]
name = "tiny"
dimension = 2
[fluid]
sound_speed = 20.0
[numerics]
spacing = 0.02
end_time = 0.05
[[fluid_block]]
min = [0.0, 0.0]
max = [0.2, 0.2]
[[wall]]
shape = "tank"
min = [0.0, 0.0]
max = [0.6, 0.4]
[output]
frame_interval = 0.01
probe_interval = 0.005
[[probe]]
name = "front"
type = "front"
[[probe]]
name = "p_bottom"
type = "pressure"
position = [0.1, 0.013]
)";

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run(const std::string& args) {
  const std::string cmd = std::string(SPHFSI_EXE) + " " + args + " > /dev/null 2>&1";
  return WEXITSTATUS(std::system(cmd.c_str()));
}

TEST(Cli, RunWritesFramesCollectionAndProbes) {
  const fs::path dir = fs::temp_directory_path() / "sphfsi_cli_run";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "tiny.toml") << kCase;
  // A frame left by an earlier run into the same folder must not survive.
  fs::create_directories(dir / "out" / "frames");
  std::ofstream(dir / "out" / "frames" / "tiny_000099.vtp") << "stale";
  ASSERT_EQ(run("check " + (dir / "tiny.toml").string()), 0);
  ASSERT_EQ(run("run " + (dir / "tiny.toml").string() + " --threads 2 --output " +
                (dir / "out").string()),
            0);

  // The .pvd lists frames with increasing timestep = simulated time.
  const std::string pvd = slurp(dir / "out" / "tiny.pvd");
  std::regex entry(R"re(<DataSet timestep="([^"]+)" group="" part="0" file="([^"]+)"/>)re");
  std::vector<double> times;
  std::vector<std::string> files;
  for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), entry); it != std::sregex_iterator();
       ++it) {
    times.push_back(std::stod((*it)[1]));
    files.push_back((*it)[2]);
  }
  // First, every 0.01 s exactly (the steps land on the frame times), last.
  ASSERT_EQ(times.size(), 6u);
  for (std::size_t k = 0; k < times.size(); ++k)
    EXPECT_NEAR(times[k], 0.01 * static_cast<double>(k), 1e-12) << k;
  EXPECT_EQ(times.back(), 0.05);  // the last step lands on the end time
  EXPECT_FALSE(fs::exists(dir / "out" / "frames" / "tiny_000099.vtp"));
  for (const auto& e : fs::directory_iterator(dir / "out" / "frames"))
    EXPECT_EQ(e.path().extension(), ".vtp") << e.path();  // no temporary file left

  // Each frame: one point per particle with the promised arrays.
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName((dir / "out" / files.back()).string().c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  ASSERT_GT(poly->GetNumberOfPoints(), 100);
  auto* pd = poly->GetPointData();
  for (const char* name : {"velocity", "pressure", "density", "kind", "id", "body"})
    ASSERT_NE(pd->GetArray(name), nullptr) << name;
  // The simulated time as field data, for ParaView's file-series reader.
  vtkDataArray* tv = poly->GetFieldData()->GetArray("TimeValue");
  ASSERT_NE(tv, nullptr);
  EXPECT_EQ(tv->GetTuple1(0), times.back());
  EXPECT_EQ(pd->GetArray("velocity")->GetNumberOfComponents(), 3);
  std::set<int> kinds;
  std::set<long long> ids;
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    kinds.insert(static_cast<int>(pd->GetArray("kind")->GetTuple1(i)));
    ids.insert(static_cast<long long>(pd->GetArray("id")->GetTuple1(i)));
    EXPECT_EQ(pd->GetArray("body")->GetTuple1(i), -1.0);  // no [[body]] in this case
    const double rho = pd->GetArray("density")->GetTuple1(i);
    EXPECT_GT(rho, 900.0);
    EXPECT_LT(rho, 1100.0);
  }
  EXPECT_EQ(kinds, (std::set<int>{0, 1}));  // fluid = 0, wall = 1
  EXPECT_EQ(ids.size(), static_cast<std::size_t>(poly->GetNumberOfPoints()));  // unique ids

  // Probe series: header and one row per 0.005 s.
  const auto probes = sphtest::readCsv((dir / "out" / "probes.csv").string());
  EXPECT_EQ(probes.names, (std::vector<std::string>{"t", "front", "p_bottom"}));
  EXPECT_GE(probes.cols[0].size(), 10u);
  EXPECT_GT(probes.cols[1].back(), 0.2);  // the front moved beyond the column
  fs::remove_all(dir);
}

}  // namespace
