#include "compare_tracks.hpp"

#include "compare_bootstrap.hpp"
#include "csv_cells.hpp"
#include "percept/text_quoting.hpp"

#include <fmt/format.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>
#include <cmath>
#include <stdexcept>

namespace percept::cli {

void ClearMotTotals::add(const ClearMotTotals& o) {
  frames += o.frames;
  objects += o.objects;
  matches += o.matches;
  misses += o.misses;
  false_positives += o.false_positives;
  switches += o.switches;
  distance_sum += o.distance_sum;
  if (rule.empty()) rule = o.rule, gate = o.gate;
}

double ClearMotTotals::mota() const { return objects > 0 ? 1.0 - static_cast<double>(errors()) / static_cast<double>(objects) : NAN; }
double ClearMotTotals::motp() const { return matches > 0 ? distance_sum / static_cast<double>(matches) : NAN; }

ClearMotTotals read_clear_mot_json(const std::filesystem::path& file) {
  boost::property_tree::ptree tree;
  try {
    boost::property_tree::read_json(file.string(), tree);
  } catch (const boost::property_tree::json_parser_error& e) {
    throw std::runtime_error(fmt::format("{}:{}: not valid JSON: {}", file.string(), e.line(), e.message()));
  }
  auto count = [&](const char* key) {
    const auto v = tree.get_optional<std::int64_t>(key);
    if (!v) throw std::runtime_error(fmt::format("{}: no integer '{}' (is it clear_mot's output?)", file.string(), key));
    return *v;
  };
  ClearMotTotals t;
  t.frames = count("num_frames");
  t.objects = count("num_objects");
  t.matches = count("num_detections");
  t.misses = count("num_misses");
  t.false_positives = count("num_false_positives");
  t.switches = count("num_switches");
  // motp is null without matches.
  if (const auto motp = tree.get_optional<double>("motp"); motp && t.matches > 0) t.distance_sum = *motp * static_cast<double>(t.matches);
  t.rule = tree.get<std::string>("rule", "");
  for (const char* key : {"gate_m", "iou_threshold"})
    if (const auto v = tree.get_optional<std::string>(key)) t.gate = fmt::format("{} {}", key, *v);
  return t;
}

namespace {

std::string percent(double v) { return std::isfinite(v) ? fmt::format("{:.1f}%", 100 * v) : "-"; }
std::string points(double v) { return std::isfinite(v) ? fmt::format("{:+.1f}", 100 * v) : "-"; }
std::string number(double v) { return std::isfinite(v) ? fmt::format("{:.6f}", v) : ""; }

}  // namespace

std::string tracks_markdown(const std::vector<std::string>& variants, const std::vector<std::string>& columns,
                            const std::vector<std::vector<std::size_t>>& members,
                            const std::vector<std::vector<ClearMotTotals>>& per_recording, int resamples, std::uint64_t seed,
                            std::string& csv) {
  auto pooled = [&](std::size_t v, std::size_t c) {
    ClearMotTotals t;
    for (std::size_t r : members[c]) t.add(per_recording[v][r]);
    return t;
  };
  const ClearMotTotals any = pooled(0, 0);
  std::string md = fmt::format(
      "\n**MOTA** (CLEAR MOT on the target, rule {}, {}; differences in percentage points to `{}` with paired bootstrap 95% "
      "intervals over the recordings)\n\n| variant |",
      any.rule, any.gate, variants[0]);
  for (const auto& c : columns) md += fmt::format(" {} |", markdown_cell(c));
  md += "\n|---|";
  for (std::size_t c = 0; c < columns.size(); ++c) md += "---:|";
  md += "\n";
  for (std::size_t v = 0; v < variants.size(); ++v) {
    md += fmt::format("| {} |", variants[v]);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const ClearMotTotals t = pooled(v, c);
      std::string cell = percent(t.mota());
      DifferenceInterval d{NAN, NAN, NAN, 0};
      if (v > 0) {
        // MOTA is a ratio of sums: (objects - errors) / objects.
        std::vector<PairedUnit> units;
        for (std::size_t r : members[c]) {
          const ClearMotTotals& a = per_recording[0][r];
          const ClearMotTotals& b = per_recording[v][r];
          units.push_back({static_cast<double>(a.objects - a.errors()), static_cast<double>(a.objects),
                           static_cast<double>(b.objects - b.errors()), static_cast<double>(b.objects)});
        }
        d = paired_bootstrap(units, resamples, seed);
        cell += fmt::format(" ({} [{}, {}])", points(d.difference), points(d.lo), points(d.hi));
      }
      md += " " + cell + " |";
      csv += fmt::format("mota,{},{},{},{},{},{},{},{}\n", variants[v], csv_quote(columns[c]), members[c].size(), t.frames,
                         number(t.mota()), number(d.difference), number(d.lo), number(d.hi));
      for (const auto& [name, value] : {std::pair{"misses", t.misses}, {"false_positives", t.false_positives}, {"switches", t.switches}})
        csv += fmt::format("{},{},{},{},{},{},,,\n", name, variants[v], csv_quote(columns[c]), members[c].size(), t.frames, value);
    }
    md += "\n";
  }
  for (std::size_t v = 0; v < variants.size(); ++v) {
    md += fmt::format(
        "\n**Table 1, `{}`** (the seed's columns; MOTP in {})\n\n| condition | recordings | frames | misses | false positives | "
        "switches | MOTA | MOTP |\n|---|---:|---:|---:|---:|---:|---:|---:|\n",
        variants[v], any.rule == "iou" ? "1 - IoU" : "m");
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const ClearMotTotals t = pooled(v, c);
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", markdown_cell(columns[c]), members[c].size(), t.frames, t.misses,
                        t.false_positives, t.switches, percent(t.mota()), std::isfinite(t.motp()) ? fmt::format("{:.3f}", t.motp()) : "-");
    }
  }
  return md;
}

}  // namespace percept::cli
