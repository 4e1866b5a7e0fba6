// A plugin built for another ABI version: the registry must refuse it without touching its nodes.
#include "percept/plugin.hpp"

namespace bad_abi {
const percept::PluginManifest* manifest() {
  static const percept::PluginManifest m{PERCEPT_ABI_VERSION + 998, "percept_bad_abi", "9.9.9", {}};
  return &m;
}
}  // namespace bad_abi
BOOST_DLL_ALIAS(bad_abi::manifest, percept_plugin_manifest)
