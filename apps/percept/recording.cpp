// `percept record PIPELINE --stream node.port ...` runs a pipeline exactly as `percept run` does, with
// a `recorder` node attached to the named outputs, so any stream of any pipeline, raw or intermediate,
// can be recorded without editing its YAML. (A pipeline that always records declares a recorder node
// itself.) `percept info FILE` describes a recording and checks every record's checksum: it exits 1
// when a record is damaged, 0 for an intact file and for one cut short.
#include "recording.hpp"

#include <fmt/format.h>

#include <map>
#include <set>

#include "percept/recording.hpp"

namespace percept::cli {

namespace {

constexpr std::size_t kRecorderInputs = 8;

struct Tap {
  std::string name;  // the stream's name in the file
  std::string node, port;
  std::string text;  // as given, for messages
};

// "node.port" or "name=node.port"; nullopt when it is neither.
std::optional<Tap> parse_tap(const std::string& text) {
  Tap tap;
  tap.text = text;
  std::string target = text;
  if (auto eq = text.find('='); eq != std::string::npos) {
    tap.name = text.substr(0, eq);
    target = text.substr(eq + 1);
  }
  const auto dot = target.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == target.size()) return std::nullopt;
  tap.node = target.substr(0, dot);
  tap.port = target.substr(dot + 1);
  if (tap.name.empty()) tap.name = target;
  return tap;
}

// The recorder as one more node of the loaded pipeline; the graph builder validates its connections.
void attach_recorder(LoadedPipeline& loaded, const std::vector<Tap>& taps, const std::string& output) {
  std::set<std::string> names;
  for (const auto& n : loaded.nodes) names.insert(n.name);
  NodeSpec rec;
  rec.name = "recorder";
  for (int i = 2; names.count(rec.name); ++i) rec.name = fmt::format("recorder_{}", i);
  rec.type = "recorder";
  const SourceLocation where{"percept record", 0, 0, {}};
  rec.where = rec.type_where = where;
  auto out = loaded.variables.find("out");  // absent only when the pipeline did not load: it is not run then
  const std::string path = !output.empty() ? output : (out == loaded.variables.end() ? "out" : out->second) + "/recording.prec";
  ParamText path_param;
  path_param.name = "path";
  path_param.text = path;
  path_param.where = path_param.key_where = where;
  rec.params.push_back(path_param);
  ParamText stream_names;
  stream_names.name = "names";
  stream_names.is_list = true;
  stream_names.where = stream_names.key_where = where;
  for (std::size_t k = 0; k < taps.size(); ++k) {
    const SourceLocation at{"--stream " + taps[k].text, 0, 0, {}};
    Connection c;
    c.to_port = fmt::format("in{}", k);
    c.from_node = taps[k].node;
    c.from_port = taps[k].port;
    c.where = c.port_where = at;
    rec.inputs.push_back(c);
    stream_names.items.push_back(taps[k].name);
    stream_names.item_where.push_back(at);
  }
  rec.params.push_back(stream_names);
  loaded.nodes.push_back(std::move(rec));
}

std::string seconds_or_dash(std::optional<Timestamp> t) { return t ? format_seconds(*t) : "-"; }

}  // namespace

int record_pipeline(RecordArgs& args) {
  if (args.streams.empty()) {
    fmt::print(stderr, "error: give the outputs to record, e.g. --stream doa.histogram (or name=node.port)\n");
    return kExitInvalid;
  }
  if (args.streams.size() > kRecorderInputs) {
    fmt::print(stderr, "error: {} streams given; one recorder takes at most {}\n  fix: declare more recorder nodes in the pipeline\n",
               args.streams.size(), kRecorderInputs);
    return kExitInvalid;
  }
  std::vector<Tap> taps;
  std::set<std::string> names;
  for (const auto& s : args.streams) {
    auto tap = parse_tap(s);
    if (!tap) {
      fmt::print(stderr, "error: --stream '{}' is not of the form node.port or name=node.port\n", s);
      return kExitInvalid;
    }
    if (!names.insert(tap->name).second) {
      fmt::print(stderr, "error: two streams are named '{}'\n  fix: name them with name=node.port\n", tap->name);
      return kExitInvalid;
    }
    taps.push_back(*tap);
  }
  std::string path;
  args.run.pipeline.amend = [&](LoadedPipeline& loaded) {
    attach_recorder(loaded, taps, args.output);
    path = loaded.nodes.back().params.front().text;
  };
  const int code = run_pipeline(args.run);
  if (!path.empty() && !args.run.quiet && code != kExitInvalid)
    fmt::print("recording: {} ({} stream{}; `percept info {}` describes it)\n", path, taps.size(), taps.size() == 1 ? "" : "s", path);
  return code;
}

int recording_info(const std::string& path) {
  struct Counts {
    std::int64_t packets = 0;
    std::uint64_t bytes = 0;
    std::optional<Timestamp> first, last;
  };
  std::optional<RecordingReader> reader;
  try {
    reader.emplace(path);
  } catch (const RecordingError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitInvalid;
  }
  std::map<std::uint32_t, Counts> counts;
  Counts all;
  RecordedPacket p;
  while (reader->next(p)) {
    for (Counts* c : {&counts[p.stream->id], &all}) {
      ++c->packets;
      c->bytes += p.payload_size;
      if (!c->first) c->first = p.timestamp;
      c->last = p.timestamp;
    }
  }

  std::string ending;
  if (reader->end() == RecordingEnd::kEndRecord)
    ending = fmt::format("closed by its recorder ({})", to_string(*reader->end_reason()));
  else
    ending = fmt::format("{}: {}; it replays up to its last complete packet", to_string(reader->end()), reader->problem());
  fmt::print("{}: Percept recording, format {}, {} bytes\n", path, reader->format_version(), reader->size());
  fmt::print("  {}\n", ending);
  if (reader->end() == RecordingEnd::kEndRecord && !reader->problem().empty()) fmt::print("  {}\n", reader->problem());
  if (reader->unknown_records() > 0) fmt::print("  {} records of kinds this build does not know were skipped\n", reader->unknown_records());
  fmt::print("  {} stream{}, {} packets", reader->streams().size(), reader->streams().size() == 1 ? "" : "s", all.packets);
  if (all.first)
    fmt::print(", {} s to {} s ({} s)", format_seconds(*all.first), format_seconds(*all.last), format_seconds(*all.last - *all.first));
  fmt::print("\n");
  // A file cut short is what a killed recorder leaves, and replays whole up to its end; a damaged
  // record means packets after it are lost, which a script checking its recordings must see.
  const int code = reader->end() == RecordingEnd::kDamaged ? kExitFailure : kExitOk;
  if (code != kExitOk) fmt::print(stderr, "error: {}\n", reader->problem());
  if (reader->streams().empty()) return code;

  std::size_t name_width = 4, type_width = 4;
  for (const auto& s : reader->streams()) {
    name_width = std::max(name_width, s.name.size());
    type_width = std::max(type_width, s.type.empty() ? 6 : s.type.size());
  }
  fmt::print("\n  {:>3}  {:<{}}  {:<{}}  {:>7}  {:>8}  {:>12}  {:>12}  {:>12}\n", "id", "name", name_width, "type", type_width, "version",
             "packets", "first (s)", "last (s)", "bytes");
  for (const auto& s : reader->streams()) {
    const Counts& c = counts[s.id];
    fmt::print("  {:>3}  {:<{}}  {:<{}}  {:>7}  {:>8}  {:>12}  {:>12}  {:>12}\n", s.id, s.name, name_width,
               s.type.empty() ? "(none)" : s.type, type_width, s.type_version, c.packets, seconds_or_dash(c.first), seconds_or_dash(c.last),
               c.bytes);
  }
  return code;
}

RecordingCommands::RecordingCommands(CLI::App& app, const std::function<void(CLI::App*, PipelineArgs&)>& add_pipeline_options,
                                     int default_threads) {
  record_args_.run.threads = default_threads;
  record_ = app.add_subcommand("record", "run a pipeline and record some of its streams to one file");
  add_pipeline_options(record_, record_args_.run.pipeline);
  record_->add_option("--stream", record_args_.streams, "an output to record, node.port or name=node.port (up to 8)")->take_all();
  record_->add_option("-o,--output", record_args_.output, "the recording to write (default <out>/recording.prec)");
  record_->add_option("--threads", record_args_.run.threads, "worker threads (outputs are identical for any number)")
      ->check(CLI::Range(1, 256));
  record_->add_flag("--quiet", record_args_.run.quiet, "no progress and no summary table");
  info_ = app.add_subcommand("info", "describe a recording: streams, types, packet counts, time span");
  info_->add_option("file", info_path_, "a recording (.prec)")->required();
}

std::optional<int> RecordingCommands::dispatch() {
  if (*record_) return record_pipeline(record_args_);
  if (*info_) return recording_info(info_path_);
  return std::nullopt;
}

}  // namespace percept::cli
