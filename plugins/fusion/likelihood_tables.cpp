#include "likelihood_tables.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <stdexcept>

#include "percept/runtime/yaml_reader.hpp"

namespace percept::fusion {

namespace {

constexpr const char* kFormat = "percept-likelihood-tables/1";

std::optional<LikelihoodTable> read_table(const YamlReader& r, const YAML::Node& node, const std::string& path, std::size_t bins) {
  if (!r.check_map(node, path, {"samples", "rows"}, fmt::format("the `{}` table", path))) return std::nullopt;
  LikelihoodTable t;
  bool ok = true;
  const YAML::Node rows = node["rows"];
  if (!rows) {
    r.error(node, path, fmt::format("the `{}` table has no `rows`", path), fmt::format("give {} rows of {} numbers", bins, bins));
    return std::nullopt;
  }
  if (!rows.IsSequence() || rows.size() != bins) {
    r.error(
        rows, path + ".rows",
        fmt::format("the `{}` table must have {} rows (one per bin of edges_deg), not {}", path, bins, rows.IsSequence() ? rows.size() : 0),
        fmt::format("a table over {} bins is {}×{}", bins, bins, bins));
    return std::nullopt;
  }
  for (std::size_t k = 0; k < bins; ++k) {
    const YAML::Node row = rows[k];
    const std::string rpath = YamlReader::join(path + ".rows", k);
    auto values = r.reals(row, rpath, fmt::format("row {} of the `{}` table", k, path), bins);
    if (!values) {
      ok = false;
      continue;
    }
    for (std::size_t i = 0; i < bins; ++i)
      if (!std::isfinite((*values)[i]) || (*values)[i] < 0) {
        r.error(row[i], YamlReader::join(rpath, i),
                fmt::format("entry ({}, {}) of the `{}` table is {}: a likelihood is a finite number ≥ 0", k, i, path, (*values)[i]),
                "a row is a normalized histogram (or zeros for a bin never trained)");
        ok = false;
      }
    // A row is p(E | S_k) over the bins: it sums to 1, or is all zeros for a bin never trained. A
    // row off by more than rounding is a table written by hand or by something else.
    double sum = 0;
    for (const double v : *values) sum += v;
    if (ok && sum > 0 && std::abs(sum - 1.0) > 1e-3) {
      r.error(row, rpath, fmt::format("row {} of the `{}` table sums to {}, not 1: a row is p(E | S_{}) over the bins", k, path, sum, k),
              "normalize the row (or give zeros for a bin never trained); `percept train` writes such tables");
      ok = false;
    }
    t.rows.push_back(*values);
  }
  if (const YAML::Node s = node["samples"]) {
    if (!s.IsSequence() || s.size() != bins) {
      r.error(s, path + ".samples", fmt::format("`{}.samples` must list {} counts", path, bins));
      ok = false;
    } else {
      for (std::size_t k = 0; k < bins; ++k) {
        auto n = r.integer(s[k], YamlReader::join(path + ".samples", k), "a sample count");
        if (n && *n < 0) r.error(s[k], YamlReader::join(path + ".samples", k), "a sample count is ≥ 0");
        if (!n || *n < 0) ok = false;
        t.samples.push_back(n.value_or(0));
      }
    }
  } else {
    t.samples.assign(bins, 0);
  }
  if (!ok) return std::nullopt;
  return t;
}

void read_strings(const YamlReader& r, const YAML::Node& node, const std::string& path, std::map<std::string, std::string>& out) {
  if (!r.check_map(node, path, {}, fmt::format("`{}`", path))) return;
  for (const auto& [k, v] : YamlReader::entries(node)) {
    if (v.IsMap()) continue;  // nested provenance is kept in the file only
    if (auto s = r.scalar(v, YamlReader::join(path, k.Scalar()), "a provenance value")) out[k.Scalar()] = *s;
  }
}

}  // namespace

LikelihoodTables load_likelihood_tables(const std::filesystem::path& path) {
  Diagnostics diag;
  YamlReader r(path.string(), diag);
  LikelihoodTables t;
  auto root = r.load("likelihood table file");
  if (root && r.check_map(*root, "", {"format", "provenance", "parameters", "edges_deg", "audio", "vision"}, "the likelihood table file")) {
    const YAML::Node& top = *root;
    if (const YAML::Node fmt_node = top["format"])
      if (auto f = r.scalar(fmt_node, "format", "the format"); f && *f != kFormat)
        r.error(fmt_node, "format", fmt::format("unknown table format '{}'", *f), fmt::format("this build reads '{}'", kFormat));
    if (const YAML::Node p = top["provenance"]) read_strings(r, p, "provenance", t.provenance);
    if (const YAML::Node p = top["parameters"]) read_strings(r, p, "parameters", t.parameters);
    const YAML::Node edges = top["edges_deg"];
    if (!edges) r.error(top, "", "the likelihood table file has no `edges_deg`", "list the bins + 1 increasing bin edges in degrees");
    if (auto e = edges ? r.reals(edges, "edges_deg", "the bin edges") : std::nullopt) {
      bool increasing = e->size() >= 2;
      for (std::size_t i = 1; increasing && i < e->size(); ++i) increasing = (*e)[i] > (*e)[i - 1];
      if (!increasing)
        r.error(edges, "edges_deg", fmt::format("`edges_deg` must hold at least 2 increasing edges, not [{}]", fmt::join(*e, ", ")));
      else
        t.edges_deg = *e;
    }
    for (const char* m : {"audio", "vision"}) {
      const YAML::Node n = top[m];
      if (!n) {
        r.error(top, "", fmt::format("the likelihood table file has no `{}` table", m));
        continue;
      }
      if (t.edges_deg.empty()) continue;
      if (auto table = read_table(r, n, m, t.edges_deg.size() - 1)) (std::string(m) == "audio" ? t.audio : t.vision) = *table;
    }
  }
  if (!diag.empty()) {
    throw std::runtime_error(diag.format_problems() +
                             fmt::format("{} error{} in the likelihood tables.\n", diag.size(), diag.size() == 1 ? "" : "s"));
  }
  return t;
}

std::string format_likelihood_tables(const LikelihoodTables& t) {
  auto num = [](double v) { return fmt::format("{:.17g}", v); };
  auto list = [&](const std::vector<double>& v) {
    std::string s;
    for (double x : v) s += (s.empty() ? "" : ", ") + num(x);
    return "[" + s + "]";
  };
  auto quote = [](const std::string& s) {
    std::string out = "\"";
    for (char c : s) out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    return out + "\"";
  };
  std::string y = fmt::format(
      "# Likelihood tables of the Bayesian fusion rules (algorithms.md §A5–A6): row k of each table is the\n"
      "# mean normalized histogram of that modality while the speaker stood in bin k. Written by\n"
      "# likelihood_trainer; regenerate with the `command` below.\n"
      "format: {}\nprovenance:\n",
      kFormat);
  for (const auto& [k, v] : t.provenance) y += fmt::format("  {}: {}\n", k, quote(v));
  y += "parameters:\n";
  for (const auto& [k, v] : t.parameters) y += fmt::format("  {}: {}\n", k, quote(v));
  y += fmt::format("edges_deg: {}\n", list(t.edges_deg));
  for (const auto& [name, table] : {std::pair{"audio", &t.audio}, std::pair{"vision", &t.vision}}) {
    y += fmt::format("{}:\n  samples: [{}]\n  rows:\n", name, fmt::join(table->samples, ", "));
    for (const auto& row : table->rows) y += fmt::format("    - {}\n", list(row));
  }
  return y;
}

}  // namespace percept::fusion
