// OutputFile, the file every sink writes: whole lines reach the disk while it is open, a full disk is
// an error when the buffered data cannot be stored, and two sinks given one path are refused at the
// second open instead of interleaving.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "percept/node.hpp"
#include "percept/output_file.hpp"

namespace percept {
namespace {

using ::testing::HasSubstr;

std::filesystem::path fresh_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("percept_output_file_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(OutputFile, WritesWholeLinesAndCreatesItsFolder) {
  const auto dir = fresh_dir("lines");
  OutputFile f((dir / "sub/a.csv").string());
  f.write("t,x\n");
  f.write("0,1\n");
  f.close();
  EXPECT_EQ(slurp(dir / "sub/a.csv"), "t,x\n0,1\n");
  std::filesystem::remove_all(dir);
}

TEST(OutputFile, WholeLinesReachTheFileWhileItIsOpen) {
  // What a run killed outright leaves: the file as it is on disk while still open. The first line is
  // held; a write a second later stores both, whole; a batch of 64 KiB is stored at once.
  const auto dir = fresh_dir("open");
  const auto path = dir / "a.csv";
  OutputFile f(path.string());
  f.write("t,x\n");
  ::usleep(1'100'000);
  f.write("0,1\n");
  EXPECT_EQ(slurp(path), "t,x\n0,1\n");
  const std::string row = "0.5,123456789\n";
  std::string batch;
  while (batch.size() < 64 * 1024) batch += row;
  f.write(batch);
  EXPECT_EQ(slurp(path).size(), 8 + batch.size());
  f.write(row);  // held again, until close()
  f.close();
  EXPECT_EQ(slurp(path).size(), 8 + batch.size() + row.size());
  std::filesystem::remove_all(dir);
}

TEST(OutputFile, AFullDiskIsAnErrorNamingThePath) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  OutputFile f("/dev/full");
  f.write("a line that fits in the buffer\n");
  try {
    f.close();
    FAIL() << "closing /dev/full reported nothing";
  } catch (const NodeError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot write '/dev/full'"));
  }
}

TEST(OutputFile, TwoOpenOnOnePathAreRefusedAndThePathIsFreeAgainAfterClose) {
  const auto dir = fresh_dir("twice");
  const std::string path = (dir / "frames.csv").string();
  {
    OutputFile first(path);
    first.write("from the first\n");
    try {
      OutputFile second((dir / "." / "frames.csv").string());  // the same file under another spelling
      FAIL() << "a second open of " << path << " was accepted";
    } catch (const NodeError& e) {
      EXPECT_THAT(e.what(), HasSubstr("is already being written by another output of this run"));
    }
    OutputFile moved = std::move(first);  // the claim moves with the file
    moved.write("still the first\n");
  }
  EXPECT_EQ(slurp(path), "from the first\nstill the first\n");
  OutputFile again(path);  // closed by the destructor: free again
  again.close();
  OutputFile discard_a("/dev/null"), discard_b("/dev/null");  // a device is no file two sinks could garble
  discard_a.close();
  discard_b.close();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace percept
