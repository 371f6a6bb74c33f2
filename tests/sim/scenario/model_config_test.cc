// ModelConfig: the surface models' point-shell spacing a scenario run uses.

#include <gtest/gtest.h>

#include "haptics/satellite_layout.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_world.h"

namespace hapnav::sim {
namespace {

Scenario ScenarioWithTool() {
  Scenario s;
  s.tool.radius_m = 1e-3;
  s.tool.length_m = 45e-3;
  return s;
}

TEST(ModelConfig, TheShellFollowsTheFieldsSpacingUnlessTheScenarioGivesOne) {
  Scenario s = ScenarioWithTool();
  ScenarioWorld w;
  w.finest_field_spacing_m = 0.2e-3;
  EXPECT_EQ(ModelConfig(s, w).pointshell_spacing_m, 0.2e-3);
  s.pointshell_spacing_m = 0.5e-3;
  EXPECT_EQ(ModelConfig(s, w).pointshell_spacing_m, 0.5e-3);
}

TEST(ModelConfig, AVeryFineFieldGivesTheFinestShellThePointCapAllows) {
  // A mesh voxelised at 1 µm would ask for 2.9e8 points on this tool: the default spacing is
  // coarsened to the cap, so the run builds its shell instead of refusing inside the run.
  const Scenario s = ScenarioWithTool();
  ScenarioWorld w;
  w.finest_field_spacing_m = 1e-6;
  const haptics::SatelliteSet shell = haptics::MakePointShell(s.tool, ModelConfig(s, w).pointshell_spacing_m);
  EXPECT_LE(shell.points.size(), static_cast<std::size_t>(haptics::kMaxPointShellPoints));
  // …and no coarser than it needs to be: within one point of the cap.
  EXPECT_GE(shell.points.size() + 1, static_cast<std::size_t>(haptics::kMaxPointShellPoints));
}

}  // namespace
}  // namespace hapnav::sim
