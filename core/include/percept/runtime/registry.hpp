// The plugin registry: finds plugin libraries on a search path, loads them with Boost.DLL, checks
// their manifests and keeps them loaded for the life of the process (objects whose vtables live in a
// library must never outlive it). One broken library is reported and skipped; the rest still load.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "percept/plugin.hpp"

namespace percept {

struct LibraryInfo {
  std::filesystem::path path;
  std::string name;
  std::string version;
  std::vector<std::string> node_types;
};

struct LoadProblem {
  std::filesystem::path path;
  std::string reason;
};

struct RegisteredNode {
  const NodeFactory* factory = nullptr;
  const LibraryInfo* library = nullptr;
};

class Registry {
 public:
  Registry();
  ~Registry();
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  // The default search path: next to the executable (../lib/percept), the install prefix, then
  // every directory of PERCEPT_PLUGIN_PATH (colon-separated).
  static std::vector<std::filesystem::path> default_search_path();

  // Loads every plugin library (*.so) in `dirs` not loaded yet; a file path loads that library.
  void load_from(const std::vector<std::filesystem::path>& dirs);
  // Loads one library; returns false and records a LoadProblem when it is refused.
  bool load_library(const std::filesystem::path& file);
  // Registers a factory built in this process (tests, the harness); the registry copies it.
  void add(NodeFactory factory, const std::string& library = "(built-in)");

  const RegisteredNode* find(const std::string& type) const;
  std::vector<std::string> node_types() const;
  const std::vector<std::unique_ptr<LibraryInfo>>& libraries() const { return libraries_; }
  const std::vector<LoadProblem>& problems() const { return problems_; }
  // Every folder or file load_from() was given, in order (for "unknown node type" messages).
  const std::vector<std::filesystem::path>& searched() const { return searched_; }
  // The fix of an "unknown node type" message: where the registry looked and how to add a folder.
  std::string unknown_type_fix() const;

  // The registry of the process, loaded from default_search_path() on first use.
  static Registry& global();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::unique_ptr<LibraryInfo>> libraries_;
  std::vector<LoadProblem> problems_;
  std::vector<std::filesystem::path> searched_;
  std::map<std::string, RegisteredNode> nodes_;
  std::vector<std::unique_ptr<NodeFactory>> owned_factories_;
};

}  // namespace percept
