#pragma once
// Label tables as YAML: a list of {id, name, color: [r, g, b]} (colour 0..255).

#include <filesystem>

#include "haptics/label_table.h"

namespace hapnav::sim {

/// Throws ConfigError (file, line, key) for a bad file, duplicate ids or names.
haptics::LabelTable ReadLabelTable(const std::filesystem::path& file);
/// Throws std::runtime_error naming the file when it cannot be written.
void WriteLabelTable(const haptics::LabelTable& table, const std::filesystem::path& file);

}  // namespace hapnav::sim
