#include "percept/runtime/registry.hpp"

#include <fmt/format.h>

#include <dlfcn.h>
#include <algorithm>
#include <boost/dll/shared_library.hpp>

#include <cstdlib>
#include <optional>
#include <set>
#include <stdexcept>
#include <system_error>

#ifndef PERCEPT_INSTALL_PLUGIN_DIR
#define PERCEPT_INSTALL_PLUGIN_DIR "/usr/local/lib/percept"
#endif

namespace fs = std::filesystem;

namespace percept {

struct Registry::Impl {
  std::vector<boost::dll::shared_library> libraries;
  std::set<fs::path> seen;
  // Shared libraries in a plugin folder that are not named libpercept_*.so, so never loaded: named
  // in "unknown node type" messages, since a plugin built under another name would vanish silently.
  std::vector<fs::path> skipped;
};

namespace {

// A default outside its own declared range or choices would reach open() unchecked, since defaults
// are not in any file the user could fix: the plugin's author must, so the library is refused.
std::optional<std::string> bad_default(const NodeContract& contract) {
  for (const ParamSpec& p : contract.params())
    if (p.default_value)
      if (auto why = check_param(p, *p.default_value))
        return fmt::format(
            "node type '{}' declares a default for parameter '{}' that its own declaration refuses ({}); fix the "
            "default or the range in the node's contract()",
            contract.type(), p.name, *why);
  return std::nullopt;
}

}  // namespace

Registry::Registry() : impl_(std::make_unique<Impl>()) {}

Registry::~Registry() = default;

std::vector<fs::path> Registry::default_search_path() {
  std::vector<fs::path> dirs;
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back(exe.parent_path().parent_path() / "lib" / "percept");
    dirs.push_back(exe.parent_path());
  }
  dirs.emplace_back(PERCEPT_INSTALL_PLUGIN_DIR);
  if (const char* env = std::getenv("PERCEPT_PLUGIN_PATH")) {
    std::string_view rest(env);
    while (!rest.empty()) {
      auto colon = rest.find(':');
      auto part = rest.substr(0, colon);
      if (!part.empty()) dirs.emplace_back(std::string(part));
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  return dirs;
}

void Registry::load_from(const std::vector<fs::path>& dirs) {
  for (const auto& dir : dirs) {
    if (std::find(searched_.begin(), searched_.end(), dir) == searched_.end()) searched_.push_back(dir);
    std::error_code ec;
    if (fs::is_regular_file(dir, ec)) {
      load_library(dir);
      continue;
    }
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (entry.path().extension() != ".so") continue;
      if (entry.path().filename().string().starts_with("libpercept_"))
        files.push_back(entry.path());
      else if (std::find(impl_->skipped.begin(), impl_->skipped.end(), entry.path()) == impl_->skipped.end())
        impl_->skipped.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());  // load order decides which duplicate is refused
    for (const auto& f : files) load_library(f);
  }
}

std::string Registry::unknown_type_fix() const {
  std::string where;
  for (const auto& d : searched_) {
    std::error_code ec;
    // A mistyped PERCEPT_PLUGIN_PATH entry is skipped while searching; here it is named as such.
    where += (where.empty() ? "" : ", ") + d.string() + (fs::exists(d, ec) ? "" : " (does not exist)");
  }
  std::string fix = fmt::format("`percept plugins` lists the node types found; searched: {}", where.empty() ? "(nothing)" : where);
  if (!problems_.empty())
    fix += fmt::format("; {} librar{} could not be loaded (warnings above)", problems_.size(), problems_.size() == 1 ? "y" : "ies");
  if (!impl_->skipped.empty()) {
    std::string names;
    for (const auto& f : impl_->skipped) names += (names.empty() ? "" : ", ") + f.string();
    fix += fmt::format("; not loaded, since a plugin library's name starts with libpercept_ (percept_add_plugin(percept_NAME ...)): {}",
                       names);
  }
  return fix + "; a plugin built elsewhere: add its folder to PERCEPT_PLUGIN_PATH or to the pipeline's plugin_path:";
}

bool Registry::load_library(const fs::path& file) {
  std::error_code ec;
  fs::path canonical = fs::weakly_canonical(file, ec);
  if (ec) canonical = file;
  if (!impl_->seen.insert(canonical).second) return true;

  auto refuse = [&](std::string reason) {
    problems_.push_back(LoadProblem{file, std::move(reason)});
    return false;
  };
  boost::dll::shared_library lib;
  try {
    lib.load(canonical, boost::dll::load_mode::default_mode);
  } catch (const std::exception& e) {
    return refuse(fmt::format("cannot be loaded: {}", e.what()));
  }
  // Objects whose code lives in a library must never outlive it (platform-facts.md), and packets
  // made by a plugin may outlive any registry: RTLD_NODELETE keeps the code mapped until exit.
  ::dlopen(canonical.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
  if (!lib.has(kManifestEntryName))
    return refuse(
        fmt::format("has no entry '{}': not a Percept plugin (one source file must use PERCEPT_PLUGIN_LIBRARY)", kManifestEntryName));
  const PluginManifest* manifest = nullptr;
  try {
    manifest = lib.get_alias<ManifestEntry>(kManifestEntryName)();
  } catch (const std::exception& e) {
    return refuse(fmt::format("its entry '{}' failed: {}", kManifestEntryName, e.what()));
  }
  if (manifest == nullptr) return refuse("its manifest entry returned nothing");
  if (manifest->abi_version != PERCEPT_ABI_VERSION)
    return refuse(
        fmt::format("was built for Percept ABI version {}, this runtime has ABI version {}; rebuild the plugin "
                    "against this Percept",
                    manifest->abi_version, PERCEPT_ABI_VERSION));
  std::set<std::string> own;
  for (const auto& factory : manifest->nodes) {
    const std::string& type = factory.contract.type();
    if (!own.insert(type).second) return refuse(fmt::format("library '{}' declares node type '{}' twice", manifest->library, type));
    if (auto why = bad_default(factory.contract)) return refuse(*why);
    if (auto it = nodes_.find(type); it != nodes_.end())
      return refuse(
          fmt::format("node type '{}' is already provided by library '{}' ({}); rename one of them, or "
                      "remove one library from the plugin path",
                      type, it->second.library->name, it->second.library->path.string()));
  }
  auto info = std::make_unique<LibraryInfo>(LibraryInfo{canonical, manifest->library, manifest->version, {}});
  for (const auto& factory : manifest->nodes) {
    info->node_types.push_back(factory.contract.type());
    nodes_[factory.contract.type()] = RegisteredNode{&factory, info.get()};
  }
  libraries_.push_back(std::move(info));
  impl_->libraries.push_back(std::move(lib));
  return true;
}

void Registry::add(NodeFactory factory, const std::string& library) {
  if (auto why = bad_default(factory.contract)) throw std::invalid_argument(*why);
  auto owned = std::make_unique<NodeFactory>(std::move(factory));
  LibraryInfo* info = nullptr;
  for (auto& l : libraries_)
    if (l->name == library && l->path.empty()) info = l.get();
  if (info == nullptr) {
    libraries_.push_back(std::make_unique<LibraryInfo>(LibraryInfo{{}, library, "", {}}));
    info = libraries_.back().get();
  }
  info->node_types.push_back(owned->contract.type());
  nodes_[owned->contract.type()] = RegisteredNode{owned.get(), info};
  owned_factories_.push_back(std::move(owned));
}

const RegisteredNode* Registry::find(const std::string& type) const {
  auto it = nodes_.find(type);
  return it == nodes_.end() ? nullptr : &it->second;
}

std::vector<std::string> Registry::node_types() const {
  std::vector<std::string> out;
  for (const auto& [name, node] : nodes_) out.push_back(name);
  return out;
}

Registry& Registry::global() {
  static Registry* registry = [] {
    auto* r = new Registry();  // never destroyed: its factories may be used until exit
    r->load_from(default_search_path());
    return r;
  }();
  return *registry;
}

}  // namespace percept
