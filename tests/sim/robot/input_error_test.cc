// InputError: one line, "FUNCTION: FILE:LINE:COLUMN: KEY: reason", the parts that are known.
#include "sim/common/input_error.h"

#include <gtest/gtest.h>

#include <string>
#include <type_traits>

#include "sim/io/mesh_loader.h"
#include "sim/io/volume_loader.h"
#include "sim/io/yaml_reader.h"
#include "sim/robot/robot_model.h"

namespace hapnav::sim {
namespace {

TEST(InputError, MessageHoldsTheKnownPartsOfThePlace) {
  EXPECT_STREQ(InputError({"a.yaml", 12, 9, "haptics.aura"}, "expected a number").what(),
               "a.yaml:12:9: haptics.aura: expected a number");
  EXPECT_STREQ(InputError({"a.yaml", 0, 0, "cameras"}, "none").what(), "a.yaml: cameras: none");
  EXPECT_STREQ(InputError({"a.yaml", 0, 0, ""}, "no such file").what(), "a.yaml: no such file");
  EXPECT_STREQ(InputError({"", 0, 0, ""}, "bare").what(), "bare");
  EXPECT_STREQ(InputError({"x.stl", 0, 0, ""}, "cannot read", "LoadMesh").what(), "LoadMesh: x.stl: cannot read");
}

TEST(InputError, ALibrarysMultiLineReasonBecomesOneLine) {
  const InputError e({"v.nrrd", 0, 0, ""}, "trouble\n[nrrd] reading\r\nmore\n");
  EXPECT_EQ(std::string(e.what()).find_first_of("\r\n"), std::string::npos) << e.what();
  EXPECT_EQ(e.reason(), "trouble [nrrd] reading  more");
  EXPECT_EQ(e.place().file, "v.nrrd");
}

TEST(InputError, EveryLoaderErrorIsOne) {
  // main maps InputError to exit status 2: the loaders' and the config reader's errors must be one.
  static_assert(std::is_base_of_v<InputError, ConfigError>);
  static_assert(std::is_base_of_v<InputError, MeshLoadError>);
  static_assert(std::is_base_of_v<InputError, VolumeLoadError>);
  static_assert(std::is_base_of_v<InputError, RobotModelError>);
  EXPECT_STREQ(VolumeLoadError("v.nrrd", "file is empty").what(), "LoadLabelVolume: v.nrrd: file is empty");
  EXPECT_EQ(VolumeLoadError("v.nrrd", "file is empty").file(), "v.nrrd");
  const ConfigError c({"s.yaml", 3, 1, "run.rate"}, "must be 1000 Hz");
  const InputError& as_input = c;
  EXPECT_EQ(as_input.place().key, "run.rate");
}

}  // namespace
}  // namespace hapnav::sim
