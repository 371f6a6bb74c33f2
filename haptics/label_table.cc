#include "haptics/label_table.h"

#include <stdexcept>
#include <utility>

namespace hapnav::haptics {

void LabelTable::Add(LabelInfo info) {
  if (info.id == 0) {
    throw std::invalid_argument("LabelTable::Add: label id 0 is reserved for background (name '" + info.name + "')");
  }
  if (info.name.empty()) {
    throw std::invalid_argument("LabelTable::Add: label " + std::to_string(info.id) + " has an empty name");
  }
  if (const LabelInfo* other = Find(info.id)) {
    throw std::invalid_argument("LabelTable::Add: duplicate label id " + std::to_string(info.id) + " ('" + info.name +
                                "', already used by '" + other->name + "')");
  }
  if (const LabelInfo* other = FindByName(info.name)) {
    throw std::invalid_argument("LabelTable::Add: duplicate label name '" + info.name + "' (id " +
                                std::to_string(info.id) + ", already used by id " + std::to_string(other->id) + ")");
  }
  entries_.push_back(std::move(info));
}

const LabelInfo* LabelTable::Find(Label id) const {
  for (const LabelInfo& entry : entries_) {
    if (entry.id == id) return &entry;
  }
  return nullptr;
}

const LabelInfo* LabelTable::FindByName(std::string_view name) const {
  for (const LabelInfo& entry : entries_) {
    if (entry.name == name) return &entry;
  }
  return nullptr;
}

}  // namespace hapnav::haptics
