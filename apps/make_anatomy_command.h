#pragma once
// `hapnav make-anatomy`: writes the synthetic cerebellopontine-angle anatomy (meshes, label
// volume, label table).

#include <CLI/CLI.hpp>

namespace hapnav::apps {

void AddMakeAnatomyCommand(CLI::App& app, int* exit_code);

}  // namespace hapnav::apps
