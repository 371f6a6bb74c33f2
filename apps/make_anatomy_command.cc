#include "apps/make_anatomy_command.h"

#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "apps/command_output.h"
#include "apps/option_parsing.h"
#include "apps/usage_error.h"
#include "sim/common/staged_output.h"
#include "sim/io/label_table_file.h"
#include "sim/io/mesh_writer.h"
#include "sim/io/volume_writer.h"
#include "sim/scenario/cpa_anatomy.h"

namespace hapnav::apps {
namespace {

struct Flags {
  std::string out = "models/anatomy";
  double voxel_size = 0.25e-3;
};

int Run(const Flags& f) {
  RequirePositive("--voxel-size", f.voxel_size);
  if (f.voxel_size < 0.05e-3) throw UsageError(fmt::format("--voxel-size: must be >= 5e-05 m, got {}", f.voxel_size));
  const std::vector<sim::AnatomyPart> parts = sim::MakeCpaAnatomy();
  std::vector<std::string> files = {"cpa_labels.nrrd", "cpa_labels.yaml"};
  for (const sim::AnatomyPart& p : parts) files.push_back(p.label.name + ".obj");
  const std::unique_ptr<sim::StagedOutput> out = OpenOutputDir(f.out, files);
  for (const sim::AnatomyPart& p : parts) sim::WriteObj(p.mesh, p.label.name, out->Reserve(p.label.name + ".obj"));
  std::cout << "voxelising at " << f.voxel_size * 1e3 << " mm ..." << std::endl;
  const haptics::LabelVolume volume = sim::VoxelizeAnatomy(parts, f.voxel_size);
  sim::WriteLabelVolume(volume, out->Reserve("cpa_labels.nrrd"));
  sim::WriteLabelTable(sim::AnatomyLabelTable(parts), out->Reserve("cpa_labels.yaml"));
  out->Commit();
  std::cout << fmt::format("wrote {} meshes, cpa_labels.nrrd ({}×{}×{} voxels of {} mm) and cpa_labels.yaml in {}\n",
                           parts.size(), volume.dims().x(), volume.dims().y(), volume.dims().z(), f.voxel_size * 1e3,
                           f.out);
  return 0;
}

}  // namespace

void AddMakeAnatomyCommand(CLI::App& app, int* exit_code) {
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand(
      "make-anatomy",
      "Write the synthetic cerebellopontine-angle anatomy (the paper's Fig. 5 case): brainstem, facial, "
      "vestibulocochlear and trigeminal nerves, a vessel and a tumour, as OBJ meshes (m), a gzip NRRD label "
      "volume and a YAML label table. Deterministic.");
  cmd->add_option("--out", flags->out, "output directory")->capture_default_str();
  cmd->add_option("--voxel-size", flags->voxel_size, "voxel size of the label volume (m)")->capture_default_str();
  cmd->callback([flags, exit_code] { *exit_code = Run(*flags); });
}

}  // namespace hapnav::apps
