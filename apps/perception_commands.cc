#include "apps/perception_commands.h"

#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "apps/command_output.h"
#include "apps/option_parsing.h"
#include "apps/usage_error.h"
#include "perception/click_marker.h"
#include "perception/region_images.h"
#include "perception/region_labeler.h"
#include "sim/common/input_file.h"
#include "sim/common/memory_budget.h"
#include "sim/common/staged_output.h"
#include "sim/io/image_header.h"
#include "sim/io/yaml_reader.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_view.h"
#include "sim/scenario/view_report.h"

namespace hapnav::apps {
namespace {

sim::Scenario Load(const std::string& file) {
  try {
    return sim::LoadScenario(file);
  } catch (const sim::ConfigError& e) {
    throw UsageError(e.what());
  }
}

// The camera named by --camera (the first without it).
const sim::CameraSpec& Camera(const sim::Scenario& s, const std::string& camera) {
  try {
    return sim::FindCamera(s, camera);
  } catch (const sim::ConfigError& e) {
    throw UsageError(std::string("--camera: ") + e.what());
  }
}

// Errors about the files the scenario names are sim::InputError (exit status 2, main).
sim::ScenarioView Perceive(const sim::Scenario& s, const std::string& camera) {
  return sim::PerceiveScenario(s, Camera(s, camera).name);
}

void Write(sim::StagedOutput& out, const std::string& name, const cv::Mat& image) {
  const auto dot = name.rfind('.');
  sim::WriteImage(image, name.substr(dot), out.Open(name));
}

// ---------------------------------------------------------------------------------------------
// snapshot

struct SnapshotFlags {
  std::string scenario;
  std::string camera;
  std::string out;
};

int Snapshot(const SnapshotFlags& f) {
  const sim::Scenario s = Load(f.scenario);
  const sim::ScenarioView view = Perceive(s, f.camera);
  const std::unique_ptr<sim::StagedOutput> out = OpenOutputDir(
      f.out, {"colour.png", "depth_um.png", "depth.tiff", "labels.png", "overlay.png", "marked.png", "regions.csv"});
  int clipped = 0;
  Write(*out, "colour.png", view.view.colour);
  Write(*out, "depth_um.png", sim::DepthToMicrometres16(view.view.depth, &clipped));
  Write(*out, "depth.tiff", view.view.depth);
  Write(*out, "labels.png", perception::ColourCodeLabels(view.regions.labels));
  Write(*out, "overlay.png", perception::DrawRegionBorders(view.view.colour, view.regions.labels));
  const std::vector<sim::RegionObjectColumns> objects = sim::RegionObjects(view);
  std::vector<std::string> written = {"colour.png", "depth_um.png", "depth.tiff", "labels.png", "overlay.png"};
  int marked_regions = 0;
  if (view.map) {
    // Tint the regions whose winner is untouchable at the start of a run (voxel map, not ids).
    const std::vector<bool> marked = sim::MarkedAtStart(s, view);
    std::vector<bool> tinted(static_cast<std::size_t>(view.regions.region_count()) + 1, false);
    for (int r = 1; r <= view.regions.region_count(); ++r) {
      const int winner = objects[static_cast<std::size_t>(r - 1)].object;
      tinted[static_cast<std::size_t>(r)] = winner > 0 && marked[static_cast<std::size_t>(winner)];
      marked_regions += tinted[static_cast<std::size_t>(r)];
    }
    Write(*out, "marked.png", perception::TintRegions(view.view.colour, view.regions.labels, tinted));
    written.push_back("marked.png");
  }
  sim::WriteRegionsCsv(view.regions, view.map ? &objects : nullptr, out->Open("regions.csv"));
  written.push_back("regions.csv");
  out->Commit();
  const perception::CameraIntrinsics& k = view.camera.camera.intrinsics;
  std::cout << fmt::format("{}: camera {} ({}x{} px), {} regions", s.file.stem().string(), view.camera.name, k.width,
                           k.height, view.regions.region_count());
  if (view.map) std::cout << fmt::format(", {} of them on untouchable objects", marked_regions);
  std::cout << '\n';
  if (clipped > 0) {
    std::cerr << fmt::format(
        "hapnav snapshot: {} pixels lie deeper than 65.535 mm and are 0 in depth_um.png "
        "(depth.tiff has them)\n",
        clipped);
  }
  if (!view.map) std::cerr << "hapnav snapshot: the scenario has no label volume: no marked.png, no object columns\n";
  for (const std::string& name : written) std::cout << "wrote " << out->FinalPath(name).string() << '\n';
  return 0;
}

// ---------------------------------------------------------------------------------------------
// click

struct ClickFlags {
  std::string scenario;
  std::string camera;
  std::string at;
};

std::pair<int, int> ParsePixel(const std::string& text) {
  const std::vector<std::string> parts = SplitList(text);
  auto integer = [&](const std::string& p) {
    char* end = nullptr;
    const long v = std::strtol(p.c_str(), &end, 10);
    if (p.empty() || end != p.c_str() + p.size() || v < -1000000 || v > 1000000) {
      throw UsageError("--at: expected U,V (two integers, column and row in pixels), got '" + text + "'");
    }
    return static_cast<int>(v);
  };
  if (parts.size() != 2) throw UsageError("--at: expected U,V (column and row in pixels), got '" + text + "'");
  return {integer(parts[0]), integer(parts[1])};
}

int Click(const ClickFlags& f) {
  const auto [u, v] = ParsePixel(f.at);
  const sim::Scenario s = Load(f.scenario);
  // The size is known before rendering: check the pixel first.
  const sim::CameraSpec camera = Camera(s, f.camera);
  const perception::CameraIntrinsics& k = camera.camera.intrinsics;
  if (u < 0 || u >= k.width || v < 0 || v >= k.height) {
    throw UsageError(fmt::format("--at: pixel ({}, {}) lies outside the {}x{} image of camera '{}'", u, v, k.width,
                                 k.height, camera.name));
  }
  if (s.volume.file.empty()) {
    throw UsageError(s.file.string() +
                     ": world.anatomy.volume: a click needs a label volume to link regions to objects");
  }
  const sim::ScenarioView view = Perceive(s, camera.name);
  const int region = view.regions.RegionAt(u, v);
  std::cout << fmt::format("{}: camera {}, pixel ({}, {})\n", s.file.stem().string(), camera.name, u, v);
  if (region == 0) {
    std::cout << "background: no region here (no surface, or unlabelled); a click changes nothing\n";
    return 0;
  }
  const perception::RegionStats& r = view.regions.region(region);
  std::cout << fmt::format(
      "region {}: {} px, bounds x {}..{}, y {}..{}, mean colour ({:.0f}, {:.0f}, {:.0f}), mean "
      "depth {:.3f} mm\n",
      region, r.pixel_count, r.bounds.x, r.bounds.x + r.bounds.width - 1, r.bounds.y, r.bounds.y + r.bounds.height - 1,
      r.mean_rgb[0], r.mean_rgb[1], r.mean_rgb[2], r.mean_depth_m * 1e3);
  const perception::RegionLink& link = view.map->link(region);
  for (const perception::ObjectSupport& o : link.objects) {
    std::cout << fmt::format("  meets object {} ({}): {} px ({:.0f} %)\n", o.object_id, view.ObjectName(o.object_id),
                             o.pixel_count, 100.0 * o.pixel_count / link.object_pixels);
  }
  if (link.empty_space_pixels > 0) std::cout << fmt::format("  empty space: {} px\n", link.empty_space_pixels);
  const int winner = sim::RegionWinner(view, region);
  if (winner == 0) {
    haptics::UntouchableField none;
    perception::ClickMarker probe(*view.map, none, {});
    std::cout << probe.Click(u, v).message << '\n';
    return 0;
  }
  // Against untouchable.labels and .objects only: the file's own clicks are what is being designed.
  const bool marked = sim::MarkedAtStart(s, view, false)[static_cast<std::size_t>(winner)];
  std::cout << fmt::format(
      "object {} ({}): a click {} (it is {} by untouchable.labels/objects; the file's own "
      "clicks are not applied here)\n",
      winner, view.ObjectName(winner), marked ? "releases it" : "marks it untouchable",
      marked ? "untouchable" : "not untouchable");
  return 0;
}

// ---------------------------------------------------------------------------------------------
// label

struct LabelFlags {
  std::string image;
  std::string depth;
  std::string out;
  int min_region = perception::RegionLabelerConfig{}.min_region_pixels;
};

// Refuses an image whose header claims more pixels than the memory budget holds decoded, with
// `channels` bytes a pixel (sim/common/memory_budget.h DecodedImageBytes).
void RefuseImagePastBudget(const std::string& flag, const std::string& file, double channels) {
  const std::optional<sim::ImageSize> size = sim::ReadImageSize(file);
  if (!size) return;  // not a header hapnav reads: OpenCV says what is wrong
  if (const auto over =
          sim::OverMemoryBudget(sim::DecodedImageBytes(size->width, size->height, channels),
                                fmt::format("its {:.0f} x {:.0f} pixels (the header)", size->width, size->height))) {
    throw UsageError(flag + ": " + file + ": " + *over);
  }
}

int Label(const LabelFlags& f) {
  RequireAtLeast("--min-region", f.min_region, 1);
  // Before OpenCV opens them: a FIFO would block it, a directory gives no reason.
  if (const auto problem = sim::InputFileProblem(f.image)) throw UsageError("IMAGE: " + f.image + ": " + *problem);
  if (!f.depth.empty()) {
    if (const auto problem = sim::InputFileProblem(f.depth)) throw UsageError("--depth: " + f.depth + ": " + *problem);
  }
  // Before OpenCV decodes them: what their headers claim, against the memory budget.
  RefuseImagePastBudget("IMAGE", f.image, 3);
  if (!f.depth.empty()) RefuseImagePastBudget("--depth", f.depth, 4);
  const cv::Mat bgr = cv::imread(f.image, cv::IMREAD_COLOR);
  if (bgr.empty()) throw UsageError(f.image + ": cannot read the image (PNG or JPEG)");
  cv::Mat colour;
  cv::cvtColor(bgr, colour, cv::COLOR_BGR2RGB);
  cv::Mat depth;
  if (!f.depth.empty()) {
    try {
      depth = sim::ReadDepthImage(f.depth);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--depth: ") + e.what());
    }
    if (depth.size() != colour.size()) {
      throw UsageError(fmt::format("--depth: {} is {}x{}, the image {}x{}", f.depth, depth.cols, depth.rows,
                                   colour.cols, colour.rows));
    }
  } else {
    // Without depth every pixel is a surface at one depth: colour alone separates regions.
    depth = cv::Mat(colour.size(), CV_32FC1, cv::Scalar(1.0f));
  }
  perception::RegionLabelerConfig settings;
  settings.min_region_pixels = f.min_region;
  perception::RegionLabeler labeler(settings);
  const perception::RegionMap regions = labeler.Label(colour, depth);
  const std::unique_ptr<sim::StagedOutput> out = OpenOutputDir(f.out, {"labels.png", "overlay.png", "regions.csv"});
  Write(*out, "labels.png", perception::ColourCodeLabels(regions.labels));
  Write(*out, "overlay.png", perception::DrawRegionBorders(colour, regions.labels));
  sim::WriteRegionsCsv(regions, nullptr, out->Open("regions.csv"));
  out->Commit();
  const int unlabelled = colour.rows * colour.cols - cv::countNonZero(regions.labels);
  std::cout << fmt::format("{}: {}x{} px, {} regions, {} pixels unlabelled{}\n", f.image, colour.cols, colour.rows,
                           regions.region_count(), unlabelled, f.depth.empty() ? " (colour only: no --depth)" : "");
  for (const char* name : {"labels.png", "overlay.png", "regions.csv"}) {
    std::cout << "wrote " << out->FinalPath(name).string() << '\n';
  }
  return 0;
}

}  // namespace

void AddPerceptionCommands(CLI::App& app, int* exit_code) {
  {
    auto f = std::make_shared<SnapshotFlags>();
    CLI::App* cmd = app.add_subcommand(
        "snapshot",
        "Render a scenario camera's view of the tissue (offscreen, no display needed) and label it from colour and "
        "depth. Writes OUT/colour.png, OUT/depth_um.png (16-bit, micrometres, 0 = none), OUT/depth.tiff (float32, "
        "metres), OUT/labels.png (regions colour-coded), OUT/overlay.png (region borders on colour), OUT/marked.png "
        "(regions whose 3D object is untouchable at the run's start, tinted; from the 2D-3D voxel map) and "
        "OUT/regions.csv. Exits 2 on a bad scenario or camera. Guide: docs/perception.md.");
    cmd->add_option("SCENARIO", f->scenario, "scenario YAML file")->required();
    cmd->add_option("--camera", f->camera, "camera name (default: the scenario's first camera)");
    cmd->add_option("--out", f->out, "output directory")->required();
    cmd->callback([f, exit_code] { *exit_code = Snapshot(*f); });
  }
  {
    auto f = std::make_shared<ClickFlags>();
    CLI::App* cmd = app.add_subcommand(
        "click",
        "Say what a click at pixel U,V (column, row; 0,0 is the top-left pixel) of a scenario camera's view does: "
        "the region it hits, the 3D objects of the label volume behind that region, and which object the click "
        "marks untouchable or releases (or why nothing would change). Writes nothing. Exits 2 on a bad scenario, "
        "camera or pixel outside the image.");
    cmd->add_option("SCENARIO", f->scenario, "scenario YAML file")->required();
    cmd->add_option("--at", f->at, "the pixel U,V (column, row)")->required();
    cmd->add_option("--camera", f->camera, "camera name (default: the scenario's first camera)");
    cmd->callback([f, exit_code] { *exit_code = Click(*f); });
  }
  {
    auto f = std::make_shared<LabelFlags>();
    CLI::App* cmd = app.add_subcommand(
        "label",
        "Label any PNG or JPEG image into regions from colour and, with --depth, depth (a 16-bit PNG in "
        "micrometres, 0 = none, or a float TIFF in metres, of the image's size). Writes OUT/labels.png, "
        "OUT/overlay.png and OUT/regions.csv. Exits 2 on an unreadable image or depth.");
    cmd->add_option("IMAGE", f->image, "the image (PNG or JPEG)")->required();
    cmd->add_option("--depth", f->depth, "depth image: 16-bit PNG in um or float TIFF in m");
    cmd->add_option("--out", f->out, "output directory")->required();
    cmd->add_option("--min-region", f->min_region, "regions with fewer pixels merge into a neighbour")
        ->capture_default_str();
    cmd->callback([f, exit_code] { *exit_code = Label(*f); });
  }
}

}  // namespace hapnav::apps
