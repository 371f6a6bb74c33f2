#pragma once
// Strict reading of YAML configuration (yaml-cpp): every value is type-checked, numbers must be
// finite, and keys a reader does not consume are errors. Every error names the file, the line and
// the key path, e.g. "scenarios/a.yaml:12:9: haptics.aura: expected a number, got 'two'".
// A file must be a regular file (sim/common/input_file.h) and may not give a key twice in one map.

#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "haptics/geometry_types.h"
#include "sim/common/config_error.h"

// yaml-cpp stays inside yaml_reader.cc: a file that includes this header needs no yaml-cpp.
namespace YAML {
class Node;
struct Mark;
}  // namespace YAML

namespace hapnav::sim {

/// A map node with its key path. Read keys with the typed getters, then call Finish() to reject
/// any key that was not read.
class YamlMap {
 public:
  /// Parses `file` and returns its root, which must be a map. Throws ConfigError for a path that
  /// is not a regular file (checked before it is opened: a FIFO does not block), a syntax error
  /// (with its line), a key that is not a plain scalar, and a key given twice in one map (at the
  /// second, naming the line and column of the first): yaml-cpp keeps both and reads the first.
  static YamlMap LoadFile(const std::filesystem::path& file);

  YamlMap(const YAML::Node& node, std::string path, std::shared_ptr<const std::string> file);

  bool Has(const std::string& key) const;
  double Number(const std::string& key) const;
  double Number(const std::string& key, double fallback) const;
  int Integer(const std::string& key) const;
  int Integer(const std::string& key, int fallback) const;
  bool Boolean(const std::string& key, bool fallback) const;
  std::string String(const std::string& key) const;
  std::string String(const std::string& key, const std::string& fallback) const;
  haptics::Vec3 Vector3(const std::string& key) const;
  haptics::Vec3 Vector3(const std::string& key, const haptics::Vec3& fallback) const;
  std::vector<std::string> Strings(const std::string& key) const;  ///< absent → empty
  std::vector<int> Integers(const std::string& key) const;         ///< absent → empty
  YamlMap Map(const std::string& key) const;
  /// The elements of a list of maps (absent → empty).
  std::vector<YamlMap> Maps(const std::string& key) const;
  /// A list of [a, b] number pairs (absent → empty).
  std::vector<std::pair<double, double>> Pairs(const std::string& key) const;
  /// The elements of a list whose items are maps or [a, b] pairs (absent → empty); a pair comes
  /// back as a map holding it under `pair_key`, its errors keeping the element's line.
  std::vector<YamlMap> MapsOrPairs(const std::string& key, const std::string& pair_key) const;
  /// A list of exactly two integers [a, b].
  std::pair<int, int> IntegerPair(const std::string& key) const;
  /// "FILE:LINE:COL: PATH" of this map, for messages raised after reading.
  std::string Location() const;
  /// Where `key`'s value stands (file, line, column, key path), or this map when it is absent,
  /// for errors found after reading (a file it names that fails to load, a name that matches
  /// nothing).
  InputPlace Place(const std::string& key) const;
  /// Where each element of the list `key` stands ("KEY[i]"); absent or not a list → empty.
  std::vector<InputPlace> ItemPlaces(const std::string& key) const;
  /// A list of 3-vectors (absent → empty).
  std::vector<haptics::Vec3> Vectors3(const std::string& key) const;

  /// Throws for the first key of this map that no getter read.
  void Finish() const;

  /// An error located at this map (or at `key` within it).
  [[noreturn]] void Fail(const std::string& key, const std::string& reason) const;
  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }

 private:
  YAML::Node Get(const std::string& key) const;  // marks the key as read; throws if absent
  std::string KeyPath(const std::string& key) const;
  [[noreturn]] void FailAt(const YAML::Node& node, const std::string& key, const std::string& reason) const;
  double ToNumber(const YAML::Node& node, const std::string& key) const;

  std::shared_ptr<const YAML::Node> node_;  // a handle, as YAML::Node itself is: copies share it
  std::string path_;
  std::shared_ptr<const std::string> file_;
  mutable std::set<std::string> read_;
  std::shared_ptr<const YAML::Mark> mark_;  // where a wrapped pair element stands (MapsOrPairs)
};

}  // namespace hapnav::sim
