// InputFileProblem: what is not a regular file is named for what it is, without opening it.
#include "sim/common/input_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;

class InputFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hapnav_input_file_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(InputFiles, RegularFileAndALinkToOneAreAccepted) {
  std::ofstream(dir_ / "a.yaml") << "x: 1\n";
  fs::create_symlink(dir_ / "a.yaml", dir_ / "link.yaml");
  EXPECT_FALSE(InputFileProblem(dir_ / "a.yaml").has_value());
  EXPECT_FALSE(InputFileProblem(dir_ / "link.yaml").has_value());
  std::ofstream(dir_ / "empty.yaml");  // empty is still a file: its reader says what is wrong
  EXPECT_FALSE(InputFileProblem(dir_ / "empty.yaml").has_value());
}

TEST_F(InputFiles, EveryOtherKindIsNamed) {
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  fs::create_directory(dir_ / "folder.stl");
  fs::create_symlink(dir_ / "loop_b", dir_ / "loop_a");
  fs::create_symlink(dir_ / "loop_a", dir_ / "loop_b");
  fs::create_symlink(dir_ / "gone.nrrd", dir_ / "dangling.nrrd");
  std::ofstream(dir_ / "file") << "x";
  struct Case {
    fs::path path;
    std::string expect;
  };
  const Case cases[] = {
      {dir_ / "missing.yaml", "no such file"},
      {dir_ / "fifo", "is a FIFO (named pipe), not a regular file"},
      {dir_ / "folder.stl", "is a directory, not a file"},
      {dir_ / "loop_a", "is a symbolic link loop"},
      {dir_ / "dangling.nrrd", "is a symbolic link to a missing file"},
      {dir_ / "file" / "inside", "no such file (a component of the path is not a directory)"},
      {"/dev/null", "is a character device, not a regular file"},
  };
  for (const Case& c : cases) {
    const auto problem = InputFileProblem(c.path);
    ASSERT_TRUE(problem.has_value()) << c.path;
    EXPECT_EQ(problem->rfind(c.expect, 0), 0u) << c.path << ": " << *problem;
  }
}

}  // namespace
}  // namespace hapnav::sim
