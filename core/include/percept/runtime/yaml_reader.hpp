// Reading a YAML file so that every problem is reported at its file:line:column, all at once: the
// shared front end of pipeline files (pipeline.cpp) and scene files (plugins/sim/scene).
//
//   Diagnostics diag;
//   YamlReader r("room.yaml", diag);
//   if (auto root = r.load("scene file"); root && r.check_map(*root, "", {"room", "people"}, "the scene")) {
//     const YAML::Node room = (*root)["room"];            // const nodes only (platform-facts.md)
//     if (room) auto size = r.reals(room["size"], "room.size", "the room size", 3);
//   }
//   if (!diag.empty()) ... diag.format()
//
// yaml-cpp 0.7 pitfalls handled here once: duplicate keys are accepted silently (first wins), a
// missing key has no mark (report it at the parent's), non-const operator[] mutates the document,
// and map iterators hand out proxies that die at the end of each expression (entries() copies).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "percept/runtime/diagnostics.hpp"

namespace percept {

class YamlReader {
 public:
  YamlReader(std::string file, Diagnostics& diag) : file_(std::move(file)), diag_(diag) {}

  const std::string& file() const { return file_; }
  Diagnostics& diagnostics() const { return diag_; }

  // Parses the file; nullopt after reporting an unreadable file or a syntax error. `what` names the
  // file in the message ("pipeline file", "scene file").
  std::optional<YAML::Node> load(const std::string& what) const;

  SourceLocation at(const YAML::Mark& mark, const std::string& path) const;
  SourceLocation at(const YAML::Node& node, const std::string& path) const { return at(node.Mark(), path); }
  void error(const YAML::Node& node, const std::string& path, std::string message, std::string fix = {}) const {
    diag_.error(at(node, path), std::move(message), std::move(fix));
  }

  // Reports duplicate keys and (when `allowed` is not empty) unknown keys of a map, with a "did you
  // mean"; returns false, after reporting it, when `node` is not a map. `what` names the map.
  bool check_map(const YAML::Node& node, const std::string& path, const std::set<std::string>& allowed, const std::string& what) const;

  // A map's entries in file order, as copies that outlive the iteration; a duplicate key appears
  // only at its first occurrence (the one yaml-cpp's lookup returns).
  static std::vector<std::pair<YAML::Node, YAML::Node>> entries(const YAML::Node& map);

  // Scalars. Each reports a value of the wrong kind at its position and returns nullopt.
  std::optional<std::string> scalar(const YAML::Node& node, const std::string& path, const std::string& what) const;
  std::optional<double> real(const YAML::Node& node, const std::string& path, const std::string& what) const;
  std::optional<std::int64_t> integer(const YAML::Node& node, const std::string& path, const std::string& what) const;
  std::optional<bool> boolean(const YAML::Node& node, const std::string& path, const std::string& what) const;
  // A list of numbers, exactly `count` of them unless count is 0.
  std::optional<std::vector<double>> reals(const YAML::Node& node, const std::string& path, const std::string& what,
                                           std::size_t count = 0) const;

  // "a.b" from "a" and "b"; "b" when `path` is empty.
  static std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
  static std::string join(const std::string& path, std::size_t index) { return path + "[" + std::to_string(index) + "]"; }

 private:
  std::string file_;
  Diagnostics& diag_;
};

}  // namespace percept
