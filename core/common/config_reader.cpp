#include "core/common/config_reader.hpp"

#include <algorithm>
#include <cmath>

namespace pronk {

YAML::Node ConfigReader::load(const char* what) const {
  try {
    return YAML::LoadFile(path_);
  } catch (const YAML::BadFile&) {
    throw InputError(path_, std::string("cannot open ") + what);
  } catch (const YAML::Exception& e) {
    throw InputError(path_, std::string("not valid YAML: ") + e.what());
  }
}

void ConfigReader::fail(const std::string& where, const std::string& what) const {
  throw InputError(path_, (where.empty() ? "" : where + ": ") + what);
}

void ConfigReader::onlyKeys(const YAML::Node& node, const std::string& where,
                            std::initializer_list<const char*> keys) const {
  if (!node.IsMap()) fail(where, "must be a mapping");
  noDuplicateKeys(node, where);
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (std::none_of(keys.begin(), keys.end(), [&](const char* k) { return key == k; })) {
      std::string known;
      for (const char* k : keys) known += (known.empty() ? "" : ", ") + std::string(k);
      fail(where, "unknown key '" + key + "' (known: " + known + ")");
    }
  }
}

// YAML forbids a key twice in one mapping, but yaml-cpp keeps both and node[key] quietly returns
// the first: the second, the one its author meant, would be ignored.
void ConfigReader::noDuplicateKeys(const YAML::Node& node, const std::string& where) const {
  if (!node.IsMap()) return;
  std::vector<std::string> seen;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) fail(where, "key '" + key + "' appears twice");
    seen.push_back(key);
  }
}

YAML::Node ConfigReader::require(const YAML::Node& node, const char* key, const std::string& where) const {
  const YAML::Node child = node[key];
  if (!child) fail(where, std::string("missing key '") + key + "'");
  return child;
}

double ConfigReader::finite(const YAML::Node& node, const std::string& where) const {
  const double v = as<double>(node, where);
  if (!std::isfinite(v)) fail(where, "must be a finite number");
  return v;
}

double ConfigReader::positive(const YAML::Node& node, const std::string& where) const {
  const double v = finite(node, where);
  if (!(v > 0.0)) fail(where, "must be > 0");
  return v;
}

double ConfigReader::nonNegative(const YAML::Node& node, const std::string& where) const {
  const double v = finite(node, where);
  if (v < 0.0) fail(where, "must be >= 0");
  return v;
}

double ConfigReader::inRange(const YAML::Node& node, const std::string& where, double lo, double hi) const {
  const double v = finite(node, where);
  if (v < lo || v > hi) fail(where, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

Eigen::Vector3d ConfigReader::vector3(const YAML::Node& node, const std::string& where) const {
  if (!node.IsSequence() || node.size() != 3) fail(where, "must be [x, y, z]");
  return {finite(node[0], where), finite(node[1], where), finite(node[2], where)};
}

}  // namespace pronk
