#pragma once
// Names and display colours of the labels of a label volume (e.g. from a .seg.nrrd header).

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "haptics/label_volume.h"

namespace hapnav::haptics {

/// One label: its value in the volume, a unique human-readable name and an 8-bit sRGB colour.
struct LabelInfo {
  Label id = 0;                       ///< label value, non-zero (0 is background)
  std::string name;                   ///< unique, non-empty, compared exactly (case-sensitive)
  std::array<std::uint8_t, 3> rgb{};  ///< display colour, sRGB 0–255
};

/// A small table of labels kept in insertion order. Lookups are linear scans: tables hold tens of
/// entries and are read when loading or marking, never on the 1 kHz path.
class LabelTable {
 public:
  /// Appends `info`. Throws std::invalid_argument when `info.id` is 0 (reserved for background),
  /// when the id or the name is already in the table, or when the name is empty; the table is
  /// unchanged then.
  void Add(LabelInfo info);

  /// The entry with this id, or nullptr when there is none. The pointer is valid until the next Add.
  const LabelInfo* Find(Label id) const;
  /// The entry with exactly this name, or nullptr when there is none (valid until the next Add).
  const LabelInfo* FindByName(std::string_view name) const;

  /// All entries, in insertion order.
  const std::vector<LabelInfo>& entries() const { return entries_; }

 private:
  std::vector<LabelInfo> entries_;
};

}  // namespace hapnav::haptics
