// Writes any message type as CSV: a `t` column (seconds), an optional constant `stream` column,
// then the message's fields; list messages write one row per element. Every row is complete when
// written, so the file stays valid if the run stops.
#include <fmt/format.h>

#include "percept/node.hpp"
#include "percept/output_file.hpp"
#include "percept/plugin.hpp"
#include "records.hpp"

namespace percept::io {

class CsvSink final : public Node {
 public:
  static constexpr Input<AnyMessage> kIn{"in", "packets to write"};
  static NodeContract contract() {
    return NodeContract("csv_sink", "writes every packet as CSV rows (t, [stream,] fields...)")
        .input(kIn)
        .param(ParamSpec::path("path", "the CSV file to write (its folder is created)"))
        .param(ParamSpec::text("stream", "a constant `stream` column (e.g. audio); empty: no such column").defaults_to(""));
  }
  void open(Context& ctx) override {
    path_ = ctx.param<std::string>("path");
    stream_ = ctx.param<std::string>("stream");
    file_ = OutputFile(path_);
  }
  void process(Context& ctx) override {
    const Packet& p = ctx.input(kIn);
    for (const Record& r : records_of(p)) {
      if (header_.empty()) write_header(r);
      if (r.size() != header_.size())
        ctx.fail(fmt::format("a {} at t={} s has {} fields, the file's header has {}", p.type().name, format_seconds(p.timestamp()),
                             r.size(), header_.size()));
      std::string line = format_seconds(p.timestamp());
      if (!stream_.empty()) line += "," + csv_quote(stream_);
      for (const Cell& c : r) line += "," + c.text;
      line += "\n";
      file_.write(line);
    }
  }
  void close(Context&) override { file_.close(); }

 private:
  void write_header(const Record& r) {
    std::string line = "t";
    if (!stream_.empty()) line += ",stream";
    for (const Cell& c : r) {
      line += "," + c.name;
      header_.push_back(c.name);
    }
    file_.write(line + "\n");
  }

  std::string path_, stream_;
  OutputFile file_;
  std::vector<std::string> header_;
};

PERCEPT_REGISTER_NODE(CsvSink);

}  // namespace percept::io
