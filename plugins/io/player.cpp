// Replays a recording written by `recorder`: each stream's packets on one output, with their recorded
// timestamps, as fast as possible (`rate: 0`) or paced so that output times follow the timestamps
// (`rate: 1` real time, `2` twice as fast).
//
// Output types. Ports and their types are static in Percept, and a stream's type is in the file, so
// out0..out7 are declared Any: validation accepts any consumer, and a consumer of the wrong type fails
// on its first packet. `types` pins the expected types; open() checks them against the file, before
// any packet flows. (docs/recording-format.md, "Typed replay", proposes the core hook that would make
// validation read the types instead.)
//
// Timing. All packets of one timestamp go out in one step, then every output is promised nothing
// before the next recorded timestamp, so consumers synchronizing several streams never wait for a
// stream that is silent. A damaged or cut-short file replays up to its last complete packet, with a
// warning.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <map>
#include <optional>
#include <thread>

#include "percept/node.hpp"
#include "percept/plugin.hpp"
#include "percept/recording.hpp"
#include "percept/serialization.hpp"

namespace percept::io {

class Player final : public Node {
 public:
  static constexpr int kPorts = 8;
  static constexpr std::array<Output<AnyMessage>, kPorts> kOut{{{"out0", "a recorded stream"},
                                                                {"out1", "a recorded stream"},
                                                                {"out2", "a recorded stream"},
                                                                {"out3", "a recorded stream"},
                                                                {"out4", "a recorded stream"},
                                                                {"out5", "a recorded stream"},
                                                                {"out6", "a recorded stream"},
                                                                {"out7", "a recorded stream"}}};
  static NodeContract contract() {
    NodeContract c("player", "replays a recording written by recorder, one stream per output out0..out7, with its timestamps");
    for (const auto& port : kOut) c.output(port);
    c.param(ParamSpec::existing_file("path", "the recording to replay"));
    c.param(ParamSpec::text_list("streams", "stream names for out0, out1, ... (empty: the first eight streams in file order)")
                .defaults_to(std::vector<std::string>{}));
    c.param(ParamSpec::text_list("types", "expected message type of out0, out1, ..., checked against the file (empty entry: any)")
                .defaults_to(std::vector<std::string>{}));
    c.param(
        ParamSpec::real("rate", "replay speed relative to real time (0: as fast as possible; 1: real time)").defaults_to(0.0).at_least(0));
    return c;
  }

  void open(Context& ctx) override {
    const std::string path = ctx.param<std::string>("path");
    rate_ = ctx.param<double>("rate");
    const auto wanted = ctx.param<std::vector<std::string>>("streams");
    const auto types = ctx.param<std::vector<std::string>>("types");
    if (wanted.size() > kPorts) ctx.fail(fmt::format("streams names {} streams; the player has {} outputs", wanted.size(), kPorts));
    if (types.size() > kPorts) ctx.fail(fmt::format("types has {} entries; the player has {} outputs", types.size(), kPorts));

    // A scan of the framing alone finds every stream, wherever in the file it is declared.
    RecordingReader scan(path);
    RecordedPacket header;
    while (scan.next(header, false)) {
    }
    std::vector<std::string> available;
    for (const auto& s : scan.streams()) available.push_back(s.name);
    auto listing = [&] { return available.empty() ? std::string("none") : fmt::format("'{}'", fmt::join(available, "', '")); };
    std::vector<const StreamInfo*> chosen;
    if (wanted.empty()) {
      for (const auto& s : scan.streams())
        if (chosen.size() < kPorts) chosen.push_back(&s);
      if (scan.streams().size() > kPorts)
        ctx.warn(fmt::format("'{}' has {} streams; only the first {} are replayed (choose them with `streams:`)", path,
                             scan.streams().size(), kPorts));
    } else {
      for (const auto& name : wanted) {
        const StreamInfo* s = scan.find_stream(name);
        if (s == nullptr) ctx.fail(fmt::format("'{}' has no stream '{}'; its streams are {}", path, name, listing()));
        if (std::find(chosen.begin(), chosen.end(), s) != chosen.end()) ctx.fail(fmt::format("streams names '{}' twice", name));
        chosen.push_back(s);
      }
    }
    for (std::size_t k = 0; k < types.size(); ++k) {
      if (types[k].empty()) continue;
      if (k >= chosen.size())
        ctx.fail(fmt::format("types expects {} on '{}', which replays no stream ('{}' has {} streams: {})", types[k], kOut[k].name, path,
                             available.size(), listing()));
      if (!chosen[k]->type.empty() && chosen[k]->type != types[k])
        ctx.fail(fmt::format("stream '{}' of '{}' holds {}, but types expects {} on '{}'", chosen[k]->name, path, chosen[k]->type, types[k],
                             kOut[k].name));
    }
    for (std::size_t k = 0; k < chosen.size(); ++k) {
      const StreamInfo& s = *chosen[k];
      if (s.type.empty()) continue;  // never had a packet
      if (find_serializer(s.type) == nullptr)
        ctx.fail(
            fmt::format("stream '{}' of '{}' holds {}, which no loaded library can read: put the plugin defining it on the plugin "
                        "path (PERCEPT_PLUGIN_PATH)",
                        s.name, path, s.type));
      output_of_[s.id] = static_cast<int>(k);
    }
    reader_.emplace(path);
  }

  void process(Context& ctx) override {
    if (!pending_ && !(pending_ = read_next())) {
      finish(ctx);
      return;
    }
    const Timestamp t = packet_.timestamp;
    if (rate_ > 0 && !due(t)) return;
    while (pending_ && packet_.timestamp == t) {
      ctx.emit(kOut[static_cast<std::size_t>(output_)].name, packet_.decode());
      pending_ = read_next();
    }
    if (pending_)
      for (const auto& port : kOut) ctx.advance_bound(port.name, packet_.timestamp);
    if (reader_->size() > 0) ctx.set_progress(static_cast<double>(reader_->position()) / static_cast<double>(reader_->size()));
    if (!pending_) finish(ctx);
  }

 private:
  // Reads the next packet of a replayed stream into packet_ and output_; false at the end of the file.
  bool read_next() {
    while (reader_->next(packet_)) {
      auto it = output_of_.find(packet_.stream->id);
      if (it == output_of_.end()) continue;
      output_ = it->second;
      return true;
    }
    return false;
  }

  void finish(Context& ctx) {
    if (stopped_) return;
    stopped_ = true;
    if (reader_->end() != RecordingEnd::kEndRecord)
      ctx.warn(fmt::format("{}; replayed up to its last complete packet", reader_->problem()));
    else if (!reader_->problem().empty())
      ctx.warn(reader_->problem());
    ctx.stop();
  }

  // Paced replay: true once the wall clock has reached `t`. Sleeps at most a short slice per call, so
  // a stop request (SIGINT) is seen between slices even across long silences in the recording.
  bool due(Timestamp t) {
    using Clock = std::chrono::steady_clock;
    const auto now = Clock::now();
    if (!start_) start_ = std::make_pair(now, t);
    // In double, and capped at ~30 years, so that a tiny rate or a long recording cannot overflow.
    const double wait_ns = std::min((static_cast<double>(t) - static_cast<double>(start_->second)) / rate_, 1e18);
    const auto target = start_->first + std::chrono::nanoseconds(static_cast<std::int64_t>(wait_ns));
    if (now >= target) return true;
    std::this_thread::sleep_for(std::min<Clock::duration>(target - now, std::chrono::milliseconds(50)));
    return Clock::now() >= target;
  }

  double rate_ = 0.0;
  std::map<std::uint32_t, int> output_of_;  // stream id -> output index
  std::optional<RecordingReader> reader_;
  RecordedPacket packet_;  // the next packet to emit, when pending_
  bool pending_ = false;
  int output_ = 0;
  bool stopped_ = false;
  std::optional<std::pair<std::chrono::steady_clock::time_point, Timestamp>> start_;
};

PERCEPT_REGISTER_NODE(Player);

}  // namespace percept::io
