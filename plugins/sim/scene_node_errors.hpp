// The simulator nodes' set-up in open(): the scene's errors (file:line:column from the parser) and
// any other failure become the node's error naming the scene file; a node's own ctx.fail() passes.
#pragma once

#include <fmt/format.h>

#include <string>

#include "percept/node.hpp"
#include "scene/scene_parser.hpp"

namespace percept::sim {

template <typename SetUp>
void open_scene(Context& ctx, const std::string& path, const char* doing, SetUp&& set_up) {
  try {
    set_up();
  } catch (const NodeError&) {
    throw;
  } catch (const scene::InvalidScene& e) {
    ctx.fail(fmt::format("the scene '{}' cannot be simulated:\n{}", path, e.what()));
  } catch (const std::exception& e) {
    ctx.fail(fmt::format("{} '{}' failed: {}", doing, path, e.what()));
  }
}

}  // namespace percept::sim
