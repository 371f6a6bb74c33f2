#include "sim/io/yaml_reader.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "sim/common/input_file.h"

namespace hapnav::sim {
namespace {

InputPlace At(const std::string& file, const YAML::Mark& mark, const std::string& key = "") {
  InputPlace place;
  place.file = file;
  if (!mark.is_null()) {
    place.line = mark.line + 1;
    place.column = mark.column + 1;
  }
  place.key = key;
  return place;
}

std::string Where(const std::string& file, const YAML::Mark& mark) { return At(file, mark).ToString(); }

std::string LineColumn(const YAML::Mark& mark) {
  return std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

// Refuses a key given twice in one map, and keys that are not plain scalars, anywhere below
// `root`. yaml-cpp keeps every entry of a map in file order and node[key] finds the first, so a
// second `haptics:` would be silently ignored. Walks with an explicit stack (no recursion on the
// file's depth) and visits an aliased collection once.
void RefuseDuplicateKeys(const std::string& file, const YAML::Node& root) {
  struct Item {
    YAML::Node node;
    std::string path;
  };
  std::vector<Item> stack{{root, ""}};
  std::set<std::size_t> visited;  // collections by their position in the file
  auto join = [](const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; };
  while (!stack.empty()) {
    Item item = std::move(stack.back());
    stack.pop_back();
    const YAML::Mark mark = item.node.Mark();
    if (!mark.is_null() && !visited.insert(static_cast<std::size_t>(mark.pos)).second) continue;
    if (item.node.IsSequence()) {
      for (std::size_t i = item.node.size(); i-- > 0;) {
        stack.push_back({item.node[i], item.path + "[" + std::to_string(i) + "]"});
      }
    } else if (item.node.IsMap()) {
      std::map<std::string, YAML::Mark> first;
      std::vector<Item> children;
      for (const auto& entry : item.node) {
        if (!entry.first.IsScalar()) {
          throw ConfigError(At(file, entry.first.Mark(), item.path), "a key must be a plain name, not a list or map");
        }
        const std::string key = entry.first.Scalar();
        const auto [at, inserted] = first.emplace(key, entry.first.Mark());
        if (!inserted) {
          throw ConfigError(
              At(file, entry.first.Mark(), join(item.path, key)),
              "duplicate key (first given at line " + LineColumn(at->second) + "); a key may appear once in a map");
        }
        children.push_back({entry.second, join(item.path, key)});
      }
      for (auto c = children.rbegin(); c != children.rend(); ++c) stack.push_back(std::move(*c));
    }
  }
}

}  // namespace

YamlMap YamlMap::LoadFile(const std::filesystem::path& file) {
  auto name = std::make_shared<const std::string>(file.string());
  if (const auto problem = InputFileProblem(file)) throw ConfigError(At(*name, YAML::Mark::null_mark()), *problem);
  std::ifstream in(file);
  if (!in) throw ConfigError(At(*name, YAML::Mark::null_mark()), "cannot open file");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw ConfigError(At(*name, e.mark), "YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) {
    throw ConfigError(At(*name, YAML::Mark::null_mark()), "the file must hold a map of sections at its top level");
  }
  RefuseDuplicateKeys(*name, root);
  return YamlMap(root, "", name);
}

YamlMap::YamlMap(const YAML::Node& node, std::string path, std::shared_ptr<const std::string> file)
    : node_(std::make_shared<const YAML::Node>(node)), path_(std::move(path)), file_(std::move(file)) {}

std::string YamlMap::KeyPath(const std::string& key) const {
  if (key.empty()) return path_;
  return path_.empty() ? key : path_ + "." + key;
}

void YamlMap::FailAt(const YAML::Node& node, const std::string& key, const std::string& reason) const {
  throw ConfigError(At(*file_, node.Mark(), KeyPath(key)), reason);
}

InputPlace YamlMap::Place(const std::string& key) const {
  if ((key.empty() || !(*node_)[key]) && mark_) return At(*file_, *mark_, KeyPath(key));
  const YAML::Node at = !key.empty() && (*node_)[key] ? (*node_)[key] : *node_;
  return At(*file_, at.Mark(), KeyPath(key));
}

std::vector<InputPlace> YamlMap::ItemPlaces(const std::string& key) const {
  std::vector<InputPlace> out;
  const YAML::Node n = (*node_)[key];
  if (!n || !n.IsSequence()) return out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.push_back(At(*file_, n[i].Mark(), KeyPath(key) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

void YamlMap::Fail(const std::string& key, const std::string& reason) const { throw ConfigError(Place(key), reason); }

bool YamlMap::Has(const std::string& key) const { return static_cast<bool>((*node_)[key]); }

YAML::Node YamlMap::Get(const std::string& key) const {
  const YAML::Node n = (*node_)[key];
  if (!n) FailAt(*node_, key, "missing (required)");
  read_.insert(key);
  return n;
}

double YamlMap::ToNumber(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) FailAt(n, key, "expected a number");
  const std::string text = n.Scalar();
  for (const char* special : {".nan", ".NaN", ".NAN", ".inf", ".Inf", ".INF", "-.inf", "-.Inf", "-.INF", "+.inf"}) {
    if (text == special) FailAt(n, key, "must be a finite number, got '" + text + "'");
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
    FailAt(n, key, "expected a number, got '" + text + "'");
  }
  if (!std::isfinite(v)) FailAt(n, key, "must be a finite number, got '" + text + "'");
  return v;
}

double YamlMap::Number(const std::string& key) const { return ToNumber(Get(key), key); }

double YamlMap::Number(const std::string& key, double fallback) const { return Has(key) ? Number(key) : fallback; }

int YamlMap::Integer(const std::string& key) const {
  const YAML::Node n = Get(key);
  const double v = ToNumber(n, key);
  if (v != std::floor(v) || std::abs(v) > std::numeric_limits<int>::max()) {
    FailAt(n, key, "expected an integer, got '" + n.Scalar() + "'");
  }
  return static_cast<int>(v);
}

int YamlMap::Integer(const std::string& key, int fallback) const { return Has(key) ? Integer(key) : fallback; }

bool YamlMap::Boolean(const std::string& key, bool fallback) const {
  if (!Has(key)) return fallback;
  const YAML::Node n = Get(key);
  if (n.IsScalar()) {
    const std::string t = n.Scalar();
    if (t == "true") return true;
    if (t == "false") return false;
  }
  FailAt(n, key, "expected true or false");
}

std::string YamlMap::String(const std::string& key) const {
  const YAML::Node n = Get(key);
  if (!n.IsScalar() || n.Scalar().empty()) FailAt(n, key, "expected a non-empty string");
  return n.Scalar();
}

std::string YamlMap::String(const std::string& key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}

haptics::Vec3 YamlMap::Vector3(const std::string& key) const {
  const YAML::Node n = Get(key);
  if (!n.IsSequence() || n.size() != 3) FailAt(n, key, "expected a list of 3 numbers [x, y, z]");
  return {ToNumber(n[0], key), ToNumber(n[1], key), ToNumber(n[2], key)};
}

haptics::Vec3 YamlMap::Vector3(const std::string& key, const haptics::Vec3& fallback) const {
  return Has(key) ? Vector3(key) : fallback;
}

std::vector<std::string> YamlMap::Strings(const std::string& key) const {
  std::vector<std::string> out;
  if (!Has(key)) return out;
  const YAML::Node n = Get(key);
  if (!n.IsSequence()) FailAt(n, key, "expected a list of names");
  for (const YAML::Node& item : n) {
    if (!item.IsScalar() || item.Scalar().empty()) FailAt(item, key, "expected a name");
    out.push_back(item.Scalar());
  }
  return out;
}

std::vector<int> YamlMap::Integers(const std::string& key) const {
  std::vector<int> out;
  if (!Has(key)) return out;
  const YAML::Node n = Get(key);
  if (!n.IsSequence()) FailAt(n, key, "expected a list of integers");
  for (const YAML::Node& item : n) {
    const double v = ToNumber(item, key);
    if (v != std::floor(v)) FailAt(item, key, "expected an integer, got '" + item.Scalar() + "'");
    out.push_back(static_cast<int>(v));
  }
  return out;
}

YamlMap YamlMap::Map(const std::string& key) const {
  const YAML::Node n = Get(key);
  if (!n.IsMap()) FailAt(n, key, "expected a map of keys");
  return YamlMap(n, KeyPath(key), file_);
}

std::vector<YamlMap> YamlMap::Maps(const std::string& key) const {
  std::vector<YamlMap> out;
  if (!Has(key)) return out;
  const YAML::Node n = Get(key);
  if (!n.IsSequence()) FailAt(n, key, "expected a list");
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsMap()) FailAt(n[i], key, "element " + std::to_string(i) + " must be a map");
    out.emplace_back(n[i], KeyPath(key) + "[" + std::to_string(i) + "]", file_);
  }
  return out;
}

std::vector<haptics::Vec3> YamlMap::Vectors3(const std::string& key) const {
  std::vector<haptics::Vec3> out;
  if (!Has(key)) return out;
  const YAML::Node n = Get(key);
  if (!n.IsSequence()) FailAt(n, key, "expected a list of [x, y, z] points");
  for (const YAML::Node& p : n) {
    if (!p.IsSequence() || p.size() != 3) FailAt(p, key, "expected [x, y, z]");
    out.emplace_back(ToNumber(p[0], key), ToNumber(p[1], key), ToNumber(p[2], key));
  }
  return out;
}

std::vector<std::pair<double, double>> YamlMap::Pairs(const std::string& key) const {
  std::vector<std::pair<double, double>> out;
  if (!Has(key)) return out;
  const YAML::Node n = Get(key);
  if (!n.IsSequence()) FailAt(n, key, "expected a list of [a, b] pairs");
  for (const YAML::Node& p : n) {
    if (!p.IsSequence() || p.size() != 2) FailAt(p, key, "expected [a, b]");
    out.emplace_back(ToNumber(p[0], key), ToNumber(p[1], key));
  }
  return out;
}

std::vector<YamlMap> YamlMap::MapsOrPairs(const std::string& key, const std::string& pair_key) const {
  std::vector<YamlMap> out;
  if (!Has(key)) return out;
  const YAML::Node n = Get(key);
  if (!n.IsSequence()) FailAt(n, key, "expected a list");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string path = KeyPath(key) + "[" + std::to_string(i) + "]";
    if (n[i].IsMap()) {
      out.emplace_back(n[i], path, file_);
    } else if (n[i].IsSequence()) {
      YAML::Node wrapper(YAML::NodeType::Map);
      wrapper[pair_key] = n[i];
      YamlMap m(wrapper, path, file_);
      m.mark_ = std::make_shared<const YAML::Mark>(n[i].Mark());
      out.push_back(std::move(m));
    } else {
      FailAt(n[i], key, "element " + std::to_string(i) + " must be a map or an [a, b] pair");
    }
  }
  return out;
}

std::pair<int, int> YamlMap::IntegerPair(const std::string& key) const {
  const YAML::Node n = Get(key);
  if (!n.IsSequence() || n.size() != 2) FailAt(n, key, "expected a list of 2 integers [a, b]");
  int v[2];
  for (int i = 0; i < 2; ++i) {
    const double x = ToNumber(n[i], key);
    if (x != std::floor(x) || std::abs(x) > std::numeric_limits<int>::max()) {
      FailAt(n[i], key, "expected an integer, got '" + n[i].Scalar() + "'");
    }
    v[i] = static_cast<int>(x);
  }
  return {v[0], v[1]};
}

std::string YamlMap::Location() const { return Where(*file_, mark_ ? *mark_ : node_->Mark()) + ": " + path_; }

void YamlMap::Finish() const {
  for (const auto& item : *node_) {
    const std::string key = item.first.Scalar();
    if (!read_.count(key)) FailAt(item.first, key, "unknown key");
  }
}

}  // namespace hapnav::sim
