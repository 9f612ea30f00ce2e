// Checkpoint and restart, end to end through the sphfsi command: runs
// killed with SIGKILL at a random moment, or stopped by SIGTERM, continue
// from their last checkpoint and end bit for bit where the uninterrupted
// run ends, whatever the thread counts; failures stop with their own
// message and exit code and leave a checkpoint of the last good state; a
// full disk (SPHFSI_FAULT_WRITES_AFTER, sph/io/WriteGuard.hpp) damages no
// earlier file, and a restart afterwards ends like the uninterrupted run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fsi/LoadsH5.hpp>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/CaseRun.hpp"

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A shipped case made small: each {from, to} replaced once (it must be there).
fs::path makeCase(const std::string& shipped, const std::string& name,
                  const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = slurp(sphtest::sourcePath("data/cases/" + shipped + ".toml"));
  for (const auto& [a, b] : edits) {
    const auto k = text.find(a);
    EXPECT_NE(k, std::string::npos) << a;
    if (k != std::string::npos) text.replace(k, a.size(), b);
  }
  const fs::path p = fs::path(::testing::TempDir()) / ("sphfsi_restart_" + name + ".toml");
  std::ofstream(p) << text;
  return p;
}

fs::path outDir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("sphfsi_restart_" + name);
  fs::remove_all(p);
  return p;
}

/// Starts sphfsi with the arguments (stdout and stderr to `log`), env
/// entries "NAME=VALUE" added; returns its pid.
pid_t start(const std::vector<std::string>& args, const fs::path& log,
            const std::vector<std::string>& env = {}) {
  const pid_t pid = fork();
  if (pid == 0) {
    for (const std::string& e : env) putenv(const_cast<char*>(e.c_str()));
    const std::string out = log.string();
    if (!freopen(out.c_str(), "w", stdout) || !freopen(out.c_str(), "a", stderr)) _exit(126);
    std::vector<char*> argv{const_cast<char*>(SPHFSI_EXE)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(SPHFSI_EXE, argv.data());
    _exit(127);
  }
  return pid;
}

/// Its exit code, or 1000 + the signal that ended it.
int finish(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
}

int runSphfsi(const std::vector<std::string>& args, const fs::path& log,
              const std::vector<std::string>& env = {}) {
  return finish(start(args, log, env));
}

std::vector<fs::path> checkpoints(const fs::path& run) {
  std::vector<fs::path> all;
  if (fs::exists(run / "checkpoints"))
    for (const auto& e : fs::directory_iterator(run / "checkpoints"))
      if (e.path().extension() == ".h5") all.push_back(e.path());
  std::sort(all.begin(), all.end());
  return all;
}

/// Every output of run `b` equals `a`'s: CSV, .pvd, .vtp and .vtu byte for
/// byte, HDF5 load histories value for value (bit for bit; HDF5's file
/// layout may differ after a restart cut it back). Checkpoints aside.
void expectSameOutputs(const fs::path& a, const fs::path& b) {
  std::size_t compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    if (*rel.begin() == "checkpoints") continue;
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    ++compared;
    if (rel.extension() == ".h5") {
      std::vector<std::string> ca, cb;
      std::vector<std::vector<double>> ra, rb;
      fsi::readLoadsH5((a / rel).string(), ca, ra);
      fsi::readLoadsH5((b / rel).string(), cb, rb);
      EXPECT_EQ(ca, cb) << rel;
      EXPECT_EQ(ra, rb) << rel;  // exact: the same numbers to the bit
    } else {
      EXPECT_TRUE(slurp(e.path()) == slurp(b / rel)) << rel << " differs";
    }
  }
  for (const auto& e : fs::recursive_directory_iterator(b)) {
    if (e.is_regular_file() && *fs::relative(e.path(), b).begin() != "checkpoints") {
      EXPECT_TRUE(fs::exists(a / fs::relative(e.path(), b))) << "extra " << e.path();
    }
  }
  EXPECT_GT(compared, 5u);
}

/// The uninterrupted run (1 thread) and the same with 2 threads, which must
/// agree bit for bit; then a run (2 threads, a checkpoint every `every`
/// steps) killed with SIGKILL at a random moment once it has written a
/// checkpoint, and restarted (1 thread) from its newest: its outputs must
/// equal the uninterrupted run's.
void killAndRestart(const fs::path& caseFile, const std::string& name, int every) {
  const fs::path ref = outDir(name + "_ref"), two = outDir(name + "_2threads"),
                 cut = outDir(name + "_killed");
  ASSERT_EQ(
      runSphfsi({"run", caseFile.string(), "-o", ref.string(), "-t", "1"}, ref.string() + ".log"),
      0)
      << slurp(ref.string() + ".log");
  ASSERT_EQ(
      runSphfsi({"run", caseFile.string(), "-o", two.string(), "-t", "2"}, two.string() + ".log"),
      0);
  expectSameOutputs(ref, two);

  std::random_device rd;
  const unsigned seed = rd();
  std::mt19937 rng(seed);
  const int delayMs = std::uniform_int_distribution<int>(0, 400)(rng);
  SCOPED_TRACE("SIGKILL " + std::to_string(delayMs) + " ms after the first checkpoint (seed " +
               std::to_string(seed) + ")");
  const pid_t pid = start({"run", caseFile.string(), "-o", cut.string(), "-t", "2",
                           "--checkpoint-every", std::to_string(every)},
                          cut.string() + ".log");
  const auto t0 = std::chrono::steady_clock::now();
  while (checkpoints(cut).empty() &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(delayMs));
  kill(pid, SIGKILL);
  const int code = finish(pid);
  // Killed mid-run (the case runs for seconds), unless it had just ended.
  EXPECT_TRUE(code == 1000 + SIGKILL || code == 0) << code;
  if (code == 0) GTEST_SKIP() << "the run ended before the kill; nothing to restart";
  const std::vector<fs::path> saved = checkpoints(cut);
  ASSERT_FALSE(saved.empty());
  // `sphfsi restart DIR` takes the newest complete checkpoint.
  const fs::path log = cut.string() + "_restart.log";
  ASSERT_EQ(runSphfsi({"restart", cut.string(), "-t", "1"}, log), 0) << slurp(log);
  EXPECT_NE(slurp(log).find("restart   from " + saved.back().string()), std::string::npos)
      << slurp(log);
  expectSameOutputs(ref, cut);
}

const std::vector<std::pair<std::string, std::string>> kGate{
    {"spacing = 0.001", "spacing = 0.0025"},
    {"end_time = 0.4", "end_time = 0.012"},
    // A light gate (100 kg/m^3), implicit: several sub-iterations a step,
    // and the IQN-ILS columns reused across steps are part of the state.
    {"density = 1100.0", "density = 100.0"},
    {"wetted = [\"xmin\", \"xmax\", \"ymin\"]",
     "wetted = [\"xmin\", \"xmax\", \"ymin\"]\ncoupling = \"iqn_ils\""},
    {"frame_interval = 0.01", "frame_interval = 0.004"}};

// The box's tank also gets a filtered wall-pressure sensor on its bed (the
// sensors' interval sums and filter state are part of the state) and a
// name (its loads, loads/tank.csv, are averaged like the body's).
const std::vector<std::pair<std::string, std::string>> kBox{
    {"spacing = 0.005", "spacing = 0.01"},
    {"shape = \"tank\"", "shape = \"tank\"\nname = \"tank\""},
    {"end_time = 4.0", "end_time = 0.15"},
    {"[[probe]]\nname = \"surface_far\"",
     "[[probe]]\nname = \"bed\"\ntype = \"wall_pressure\"\nposition = [0.05, 0.0]\n"
     "filter_cutoff = 40.0\n\n[[probe]]\nname = \"surface_far\""}};

}  // namespace

TEST(Restart, KilledImplicitElasticGateRunEndsBitForBit) {
  killAndRestart(makeCase("elastic_gate2d", "gate", kGate), "gate", 40);
}

TEST(Restart, KilledFloatingBodyRunEndsBitForBit) {
  killAndRestart(makeCase("floating_box2d", "box", kBox), "box", 100);
}

TEST(Restart, SigtermAndSigintWriteACheckpointAndStop) {
  // Simulated long enough that the signal comes while it steps: to 0.15 s
  // the run took 0.10 s of wall time after issue 16, and the signal came
  // after its end (the process exiting, the default action took it).
  const fs::path c =
      makeCase("floating_box2d", "box_term",
               {{"spacing = 0.005", "spacing = 0.01"}, {"end_time = 4.0", "end_time = 1.0"}});
  const fs::path ref = outDir("term_ref");
  ASSERT_EQ(runSphfsi({"run", c.string(), "-o", ref.string()}, ref.string() + ".log"), 0);
  for (int sig : {SIGTERM, SIGINT}) {
    const fs::path out = outDir("term_" + std::to_string(sig));
    const fs::path log = out.string() + ".log";
    const pid_t pid = start({"run", c.string(), "-o", out.string()}, log);
    // Once it is stepping (its first frame is out), the signal.
    const auto t0 = std::chrono::steady_clock::now();
    while (!fs::exists(out / "diagnostics.csv") &&
           std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    kill(pid, sig);
    const int code = finish(pid);
    if (code == 0 || (code == 1000 + sig && slurp(log).find("\ndone ") != std::string::npos))
      GTEST_SKIP() << "the run ended before the signal";
    EXPECT_EQ(code, 128 + sig) << slurp(log);
    EXPECT_NE(slurp(log).find(sig == SIGTERM ? "stopped by SIGTERM" : "stopped by SIGINT"),
              std::string::npos)
        << slurp(log);
    ASSERT_EQ(checkpoints(out).size(), 1u);
    EXPECT_EQ(runSphfsi({"restart", checkpoints(out).front().string()}, out.string() + "_r.log"),
              0);
    expectSameOutputs(ref, out);
  }
}

// The sidecar export-loads finds a load history by (loads/<name>_nodal.mesh,
// the mesh's path) is an output like any other: a disk that will not take
// it stops the run at the start (exit 8, naming the file) instead of
// leaving a history that export-loads cannot find.
TEST(Restart, ALoadMeshSidecarThatCannotBeWrittenStopsTheRun) {
  std::string text = slurp(sphtest::sourcePath("tests/data/loaded_plate2d.toml"));
  for (std::size_t k = text.find("mesh = \"plate2d.inp\""); k != std::string::npos;
       k = text.find("mesh = \"plate2d.inp\"", k + 1))
    text.replace(k, 20, "mesh = \"" + sphtest::sourcePath("tests/data/plate2d.inp") + "\"");
  const fs::path c = fs::path(::testing::TempDir()) / "sphfsi_restart_sidecar.toml";
  std::ofstream(c) << text;
  const fs::path out = outDir("sidecar"), log = out.string() + ".log";
  EXPECT_EQ(runSphfsi({"run", c.string(), "-o", out.string()}, log,
                      {"SPHFSI_FAULT_WRITE_MATCHING=_nodal.mesh"}),
            8)
      << slurp(log);
  EXPECT_NE(slurp(log).find("cannot write " + (out / "loads" / "plate_fe_nodal.mesh").string()),
            std::string::npos)
      << slurp(log);
}

TEST(Restart, FullDiskDamagesNoEarlierFileAndARestartEndsLikeTheRun) {
  const fs::path c = makeCase("floating_box2d", "box_disk", kBox);
  const fs::path ref = outDir("disk_ref"), out = outDir("disk_full");
  ASSERT_EQ(runSphfsi({"run", c.string(), "-o", ref.string()}, ref.string() + ".log"), 0);
  // The disk "fills" after 100 writes (rows, frames, checkpoints): past the
  // first checkpoints (every 100 steps), before the end.
  const fs::path log = out.string() + ".log";
  ASSERT_EQ(runSphfsi({"run", c.string(), "-o", out.string(), "--checkpoint-every", "100"}, log,
                      {"SPHFSI_FAULT_WRITES_AFTER=100"}),
            8)
      << slurp(log);
  const std::string msg = slurp(log);
  EXPECT_NE(msg.find("No space left on device"), std::string::npos) << msg;
  EXPECT_NE(msg.find("continue with: sphfsi restart"), std::string::npos) << msg;
  // No earlier file damaged: every frame the .pvd lists is whole (equal to
  // the uninterrupted run's), every CSV is a prefix of the run's, and no
  // temporary file is left.
  const std::string pvd = slurp(out / "floating_box2d.pvd");
  EXPECT_NE(pvd.find("</VTKFile>"), std::string::npos);
  std::size_t frames = 0;
  for (std::size_t at = pvd.find("file=\""); at != std::string::npos;
       at = pvd.find("file=\"", at + 1)) {
    const std::string f = pvd.substr(at + 6, pvd.find('"', at + 6) - at - 6);
    EXPECT_TRUE(slurp(out / f) == slurp(ref / f)) << f;
    ++frames;
  }
  EXPECT_GE(frames, 1u);
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
    if (e.path().extension() == ".csv") {
      const std::string part = slurp(e.path()), whole = slurp(ref / fs::relative(e.path(), out));
      EXPECT_EQ(whole.compare(0, part.size(), part), 0) << e.path();
    }
  }
  ASSERT_FALSE(checkpoints(out).empty());
  // Space is back: the restart ends where the uninterrupted run ends.
  ASSERT_EQ(runSphfsi({"restart", out.string()}, out.string() + "_r.log"), 0)
      << slurp(out.string() + "_r.log");
  expectSameOutputs(ref, out);
}

namespace {

/// Runs `caseFile` expecting it to stop with `code`, a message holding each
/// of `words`, and a checkpoint of its last good state (before the
/// failing step); returns the log.
std::string expectFailure(const fs::path& caseFile, const std::string& name, int code,
                          const std::vector<std::string>& words,
                          const std::vector<std::string>& env = {},
                          const std::vector<std::string>& extra = {}) {
  const fs::path out = outDir(name);
  const fs::path log = out.string() + ".log";
  std::vector<std::string> args{"run", caseFile.string(), "-o", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  EXPECT_EQ(runSphfsi(args, log, env), code) << slurp(log);
  const std::string text = slurp(log);
  for (const std::string& w : words)
    EXPECT_NE(text.find(w), std::string::npos) << w << "\n" << text;
  EXPECT_NE(text.find("the last good state (step"), std::string::npos) << text;
  EXPECT_EQ(checkpoints(out).size(), 1u) << text;
  return text;
}

}  // namespace

// A NaN (the SPHFSI_FAULT_NAN_AT_STEP hook puts one in a fluid velocity at
// step 150): the step, the particle and the field are named; the last good
// state's checkpoint restarts (without the fault) and ends like the run.
TEST(Failure, NotANumberIsCaughtInTheStepItAppears) {
  const fs::path c = makeCase("floating_box2d", "nan", kBox);
  const std::string log = expectFailure(
      c, "nan", 4, {"a value is not finite at step 150", "fluid particle id", "velocity (nan"},
      {"SPHFSI_FAULT_NAN_AT_STEP=150"});
  const fs::path out = outDir("nan_ref");
  ASSERT_EQ(runSphfsi({"run", c.string(), "-o", out.string()}, out.string() + ".log"), 0);
  const fs::path failed = fs::path(::testing::TempDir()) / "sphfsi_restart_nan";
  ASSERT_EQ(runSphfsi({"restart", failed.string()}, failed.string() + "_r.log"), 0)
      << slurp(failed.string() + "_r.log");
  expectSameOutputs(out, failed);
}

// Fluid with no walls under gravity falls out of the domain: more than 1 %
// of it (run.max_lost_fraction) lost stops the run, naming the last one.
TEST(Failure, ParticlesLeavingTheDomainStopTheRun) {
  const fs::path c = fs::path(::testing::TempDir()) / "sphfsi_restart_lost.toml";
  std::ofstream(c) << R"([case]
name = "falling"
dimension = 2
[fluid]
sound_speed = 20.0
[numerics]
spacing = 0.02
end_time = 1.0
[[fluid_block]]
min = [0.0, 0.1]
max = [0.2, 0.3]
[domain]
min = [-0.1, 0.0]
max = [0.3, 0.4]
)";
  expectFailure(c, "lost", 5,
                {"have left the domain at step", "(ymin ", "run.max_lost_fraction = 0.01",
                 "the last, id", "through the domain's ymin face at",
                 "name that face in [domain] outflow", "the domain may not hold the flow"});
}

// A dam break with c0 = 1 m/s (half the 2 m/s the flow reaches): the fluid
// compresses, the sound speed climbs and dt falls. With the floor raised to
// a fifth of the first dt (and no limit on lost particles, which such a
// flow also sheds through the floor) the run stops there, and the message
// blames c0 against the observed v_max.
TEST(Failure, DtCollapseNamesTheLimitAndTheLikelyCause) {
  const fs::path c =
      makeCase("dambreak2d", "dt",
               {{"spacing = 0.0025", "spacing = 0.01"},
                {"max_velocity = 2.8 ", "sound_speed = 1.0 "},
                {"end_time = 0.23", "end_time = 0.3"},
                {"[physics]", "[run]\nmin_dt_ratio = 0.2\nmax_lost_fraction = 1.0\n\n[physics]"}});
  expectFailure(c, "dt", 6,
                {"dt collapsed at step", "run.min_dt_ratio", "limited by", "has the largest",
                 "below 10 x the observed v_max"},
                {}, {});
}

// The elastic gate whose Newton solves may take one iteration only
// (-gate_snes_max_it 1, a neo-Hookean material needs more): the solid's
// step fails, and the run stops naming the solid, the step and an element.
TEST(Failure, StructureNewtonDivergenceStopsTheRun) {
  std::vector<std::pair<std::string, std::string>> edits = kGate;
  edits.push_back(
      {"[[solid.probe]]", "[petsc]\noptions = \"-gate_snes_max_it 1\"\n\n[[solid.probe]]"});
  expectFailure(makeCase("elastic_gate2d", "newton", edits), "newton", 7,
                {"the structure solver failed at step", "solid 'gate'", "did not converge",
                 "at the last Newton iterate element"});
}

// A restart from something that is not a checkpoint of the case: exit code
// 2 and a message naming the file; nothing written.
TEST(Restart, BadCheckpointsAreRefusedWithTheReason) {
  const fs::path dir = outDir("bad");
  fs::create_directories(dir / "checkpoints");
  const fs::path junk = dir / "checkpoints" / "checkpoint_000000001.h5";
  std::ofstream(junk) << "not HDF5\n";
  const fs::path log = dir.string() + ".log";
  EXPECT_EQ(runSphfsi({"restart", junk.string()}, log), 2);
  EXPECT_NE(slurp(log).find(junk.string() + ": error: not a checkpoint"), std::string::npos)
      << slurp(log);
  EXPECT_EQ(runSphfsi({"restart", (dir / "nothing").string()}, log), 2);
  EXPECT_NE(slurp(log).find("no such checkpoint"), std::string::npos) << slurp(log);
  fs::remove(junk);
  EXPECT_EQ(runSphfsi({"restart", dir.string()}, log), 2);
  EXPECT_NE(slurp(log).find("no checkpoints in"), std::string::npos) << slurp(log);
  // A checkpoint of the floating box continued with a case of another body.
  const fs::path box = makeCase("floating_box2d", "box_bad", kBox);
  const fs::path run = outDir("bad_run");
  ASSERT_EQ(runSphfsi({"run", box.string(), "-o", run.string(), "--checkpoint-every", "50"},
                      run.string() + ".log"),
            0);
  const fs::path other = makeCase("floating_box2d", "box_renamed",
                                  {{"spacing = 0.005", "spacing = 0.01"},
                                   {"end_time = 4.0", "end_time = 0.15"},
                                   {"name = \"box\"", "name = \"crate\""}});
  EXPECT_EQ(runSphfsi({"restart", run.string(), "--case", other.string()}, log), 2);
  EXPECT_NE(slurp(log).find("its structures are not this case's"), std::string::npos) << slurp(log);
}

// The same on a real full disk where the machine allows it (root, tmpfs):
// a 560 kB tmpfs fills during the run (its outputs and checkpoints need
// about 800 kB); the run stops with exit code 8 naming the file; after the
// tmpfs is grown ("space is back") the restart ends like the uninterrupted
// run.
TEST(Restart, RealFullDiskOnATmpfs) {
  const fs::path c = makeCase("floating_box2d", "box_tmpfs", kBox);
  const fs::path ref = outDir("tmpfs_ref");
  ASSERT_EQ(runSphfsi({"run", c.string(), "-o", ref.string()}, ref.string() + ".log"), 0);
  const fs::path mnt = outDir("tmpfs_mount");
  fs::create_directories(mnt);
  auto mount = [&](const char* size) {
    return std::system(("mount -t tmpfs -o size=" + std::string(size) + " tmpfs " + mnt.string() +
                        " 2>/dev/null")
                           .c_str()) == 0;
  };
  struct Unmount {
    fs::path m;
    ~Unmount() { (void)std::system(("umount " + m.string() + " 2>/dev/null").c_str()); }
  };
  const fs::path out = mnt / "run";
  const fs::path log = fs::path(::testing::TempDir()) / "sphfsi_restart_tmpfs.log";
  // The disk fills at other points of the run for other sizes: in the
  // middle of a checkpoint's HDF5 file at 580k and 620k, where HDF5's
  // ending crashed on the file it could not close (exit 139 instead of 8).
  for (const char* size : {"580k", "620k"}) {
    if (getuid() != 0 || !mount(size))
      GTEST_SKIP() << "no tmpfs can be mounted here (needs root); the injected full disk is tested";
    const Unmount once{mnt};
    EXPECT_EQ(runSphfsi({"run", c.string(), "-o", out.string(), "--checkpoint-every", "100"}, log),
              8)
        << size << ": " << slurp(log);
  }
  ASSERT_TRUE(mount("560k"));
  const Unmount unmount{mnt};
  EXPECT_EQ(runSphfsi({"run", c.string(), "-o", out.string(), "--checkpoint-every", "100"}, log), 8)
      << slurp(log);
  EXPECT_NE(slurp(log).find("cannot write"), std::string::npos) << slurp(log);
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  ASSERT_FALSE(checkpoints(out).empty()) << slurp(log);
  ASSERT_EQ(std::system(("mount -o remount,size=8m " + mnt.string()).c_str()), 0);
  const fs::path rlog = fs::path(::testing::TempDir()) / "sphfsi_restart_tmpfs_r.log";
  ASSERT_EQ(runSphfsi({"restart", out.string()}, rlog), 0) << slurp(rlog);
  expectSameOutputs(ref, out);
}
