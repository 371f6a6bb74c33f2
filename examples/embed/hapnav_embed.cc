// hapnav inside another program: load a label volume, make one label untouchable and feel it
// with the paper's max_normal model along a straight approach. Prints one CSV row per step:
// the tool tip's distance travelled (mm), the force magnitude (N) and the satellites in contact.
//
//   hapnav_embed VOLUME LABEL
//
// The tool (hapnav's default: 1 mm radius, 10 mm long, 2 mm aura, 350 N/m) points along −x and
// moves in +x along the line through the centre of the label's first object, from 20 mm before the
// object's box to its centre. Exits 2 on bad input with the loader's message.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

#include "haptics/connected_objects.h"
#include "haptics/force_model.h"
#include "haptics/untouchable_field.h"
#include "haptics/voxel_distance_field.h"
#include "sim/common/input_error.h"
#include "sim/io/volume_loader.h"

namespace hh = hapnav::haptics;

// The label volume at `path`, or exit 2 with the loader's message (file and reason): an intensity
// image (a CT or MR scan given by mistake) is refused as hapnav's commands refuse it.
hapnav::sim::LoadedVolume LoadOrExit(const char* path) {
  try {
    hapnav::sim::LoadedVolume volume = hapnav::sim::LoadLabelVolume(path);
    hapnav::sim::CheckLabelMap(volume, path);
    return volume;
  } catch (const hapnav::sim::InputError& e) {
    std::cerr << e.what() << '\n';
    std::exit(2);
  }
}

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: hapnav_embed VOLUME LABEL\n";
    return 2;
  }
  const hapnav::sim::LoadedVolume loaded = LoadOrExit(argv[1]);
  const long label = std::strtol(argv[2], nullptr, 10);
  const hh::ObjectMap objects = hh::FindObjects(loaded.volume);
  int object_id = 0;
  for (const hh::VolumeObject& object : objects.objects) {
    if (object.label == label) {
      object_id = object.id;
      break;
    }
  }
  if (object_id == 0) {
    std::cerr << argv[1] << ": no voxel carries label " << argv[2] << '\n';
    return 2;
  }

  hh::UntouchableField untouchable;
  const int index = untouchable.AddObject(
      std::make_shared<hh::VoxelDistanceField>(hh::VoxelDistanceField::FromObject(loaded.volume, objects, object_id)),
      "label " + std::string(argv[2]));
  untouchable.Mark(index);

  // The object's box in the world: the centre, and the start 20 mm before its lowest x.
  const hh::VolumeObject& object = objects.object(object_id);
  const hh::Vec3 a = loaded.volume.IndexToWorld(object.min_index.cast<double>());
  const hh::Vec3 b = loaded.volume.IndexToWorld(object.max_index.cast<double>());
  const hh::Vec3 centre_W = 0.5 * (a + b);
  const hh::Vec3 start_W(std::min(a.x(), b.x()) - 20e-3, centre_W.y(), centre_W.z());

  hh::ForceModel model = hh::MakeForceModel(hh::ForceModelKind::kMaxNormal, hh::HapticsConfig{});
  hh::Pose X_WT = hh::Pose::Identity();
  X_WT.linear() = Eigen::AngleAxisd(-M_PI / 2, hh::Vec3::UnitY()).toRotationMatrix();  // tool +z → world −x
  std::cout << "travel_mm,force_N,contacts\n";
  const int steps = 200;
  for (int i = 0; i <= steps; ++i) {
    const double s = static_cast<double>(i) / steps;
    X_WT.translation() = start_W + s * (centre_W - start_W);
    const hh::ForceResult r = model.Evaluate(X_WT, untouchable);
    std::cout << s * (centre_W - start_W).norm() * 1e3 << ',' << r.force_W.norm() << ',' << r.contacts << '\n';
  }
  return 0;
}
