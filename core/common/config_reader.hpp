// Reading a YAML config strictly: unknown keys, missing keys, values of the wrong type or not
// finite are each one InputError naming the file and the key path (e.g. `motors.LF_HAA.id`).
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <initializer_list>
#include <string>
#include <type_traits>

#include "core/common/error.hpp"

namespace pronk {

class ConfigReader {
 public:
  explicit ConfigReader(std::string path) : path_(std::move(path)) {}

  // The file's root node; `what` names the kind of file in the error ("robot config").
  YAML::Node load(const char* what) const;

  [[noreturn]] void fail(const std::string& where, const std::string& what) const;
  // Refuses keys the schema does not know, so a typo is an error and not a silent default.
  void onlyKeys(const YAML::Node& node, const std::string& where, std::initializer_list<const char*> keys) const;
  // A key twice in one mapping is an error (onlyKeys checks it too).
  void noDuplicateKeys(const YAML::Node& node, const std::string& where) const;
  YAML::Node require(const YAML::Node& node, const char* key, const std::string& where) const;

  template <typename T>
  T as(const YAML::Node& node, const std::string& where) const {
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      fail(where, "line " + std::to_string(node.Mark().line + 1) + ": cannot read this value as " + typeName<T>());
    }
  }
  double finite(const YAML::Node& node, const std::string& where) const;
  double positive(const YAML::Node& node, const std::string& where) const;
  double nonNegative(const YAML::Node& node, const std::string& where) const;
  double inRange(const YAML::Node& node, const std::string& where, double lo, double hi) const;
  Eigen::Vector3d vector3(const YAML::Node& node, const std::string& where) const;

  // node[key] read with f(node, where) if present, else `fallback`.
  template <typename F, typename R = std::invoke_result_t<F, const YAML::Node&, const std::string&>>
  R optional(const YAML::Node& node, const char* key, const std::string& where, R fallback, F f) const {
    const YAML::Node child = node[key];
    return child ? f(child, where.empty() ? key : where + "." + key) : fallback;
  }

 private:
  template <typename T>
  static const char* typeName() {
    if constexpr (std::is_same_v<T, double>) return "a number";
    if constexpr (std::is_same_v<T, int>) return "an integer";
    if constexpr (std::is_same_v<T, bool>) return "true or false";
    if constexpr (std::is_same_v<T, std::string>) return "a string";
    return "the expected type";
  }

  std::string path_;
};

}  // namespace pronk
