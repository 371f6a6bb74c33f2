// The memory budget (sim/common/memory_budget.h) and the image headers it reads (sim/io/image_header.h).
#include "sim/common/memory_budget.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sim/io/image_header.h"

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;

TEST(MemoryBudgetTest, RefusesPastTheBudgetWithTheEstimate) {
  EXPECT_DOUBLE_EQ(MemoryBudgetBytes(), 4.0 * kBytesPerGiB);
  EXPECT_FALSE(OverMemoryBudget(4.0 * kBytesPerGiB, "x"));  // the budget itself fits
  const auto over = OverMemoryBudget(5.0 * kBytesPerGiB, "the thing");
  ASSERT_TRUE(over);
  EXPECT_EQ(*over,
            "the thing would need about 5 GiB, more than the memory budget of 4 GiB (raise it with `hapnav "
            "--memory-budget GIB`)");
  EXPECT_TRUE(OverMemoryBudget(std::numeric_limits<double>::quiet_NaN(), "nan"));  // no estimate: refused
  EXPECT_TRUE(OverMemoryBudget(std::numeric_limits<double>::infinity(), "inf"));

  SetMemoryBudgetGiB(0.5);
  EXPECT_TRUE(OverMemoryBudget(600.0 * 1024 * 1024, "x"));
  EXPECT_NE(OverMemoryBudget(600.0 * 1024 * 1024, "x")->find("memory budget of 512 MiB"), std::string::npos);
  SetMemoryBudgetGiB(kDefaultMemoryBudgetGiB);
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_THROW(SetMemoryBudgetGiB(bad), std::invalid_argument) << bad;
  }
  EXPECT_DOUBLE_EQ(MemoryBudgetBytes(), 4.0 * kBytesPerGiB);
}

// The estimates are linear in their counts with the element sizes of memory_budget.cc; a 1290³
// int64 volume (the hostile header of tests/reliability/limits_test.py) is 16 bytes a voxel.
TEST(MemoryBudgetTest, EstimatesScaleWithTheirCounts) {
  EXPECT_DOUBLE_EQ(LabelVolumeBytes(1290.0 * 1290 * 1290, 8), 1290.0 * 1290 * 1290 * 16);
  EXPECT_DOUBLE_EQ(RunTableBytes(2000, 6, 6, 8), 2 * RunTableBytes(1000, 6, 6, 8));
  EXPECT_GT(RunTableBytes(1000, 6, 6, 8), RunTableBytes(1000, 6, 6, 1));
  EXPECT_DOUBLE_EQ(SatelliteBytes(2e9, 8), 1e9 * SatelliteBytes(2, 8));
  EXPECT_DOUBLE_EQ(MeshFieldBytes(10), 10 * MeshFieldBytes(1));
  EXPECT_DOUBLE_EQ(DecodedImageBytes(30000, 30000, 3), 9e8 * DecodedImageBytes(1, 1, 3));
}

// ReadImageSize gives what OpenCV decodes, for every format it reads, without decoding.
TEST(ImageHeaderTest, SizesMatchTheDecodedImages) {
  const fs::path dir = fs::temp_directory_path() / "hapnav_image_header_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const cv::Mat colour(37, 53, CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat depth(41, 29, CV_32FC1, cv::Scalar(0.5f));
  const cv::Mat depth16(23, 19, CV_16UC1, cv::Scalar(500));
  const std::pair<std::string, const cv::Mat*> files[] = {
      {"c.png", &colour}, {"c.jpg", &colour}, {"d.tiff", &depth}, {"d16.png", &depth16}, {"d16.tiff", &depth16}};
  for (const auto& [name, image] : files) {
    ASSERT_TRUE(cv::imwrite((dir / name).string(), *image)) << name;
    const auto size = ReadImageSize(dir / name);
    ASSERT_TRUE(size) << name;
    EXPECT_EQ(size->width, image->cols) << name;
    EXPECT_EQ(size->height, image->rows) << name;
  }
  std::ofstream(dir / "notes.txt") << "not an image\n";
  EXPECT_FALSE(ReadImageSize(dir / "notes.txt"));
  std::ofstream(dir / "cut.png", std::ios::binary) << std::string("\x89PNG\r\n\x1a\n\0\0", 10);
  EXPECT_FALSE(ReadImageSize(dir / "cut.png"));
  EXPECT_FALSE(ReadImageSize(dir / "missing.png"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hapnav::sim
