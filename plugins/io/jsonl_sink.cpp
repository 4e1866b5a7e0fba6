// Writes any message type as JSON lines: {"t": seconds, "type": name, fields...}; list messages put
// their elements under "items". One complete line per packet.
#include <fmt/format.h>

#include "percept/node.hpp"
#include "percept/output_file.hpp"
#include "percept/plugin.hpp"
#include "records.hpp"

namespace percept::io {

class JsonlSink final : public Node {
 public:
  static constexpr Input<AnyMessage> kIn{"in", "packets to write"};
  static NodeContract contract() {
    return NodeContract("jsonl_sink", "writes every packet as one JSON object per line")
        .input(kIn)
        .param(ParamSpec::path("path", "the JSON-lines file to write (its folder is created)"));
  }
  void open(Context& ctx) override { file_ = OutputFile(ctx.param<std::string>("path")); }
  void process(Context& ctx) override {
    const Packet& p = ctx.input(kIn);
    std::string line = fmt::format("{{\"t\":{},\"type\":{}", format_seconds(p.timestamp()), json_quote(p.type().name));
    auto records = records_of(p);
    auto object = [](const Record& r) {
      std::string out;
      for (std::size_t i = 0; i < r.size(); ++i) out += fmt::format("{}{}:{}", i ? "," : "", json_quote(r[i].name), r[i].json);
      return out;
    };
    if (p.type().is_list) {
      line += ",\"items\":[";
      for (std::size_t i = 0; i < records.size(); ++i) line += (i ? ",{" : "{") + object(records[i]) + "}";
      line += "]";
    } else if (!records.empty()) {
      line += "," + object(records.front());
    }
    line += "}\n";
    file_.write(line);
  }
  void close(Context&) override { file_.close(); }

 private:
  OutputFile file_;
};

PERCEPT_REGISTER_NODE(JsonlSink);

}  // namespace percept::io
