#pragma once
// The setup steps of a command — loading a volume, finding its objects, voxelising a mesh,
// building a distance field — told to a listener the command sets (apps/progress_bar.h shows
// them on a terminal). Steps are reported as they begin, those of parallel builds
// (sim/common/parallel_builds.h) from their worker threads, one call at a time; the simulation
// never reads the listener, so results do not depend on it.
#include <functional>
#include <string>

namespace hapnav::sim {

/// Called as a setup step begins, with what it does ("distance field of facial_nerve: 96 x 80 x
/// 200 voxels"), its number in its phase and the phase's count (1 ≤ index ≤ count).
using SetupListener = std::function<void(const std::string& step, int index, int count)>;

/// Sets the process's listener (empty: none). Set once by a command before it builds anything.
void SetSetupListener(SetupListener listener);

/// Tells the listener, if any, that a step begins. Safe from several threads: the listener is
/// called by one at a time.
void ReportSetupStep(const std::string& step, int index = 1, int count = 1);

}  // namespace hapnav::sim
