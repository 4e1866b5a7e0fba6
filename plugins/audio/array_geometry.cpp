#include "array_geometry.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>

namespace percept::audio {

namespace {

// Positions closer than this are one point: a pair needs a baseline to measure a time difference.
constexpr double kMinDistance = 1e-6;

[[noreturn]] void fail_at(const std::string& path, const YAML::Node& node, const std::string& what) {
  const YAML::Mark m = node.Mark();
  if (m.line >= 0) throw std::runtime_error(fmt::format("{}:{}:{}: {}", path, m.line + 1, m.column + 1, what));
  throw std::runtime_error(fmt::format("{}: {}", path, what));
}

}  // namespace

double ArrayGeometry::distance(int i, int j) const {
  const auto& a = microphones[static_cast<std::size_t>(i)].position;
  const auto& b = microphones[static_cast<std::size_t>(j)].position;
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

bool ArrayGeometry::is_linear() const {
  // Collinear in the horizontal plane: every baseline from microphone 0 is parallel to the longest one.
  int far = 1;
  for (int m = 1; m < size(); ++m)
    if (distance(0, m) > distance(0, far)) far = m;
  const auto& o = microphones[0].position;
  const auto& f = microphones[static_cast<std::size_t>(far)].position;
  const double ux = f[0] - o[0], uy = f[1] - o[1], length = std::hypot(ux, uy);
  if (length < kMinDistance) return false;  // stacked vertically: no horizontal baseline at all
  for (const auto& m : microphones) {
    const double cross = (m.position[0] - o[0]) * uy - (m.position[1] - o[1]) * ux;
    if (std::fabs(cross) / length > kMinDistance) return false;
  }
  return true;
}

bool ArrayGeometry::is_linear_along_x() const {
  if (!is_linear()) return false;
  const double y0 = microphones[0].position[1];
  for (const auto& m : microphones)
    if (std::fabs(m.position[1] - y0) > kMinDistance) return false;
  return true;
}

ArrayGeometry load_array_geometry(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(fmt::format("cannot open the array geometry '{}'", path));
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(fmt::format("{}:{}:{}: YAML syntax error: {}", path, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  if (!root.IsMap()) fail_at(path, root, "an array geometry is a map with a `microphones` list");
  ArrayGeometry g;
  const YAML::Node name = root["name"];
  g.name = name && name.IsScalar() ? name.Scalar() : path;
  const YAML::Node mics = root["microphones"];
  if (!mics || !mics.IsSequence())
    fail_at(path, root, "missing `microphones:`, a list of {name: ..., position: [x, y, z]} in metres (head frame)");
  for (std::size_t i = 0; i < mics.size(); ++i) {
    const YAML::Node m = mics[i];
    if (!m.IsMap()) fail_at(path, m, fmt::format("microphone {} must be a map {{name: ..., position: [x, y, z]}}", i));
    Microphone mic;
    const YAML::Node n = m["name"];
    mic.name = n && n.IsScalar() ? n.Scalar() : fmt::format("mic{}", i);
    const YAML::Node p = m["position"];
    if (!p || !p.IsSequence() || (p.size() != 2 && p.size() != 3))
      fail_at(path, p ? p : m, fmt::format("microphone {} ({}) needs `position: [x, y]` or `[x, y, z]` in metres", i, mic.name));
    for (std::size_t k = 0; k < p.size(); ++k) {
      const YAML::Node v = p[k];
      try {
        mic.position[k] = v.as<double>();
      } catch (const YAML::Exception&) {
        fail_at(path, v, fmt::format("microphone {} ({}): coordinate '{}' is not a number", i, mic.name, v.IsScalar() ? v.Scalar() : "?"));
      }
      if (!std::isfinite(mic.position[k])) fail_at(path, v, fmt::format("microphone {} ({}): coordinate is not finite", i, mic.name));
    }
    g.microphones.push_back(mic);
  }
  if (g.size() < 2) fail_at(path, mics, fmt::format("an array needs at least 2 microphones, this one has {}", g.size()));
  for (int i = 0; i < g.size(); ++i)
    for (int j = i + 1; j < g.size(); ++j)
      if (g.distance(i, j) < kMinDistance)
        fail_at(path, mics[static_cast<std::size_t>(j)],
                fmt::format("microphones {} ({}) and {} ({}) are at the same position: a pair needs a distance > 0", i,
                            g.microphones[static_cast<std::size_t>(i)].name, j, g.microphones[static_cast<std::size_t>(j)].name));
  return g;
}

}  // namespace percept::audio
