// YamlMap::LoadFile refuses what yaml-cpp accepts silently: a key given twice (yaml-cpp keeps both
// and reads the first) and a path that is not a regular file (a FIFO would block the read).
#include "sim/io/yaml_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;

class YamlFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hapnav_yaml_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path Write(const std::string& text) {
    const fs::path p = dir_ / "a.yaml";
    std::ofstream(p) << text;
    return p;
  }
  std::string ErrorOf(const fs::path& p) {
    try {
      YamlMap::LoadFile(p);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

// "LINE:COL" of the n-th (0-based) occurrence of `what` in `text`, 1-based as messages give it.
std::string LineColumnOf(const std::string& text, const std::string& what, int n) {
  std::size_t at = text.find(what);
  for (int i = 0; i < n; ++i) at = text.find(what, at + 1);
  const std::size_t line_start = text.rfind('\n', at) == std::string::npos ? 0 : text.rfind('\n', at) + 1;
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
  return std::to_string(line) + ":" + std::to_string(at - line_start + 1);
}

TEST_F(YamlFiles, DuplicateKeysAreRefusedWithBothPlaces) {
  struct Case {
    std::string text, key, path;
  };
  const Case cases[] = {
      // A second section at the top: the one the issue saw ignored.
      {"haptics:\n  aura: 0.002\ntrajectory: {}\nhaptics:\n  aura: 0.005\n", "haptics:", "haptics"},
      // Inside a section, block and flow style.
      {"haptics:\n  aura: 0.002\n  margin: 0\n  aura: 0.003\n", "aura:", "haptics.aura"},
      {"haptics: {aura: 0.002, aura: 0.003}\n", "aura:", "haptics.aura"},
      // Inside a map that is an element of a list.
      {"world:\n  meshes:\n    - {file: a.stl, label: x}\n    - {file: b.stl, label: y, file: c.stl}\n",
       "file:", "world.meshes[1].file"},
  };
  for (const Case& c : cases) {
    const std::string error = ErrorOf(Write(c.text));
    // The occurrence that is the duplicate: the last one in the text.
    int count = 0;
    for (std::size_t at = c.text.find(c.key); at != std::string::npos; at = c.text.find(c.key, at + 1)) ++count;
    const int first = count - 2, second = count - 1;
    EXPECT_NE(error.find((dir_ / "a.yaml").string() + ":" + LineColumnOf(c.text, c.key, second) + ": " + c.path +
                         ": duplicate key"),
              std::string::npos)
        << c.text << "\n→ " << error;
    EXPECT_NE(error.find("first given at line " + LineColumnOf(c.text, c.key, first)), std::string::npos)
        << c.text << "\n→ " << error;
  }
}

TEST_F(YamlFiles, DistinctKeysAndRepeatedAliasesAreAccepted) {
  // The same key in two different maps, and one anchored map used twice, are not duplicates.
  const std::string text = "a: &pose {xyz: [0, 0, 1]}\nb: *pose\nc: {xyz: [1, 2, 3]}\nd: [{xyz: 1}, {xyz: 2}]\n";
  EXPECT_EQ(ErrorOf(Write(text)), "");
}

TEST_F(YamlFiles, KeysMustBePlainNames) {
  const std::string error = ErrorOf(Write("haptics:\n  ? [a, b]\n  : 1\n"));
  EXPECT_NE(error.find("haptics: a key must be a plain name"), std::string::npos) << error;
}

TEST_F(YamlFiles, DeepNestingIsWalkedOrRefusedWithoutACrash) {
  // yaml-cpp 0.7 parses up to its depth guard (its DepthGuard counts two per flow list: about 500
  // nested lists) and refuses deeper files as a syntax error; the duplicate-key walk keeps its own
  // stack, so what yaml-cpp accepts it walks.
  auto nested = [](int depth) { return "a: " + std::string(depth, '[') + std::string(depth, ']') + "\n"; };
  EXPECT_EQ(ErrorOf(Write(nested(400))), "");
  const std::string error = ErrorOf(Write(nested(20000)));
  EXPECT_NE(error.find("YAML syntax error"), std::string::npos) << error;
  // A duplicate at the bottom of a deep nest is still found.
  const std::string deep = "a: " + std::string(400, '[') + "{k: 1, k: 2}" + std::string(400, ']') + "\n";
  EXPECT_NE(ErrorOf(Write(deep)).find(": duplicate key"), std::string::npos);
}

TEST_F(YamlFiles, NotARegularFileIsRefusedBeforeItIsOpened) {
  ASSERT_EQ(::mkfifo((dir_ / "fifo.yaml").c_str(), 0600), 0);  // opening it to read would block
  fs::create_directory(dir_ / "folder.yaml");
  EXPECT_EQ(ErrorOf(dir_ / "fifo.yaml"),
            (dir_ / "fifo.yaml").string() + ": is a FIFO (named pipe), not a regular file");
  EXPECT_EQ(ErrorOf(dir_ / "folder.yaml"), (dir_ / "folder.yaml").string() + ": is a directory, not a file");
  EXPECT_EQ(ErrorOf(dir_ / "missing.yaml"), (dir_ / "missing.yaml").string() + ": no such file");
}

}  // namespace
}  // namespace hapnav::sim
