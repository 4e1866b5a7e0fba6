// Streams a recording's robot_commands.csv (conventions.md "Recording folders": `t, speed,
// turn_rate`, the robot's commanded velocities) as BaseVelocity packets at their times, so that the
// robot's particle filter runs on a file exactly as it would beside a live navigation node.
#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "percept/messages/actuator_commands.hpp"
#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::tracking {

class BaseVelocitySource final : public Node {
 public:
  static constexpr Output<BaseVelocity> kVelocity{"velocity", "the commanded velocity from each row's time on"};
  static NodeContract contract() {
    return NodeContract("base_velocity_source", "streams robot_commands.csv (t, speed, turn_rate) as BaseVelocity")
        .output(kVelocity)
        .param(ParamSpec::existing_file("path", "the CSV file: t (s), speed (m/s), turn_rate (rad/s); an optional header line"));
  }
  void open(Context& ctx) override {
    const std::string path = ctx.param<std::string>("path");
    std::ifstream in(path);
    if (!in) ctx.fail(fmt::format("cannot read '{}' (parameter 'path')", path));
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      if (line.empty() || (number == 1 && line.find_first_of("0123456789") != 0 && line[0] != '-')) continue;  // blank or header
      std::istringstream row(line);
      double t = 0;
      BaseVelocity v;
      char c1 = 0, c2 = 0;
      if (!(row >> t >> c1 >> v.speed >> c2 >> v.turn_rate) || c1 != ',' || c2 != ',')
        ctx.fail(fmt::format("{}:{}: expected `t,speed,turn_rate` (numbers), got '{}'", path, number, line));
      const Timestamp stamp = seconds_to_ns(t);
      if (!rows_.empty() && stamp <= rows_.back().first) ctx.fail(fmt::format("{}:{}: time {} s does not increase", path, number, t));
      rows_.emplace_back(stamp, v);
    }
  }
  void process(Context& ctx) override {
    if (next_ >= rows_.size()) return ctx.stop();
    ctx.emit(kVelocity, rows_[next_].first, rows_[next_].second);
    ++next_;
  }

 private:
  std::vector<std::pair<Timestamp, BaseVelocity>> rows_;
  std::size_t next_ = 0;
};

PERCEPT_REGISTER_NODE(BaseVelocitySource);

}  // namespace percept::tracking
