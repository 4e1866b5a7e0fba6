// Plugin libraries. Each node file registers its node with one line:
//
//   PERCEPT_REGISTER_NODE(Throttle);
//
// and exactly one file of the library names the library:
//
//   PERCEPT_PLUGIN_LIBRARY("percept_io", "0.1.0");
//
// which exports the single Boost.DLL entry `percept_plugin_manifest`. The host checks the ABI
// version before it reads anything else of the manifest.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <boost/dll/alias.hpp>

#include "percept/node.hpp"

// Bump when the layout of PluginManifest, NodeContract, Context, Packet or a standard message changes.
#define PERCEPT_ABI_VERSION 4

namespace percept {

struct NodeFactory {
  NodeContract contract;
  std::function<std::unique_ptr<Node>()> create;
};

struct PluginManifest {
  int abi_version = PERCEPT_ABI_VERSION;  // first member: read before anything else
  std::string library;
  std::string version;
  std::vector<NodeFactory> nodes;
};

using ManifestEntry = const PluginManifest*();
inline constexpr const char* kManifestEntryName = "percept_plugin_manifest";

namespace detail {
// One list per shared library: plugins are built with hidden visibility, so this inline function
// is not merged across libraries.
inline std::vector<NodeFactory>& library_nodes() {
  static std::vector<NodeFactory> nodes;
  return nodes;
}
template <class N>
struct NodeRegistrar {
  NodeRegistrar() {
    library_nodes().push_back(NodeFactory{N::contract(), [] { return std::unique_ptr<Node>(new N()); }});
  }
};
}  // namespace detail

}  // namespace percept

#define PERCEPT_CONCAT_INNER(a, b) a##b
#define PERCEPT_CONCAT(a, b) PERCEPT_CONCAT_INNER(a, b)
#define PERCEPT_REGISTER_NODE(N) \
  static const ::percept::detail::NodeRegistrar<N> PERCEPT_CONCAT(percept_registrar_, __LINE__) {}

#define PERCEPT_PLUGIN_LIBRARY(NAME, VERSION)                                                                         \
  namespace percept_plugin_entry {                                                                                    \
  const ::percept::PluginManifest* manifest() {                                                                       \
    static const ::percept::PluginManifest m{PERCEPT_ABI_VERSION, NAME, VERSION, ::percept::detail::library_nodes()}; \
    return &m;                                                                                                        \
  }                                                                                                                   \
  }                                                                                                                   \
  BOOST_DLL_ALIAS(percept_plugin_entry::manifest, percept_plugin_manifest)
