// Writes up to eight streams of any message types to one recording file (percept/recording.hpp), to
// be replayed by `player`. Ports are static in Percept, so the streams are the optional inputs
// in0..in7 and `names` names them. A stream is declared in the file when its first packet arrives,
// since that is when its type is known; a connected input that never sees a packet is declared at
// close with no type, so a replay can still name it.
//
// Each packet is handed to the operating system as it is written: a recorder that is killed leaves a
// file that replays up to its last complete packet. With the default `exact` sync every packet is
// seen once, at its own timestamp, which keeps the file in time order.
#include <fmt/format.h>

#include <array>
#include <optional>
#include <set>

#include "percept/node.hpp"
#include "percept/plugin.hpp"
#include "percept/recording.hpp"
#include "percept/serialization.hpp"

namespace percept::io {

class Recorder final : public Node {
 public:
  static constexpr int kPorts = 8;
  static constexpr std::array<Input<AnyMessage>, kPorts> kIn{{{"in0", "a stream to record"},
                                                              {"in1", "a stream to record"},
                                                              {"in2", "a stream to record"},
                                                              {"in3", "a stream to record"},
                                                              {"in4", "a stream to record"},
                                                              {"in5", "a stream to record"},
                                                              {"in6", "a stream to record"},
                                                              {"in7", "a stream to record"}}};
  static NodeContract contract() {
    NodeContract c("recorder", "writes the packets of its inputs in0..in7 to one recording file, replayed by player");
    for (const auto& port : kIn) c.optional_input(port);
    c.param(ParamSpec::path("path", "the recording to write (its folder is created); `percept info` describes it"));
    c.param(ParamSpec::text_list("names", "stream names of in0, in1, ... (missing or empty: the port name)")
                .defaults_to(std::vector<std::string>{}));
    return c;
  }

  void open(Context& ctx) override {
    const auto names = ctx.param<std::vector<std::string>>("names");
    if (names.size() > kPorts) ctx.fail(fmt::format("names has {} entries; the recorder has {} inputs", names.size(), kPorts));
    std::set<std::string> seen;
    for (int k = 0; k < kPorts; ++k) {
      const auto i = static_cast<std::size_t>(k);
      name_[i] = i < names.size() && !names[i].empty() ? names[i] : kIn[i].name;
      if (!ctx.connected(kIn[i].name)) {
        if (i < names.size() && !names[i].empty())
          ctx.warn(fmt::format("names gives '{}' to input '{}', which is not connected", names[i], kIn[i].name));
        continue;
      }
      if (!seen.insert(name_[i]).second) ctx.fail(fmt::format("two connected inputs are both named '{}'", name_[i]));
    }
    writer_.emplace(ctx.param<std::string>("path"));
  }

  void process(Context& ctx) override {
    for (int k = 0; k < kPorts; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const Packet& p = ctx.input(kIn[i]);
      if (p.empty()) continue;
      // Under a latest or nearest sync an input set may repeat an older packet: it is in the file already.
      if (last_[i] && p.timestamp() <= *last_[i]) continue;
      if (!stream_[i]) {
        const Serializer* s = find_serializer(p.type().name);
        if (s == nullptr)
          ctx.fail(
              fmt::format("input '{}' carries {}, which has no serializer: the library defining it must register one with "
                          "PERCEPT_REGISTER_SERIALIZER (percept/serialization.hpp)",
                          kIn[i].name, p.type().name));
        stream_[i] = writer_->add_stream(name_[i], s->type, s->version);
      }
      writer_->write(*stream_[i], p);
      last_[i] = p.timestamp();
    }
  }

  void close(Context& ctx) override {
    if (!writer_) return;
    for (int k = 0; k < kPorts; ++k) {
      const auto i = static_cast<std::size_t>(k);
      if (!stream_[i] && ctx.connected(kIn[i].name)) stream_[i] = writer_->add_stream(name_[i], "", 0);
    }
    writer_->finish(ctx.close_reason());
  }

 private:
  std::array<std::string, kPorts> name_;
  std::array<std::optional<std::uint32_t>, kPorts> stream_;
  std::array<std::optional<Timestamp>, kPorts> last_;
  std::optional<RecordingWriter> writer_;
};

PERCEPT_REGISTER_NODE(Recorder);

}  // namespace percept::io
