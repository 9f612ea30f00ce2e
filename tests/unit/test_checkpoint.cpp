// The pieces of a checkpoint: the state bag's HDF5 file (what is written
// reads back to the bit; a failed write leaves the earlier file), and the
// histories resumed at a checkpoint's length (later rows cut off).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fsi/Error.hpp>
#include <fsi/LoadsH5.hpp>
#include <fsi/StateBag.hpp>
#include <fstream>
#include <limits>
#include <sph/io/CsvWriter.hpp>
#include <sph/io/WriteGuard.hpp>
#include <sstream>

namespace fs = std::filesystem;

namespace {

fs::path temp(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("sphfsi_ckpt_" + name);
  fs::remove_all(p);
  fs::remove_all(p.string() + ".tmp");
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(StateBag, WhatIsWrittenReadsBackToTheBit) {
  fsi::StateBag b;
  b.put("fluid/x0", {0.1, -2.5e-300, std::numeric_limits<double>::infinity(), 1.0 / 3.0});
  b.put("fluid/empty", {});
  b.putInts("fluid/id", {0, -1, std::numeric_limits<std::int64_t>::max()});
  b.putText("case/text", "[case]\nname = \"x\"\n\xc3\xa9\0end");  // bytes kept, NUL included
  b.putText("case/none", "");
  b.putReal("coupler/aitken_factor", 0.5);
  const fs::path p = temp("bag.h5");
  fsi::writeStateBag(b, p.string());
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
  const fsi::StateBag r = fsi::readStateBag(p.string());
  EXPECT_EQ(r.reals, b.reals);
  EXPECT_EQ(r.ints, b.ints);
  EXPECT_EQ(r.texts, b.texts);
  EXPECT_EQ(r.real1("coupler/aitken_factor"), 0.5);
  // A missing or mis-sized entry names itself and the file.
  try {
    (void)r.real("fluid/v0");
    FAIL();
  } catch (const fsi::Error& e) {
    EXPECT_NE(std::string(e.what()).find("fluid/v0"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos);
    EXPECT_EQ(e.kind(), fsi::Error::Kind::Input);
  }
  EXPECT_THROW((void)r.real("fluid/x0", 3), fsi::Error);
}

TEST(StateBag, AFailedWriteLeavesTheEarlierFileAndNoTemporary) {
  const fs::path p = temp("atomic.h5");
  fsi::StateBag first;
  first.put("a", {1.0, 2.0});
  fsi::writeStateBag(first, p.string());
  const std::string before = slurp(p);
  // The temporary name taken by a folder: HDF5 cannot create the file.
  fs::create_directory(p.string() + ".tmp");
  fsi::StateBag second;
  second.put("a", {3.0});
  EXPECT_THROW(fsi::writeStateBag(second, p.string()), sph::io::WriteError);
  EXPECT_EQ(slurp(p), before);
  EXPECT_EQ(fsi::readStateBag(p.string()).real("a"), (std::vector<double>{1.0, 2.0}));
}

TEST(StateBag, NotACheckpointIsAnInputError) {
  const fs::path p = temp("not.h5");
  std::ofstream(p) << "not HDF5\n";
  for (const fs::path& f : {p, temp("missing.h5")}) {
    try {
      (void)fsi::readStateBag(f.string());
      FAIL() << f;
    } catch (const fsi::Error& e) {
      EXPECT_EQ(e.kind(), fsi::Error::Kind::Input);
      EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos);
    }
  }
}

// A killed run wrote rows after its checkpoint: resuming at the
// checkpoint's length drops them, and the next rows follow the kept ones,
// so the file equals one written without the interruption.
TEST(CsvWriter, ResumedAtACheckpointsLengthCutsLaterRows) {
  const fs::path a = temp("a.csv"), b = temp("b.csv");
  std::uintmax_t at = 0;
  {
    sph::io::CsvWriter w(a, {"x"}), v(b, {"x"});
    for (int k = 0; k < 3; ++k) w.row(k, {0.5 * k}), v.row(k, {0.5 * k});
    at = v.bytes();
    v.row(99, {99});  // after the checkpoint: lost with the kill
    for (int k = 3; k < 6; ++k) w.row(k, {0.5 * k});
  }
  EXPECT_EQ(fs::file_size(b), at + std::string("99,99\n").size());
  {
    sph::io::CsvWriter v(b, {"x"}, at);
    for (int k = 3; k < 6; ++k) v.row(k, {0.5 * k});
  }
  EXPECT_EQ(slurp(a), slurp(b));
  // Another case's file, or one shorter than the checkpoint says, is refused.
  EXPECT_THROW(sph::io::CsvWriter(b, {"y"}, at), sph::io::WriteError);
  EXPECT_THROW(sph::io::CsvWriter(b, {"x"}, fs::file_size(b) + 1), sph::io::WriteError);
}

TEST(LoadsH5, ResumedAtACheckpointsRowsCutsLaterRows) {
  const fs::path a = temp("a.h5"), b = temp("b.h5");
  {
    fsi::LoadsH5 w(a.string(), {"Fx"}), v(b.string(), {"Fx"});
    for (int k = 0; k < 300; ++k) w.append(k, {2.0 * k}), v.append(k, {2.0 * k});
    v.append(-1, {-1});
    for (int k = 300; k < 310; ++k) w.append(k, {2.0 * k});
  }
  {
    fsi::LoadsH5 v(b.string(), {"Fx"}, 300);
    EXPECT_EQ(v.rows(), 300u);
    for (int k = 300; k < 310; ++k) v.append(k, {2.0 * k});
  }
  std::vector<std::string> ca, cb;
  std::vector<std::vector<double>> ra, rb;
  fsi::readLoadsH5(a.string(), ca, ra);
  fsi::readLoadsH5(b.string(), cb, rb);
  EXPECT_EQ(ca, cb);
  EXPECT_EQ(ra, rb);
  EXPECT_THROW(fsi::LoadsH5(b.string(), {"Fy"}, 10), sph::io::WriteError);
  EXPECT_THROW(fsi::LoadsH5(b.string(), {"Fx"}, 311), sph::io::WriteError);
}

}  // namespace
