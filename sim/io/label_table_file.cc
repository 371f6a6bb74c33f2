#include "sim/io/label_table_file.h"

#include <fmt/format.h>

#include <fstream>
#include <stdexcept>

#include "sim/io/yaml_reader.h"

namespace hapnav::sim {

haptics::LabelTable ReadLabelTable(const std::filesystem::path& file) {
  const YamlMap root = YamlMap::LoadFile(file);
  haptics::LabelTable table;
  for (const YamlMap& entry : root.Maps("labels")) {
    haptics::LabelInfo info;
    info.id = entry.Integer("id");
    info.name = entry.String("name");
    const haptics::Vec3 rgb = entry.Vector3("color", haptics::Vec3(200, 200, 200));
    for (int c = 0; c < 3; ++c) {
      if (rgb[c] < 0 || rgb[c] > 255 || rgb[c] != static_cast<int>(rgb[c])) {
        entry.Fail("color", "components must be integers 0..255");
      }
      info.rgb[c] = static_cast<std::uint8_t>(rgb[c]);
    }
    entry.Finish();
    try {
      table.Add(info);
    } catch (const std::invalid_argument& e) {
      entry.Fail("id", e.what());
    }
  }
  root.Finish();
  return table;
}

void WriteLabelTable(const haptics::LabelTable& table, const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("WriteLabelTable: cannot open " + file.string() + " for writing");
  out << "# hapnav label table: id, name, display colour (0..255)\nlabels:\n";
  for (const haptics::LabelInfo& l : table.entries()) {
    out << fmt::format("  - {{id: {}, name: {}, color: [{}, {}, {}]}}\n", l.id, l.name, l.rgb[0], l.rgb[1], l.rgb[2]);
  }
  if (!out) throw std::runtime_error("WriteLabelTable: writing " + file.string() + " failed");
}

}  // namespace hapnav::sim
