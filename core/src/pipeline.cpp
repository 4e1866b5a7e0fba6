#include "percept/runtime/pipeline.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <optional>
#include <set>

#include "percept/runtime/yaml_reader.hpp"

namespace percept {

namespace {

// yaml-cpp's non-const operator[] mutates documents (platform-facts.md): every lookup here is const.
using Yaml = const YAML::Node;

struct NodePatch {
  NodeSpec spec;
  bool remove = false;
  bool has_type = false;
  std::vector<std::string> disconnected;  // inputs set to null
};

struct ParsedVariant {
  VariantSpec info;
  std::vector<NodePatch> patches;
};

struct ParsedFile {
  PipelineFile file;
  std::vector<NodeSpec> nodes;
  std::vector<ParsedVariant> variants;
  SourceLocation variants_where;
  bool readable = false;  // the file was read and parsed as YAML
};

// The pipeline's structure on top of the shared YAML helpers (yaml_reader.hpp).
class Parser : public YamlReader {
 public:
  Parser(std::string file, Diagnostics& diag) : YamlReader(std::move(file), diag), diag_(diag) {}

  std::optional<Connection> connection(Yaml& key, Yaml& value, const std::string& port, const std::string& path) {
    Connection c;
    c.to_port = port;
    c.where = at(value, path);
    c.port_where = at(key, path);
    std::string from;
    if (value.IsMap()) {
      if (!check_map(value, path, {"from", "back_edge", "queue", "policy"}, "an input connection")) return std::nullopt;
      Yaml f = value["from"];
      if (!f) {
        diag_.error(at(value, path), fmt::format("input '{}' has no `from`", port), "write `{from: <node>.<port>, back_edge: true}`");
        return std::nullopt;
      }
      auto s = scalar(f, path + ".from", "`from`");
      if (!s) return std::nullopt;
      from = *s;
      c.where = at(f, path + ".from");
      if (Yaml b = value["back_edge"]) {
        auto text = scalar(b, path + ".back_edge", "`back_edge`");
        if (text && (*text == "true" || *text == "false"))
          c.back_edge = *text == "true";
        else if (text)
          diag_.error(at(b, path + ".back_edge"), fmt::format("back_edge must be true or false, got '{}'", *text));
      }
      if (Yaml q = value["queue"]) {
        auto text = scalar(q, path + ".queue", "`queue`");
        try {
          std::size_t used = 0;
          if (text) c.queue = std::stoll(*text, &used);
          if (text && used != text->size()) throw std::invalid_argument("trailing text");
        } catch (const std::exception&) {
          diag_.error(at(q, path + ".queue"), fmt::format("queue must be a number of packets, got '{}'", text.value_or("")),
                      "give the queue's capacity, e.g. `queue: 8`");
        }
      }
      if (Yaml pol = value["policy"]) c.policy = scalar(pol, path + ".policy", "`policy`").value_or("");
    } else if (value.IsScalar()) {
      from = value.Scalar();
    } else {
      diag_.error(c.where, fmt::format("input '{}' must be `<node>.<port>` or `{{from: <node>.<port>, back_edge: true}}`", port));
      return std::nullopt;
    }
    auto dot = from.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == from.size() || from.find('.', dot + 1) != std::string::npos) {
      diag_.error(c.where, fmt::format("input '{}' connects to '{}', expected <node>.<port>", port, from),
                  "name the producing node and its output port, e.g. `mic.frames`");
      return std::nullopt;
    }
    c.from_node = from.substr(0, dot);
    c.from_port = from.substr(dot + 1);
    return c;
  }

  std::optional<SyncText> sync(Yaml& value, const std::string& path) {
    SyncText s;
    s.where = at(value, path);
    if (value.IsScalar()) {
      s.policy = value.Scalar();
      return s;
    }
    if (!check_map(value, path, {"policy", "tolerance", "primary"}, "a sync policy")) return std::nullopt;
    if (Yaml p = value["policy"]) s.policy = scalar(p, path + ".policy", "`policy`").value_or("exact");
    if (Yaml p = value["primary"]) s.primary = scalar(p, path + ".primary", "`primary`").value_or("");
    if (Yaml t = value["tolerance"]) {
      try {
        s.tolerance_s = t.as<double>();
      } catch (const YAML::Exception&) {
        diag_.error(at(t, path + ".tolerance"), fmt::format("sync tolerance must be a number of seconds, got '{}'", t.Scalar()));
      }
      if (s.policy == "exact" || s.policy == "latest")
        diag_.error(at(t, path + ".tolerance"),
                    fmt::format("a sync tolerance applies to policy nearest only, and this one is {}", s.policy),
                    "write `policy: nearest` to pair packets within the tolerance, or leave the tolerance out");
    }
    if (Yaml p = value["primary"]; p && s.policy == "exact")
      diag_.error(at(p, path + ".primary"), "exact sync has no primary input: every input set holds one timestamp",
                  "write `policy: nearest` or `policy: latest` for sets driven by one input, or leave `primary` out");
    return s;
  }

  void params(Yaml& value, const std::string& node, const std::string& path, std::vector<ParamText>& out) {
    if (!check_map(value, path, {}, "`params`")) return;
    for (auto it = value.begin(); it != value.end(); ++it) {
      // Copies, not references: yaml-cpp's iterator proxies die at the end of each expression.
      const YAML::Node key = it->first;
      const YAML::Node item_value = it->second;
      ParamText p;
      p.name = key.Scalar();
      const std::string p_path = path + "." + p.name;
      p.key_where = at(key, p_path);
      p.where = at(item_value, p_path);
      if (item_value.IsScalar()) {
        p.text = item_value.Scalar();
      } else if (item_value.IsSequence()) {
        p.is_list = true;
        for (const auto& item : item_value) {
          if (!item.IsScalar()) {
            diag_.error(at(item, p_path), fmt::format("parameter '{}' of node '{}' must be a list of plain values", p.name, node),
                        "write the list as [a, b, c] of numbers or words (`percept inspect <type>` gives what each parameter takes)");
            continue;
          }
          p.items.push_back(item.Scalar());
          p.item_where.push_back(at(item, p_path));
        }
      } else {
        diag_.error(p.where,
                    fmt::format("parameter '{}' of node '{}' is {}, not a value or a list of values", p.name, node,
                                item_value.IsNull() ? "empty (~ or nothing after the colon)" : "a map"),
                    "give it a value, e.g. `" + p.name + ": 0.5`, or leave it out for its default (`percept inspect <type>` lists them)");
        p.unresolved = true;  // reported here; it still counts as given, so it is not "missing" too
      }
      bool duplicate = false;
      for (const auto& q : out) duplicate = duplicate || q.name == p.name;
      if (!duplicate) out.push_back(std::move(p));
    }
  }

  // A node definition, or (patch) a variant's change of one.
  std::optional<NodePatch> node(const std::string& name, Yaml& key, Yaml& value, const std::string& path, bool patch) {
    NodePatch n;
    n.spec.name = name;
    n.spec.where = at(key, path);
    // `inputs` and --set name a node's port or parameter as <node>.<name>, so a node name holds no dot.
    const bool identifier = !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) != 0 || name[0] == '_') &&
                            std::all_of(name.begin(), name.end(),
                                        [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-'; });
    if (!identifier) {
      diag_.error(n.spec.where, fmt::format("'{}' cannot name a node", name),
                  "name nodes with letters, digits, '_' and '-', starting with a letter or '_' (inputs refer to them as <node>.<port>)");
      return std::nullopt;
    }
    if (patch && value.IsNull()) {
      n.remove = true;
      return n;
    }
    if (!check_map(value, path, {"type", "params", "inputs", "sync", "doc"}, fmt::format("node '{}'", name))) return std::nullopt;
    if (Yaml t = value["type"]) {
      n.spec.type = scalar(t, path + ".type", "`type`").value_or("");
      n.spec.type_where = at(t, path + ".type");
      n.has_type = true;
    } else if (!patch) {
      diag_.error(at(key, path), fmt::format("node '{}' has no `type`", name), "add `type: <node type>` (`percept plugins` lists them)");
      return std::nullopt;
    }
    if (Yaml p = value["params"]) params(p, name, path + ".params", n.spec.params);
    if (Yaml in = value["inputs"]) {
      if (check_map(in, path + ".inputs", {}, "`inputs`"))
        for (auto it = in.begin(); it != in.end(); ++it) {
          const std::string port = it->first.Scalar();
          const bool seen = std::find(n.disconnected.begin(), n.disconnected.end(), port) != n.disconnected.end() ||
                            std::any_of(n.spec.inputs.begin(), n.spec.inputs.end(), [&](const Connection& x) { return x.to_port == port; });
          if (seen) continue;  // a duplicate key, reported by check_map; the first one counts
          if (patch && it->second.IsNull()) {
            n.disconnected.push_back(port);
            continue;
          }
          if (auto c = connection(it->first, it->second, port, path + ".inputs." + port)) n.spec.inputs.push_back(*c);
        }
    }
    if (Yaml s = value["sync"]) n.spec.sync = sync(s, path + ".sync");
    return n;
  }

  ParsedFile file(Yaml& root, const std::filesystem::path& path) {
    ParsedFile out;
    out.file.path = path;
    out.file.name = path.stem().string();
    if (!check_map(root, "", {"pipeline", "doc", "defaults", "plugin_path", "nodes", "variants"}, "the pipeline")) return out;
    if (Yaml n = root["pipeline"]) out.file.name = scalar(n, "pipeline", "`pipeline`").value_or(out.file.name);
    if (Yaml d = root["doc"]) out.file.doc = scalar(d, "doc", "`doc`").value_or("");
    if (Yaml d = root["defaults"]; d && check_map(d, "defaults", {}, "`defaults`"))
      for (auto it = d.begin(); it != d.end(); ++it)
        if (auto v = scalar(it->second, "defaults." + it->first.Scalar(), "a default")) out.file.defaults.emplace(it->first.Scalar(), *v);
    if (Yaml pp = root["plugin_path"]; pp && !pp.IsNull()) {  // `plugin_path:` with nothing after it names no folder
      auto add_folder = [&](const Yaml& item, const std::string& path) {
        if (auto dir = scalar(item, path, "a plugin folder")) {
          out.file.plugin_path.push_back(*dir);
          out.file.plugin_path_where.push_back(at(item, path));
        }
      };
      if (pp.IsSequence()) {
        for (std::size_t i = 0; i < pp.size(); ++i) add_folder(pp[i], fmt::format("plugin_path[{}]", i));
      } else {
        add_folder(pp, "plugin_path");
      }
    }
    Yaml nodes = root["nodes"];
    if (!nodes)
      diag_.error(at(root, ""), "the pipeline has no `nodes`", "add a `nodes:` map naming each node, its type, params and inputs");
    else if (check_map(nodes, "nodes", {}, "`nodes`") && nodes.size() == 0)
      diag_.error(at(nodes, "nodes"), "the pipeline's `nodes` map is empty, so it would do nothing",
                  "name each node under `nodes:` with its type, params and inputs");
    else if (nodes.IsMap())
      for (auto it = nodes.begin(); it != nodes.end(); ++it) {
        const std::string name = it->first.Scalar();
        if (std::any_of(out.nodes.begin(), out.nodes.end(), [&](const NodeSpec& s) { return s.name == name; })) continue;
        if (auto n = node(name, it->first, it->second, "nodes." + name, false)) out.nodes.push_back(n->spec);
      }
    if (Yaml vars = root["variants"]) {
      for (auto it = root.begin(); it != root.end(); ++it)
        if (it->first.Scalar() == "variants") out.variants_where = at(it->first, "variants");
      if (check_map(vars, "variants", {}, "`variants`"))
        for (auto it = vars.begin(); it != vars.end(); ++it) {
          ParsedVariant v;
          v.info.name = it->first.Scalar();
          const std::string vpath = "variants." + v.info.name;
          v.info.where = at(it->first, vpath);
          if (v.info.name == "base")
            diag_.error(v.info.where, "a variant may not be called 'base'", "'base' always means the unpatched pipeline; rename it");
          if (!check_map(it->second, vpath, {"doc", "nodes"}, fmt::format("variant '{}'", v.info.name))) continue;
          if (Yaml d = it->second["doc"]) v.info.doc = scalar(d, vpath + ".doc", "`doc`").value_or("");
          if (Yaml pn = it->second["nodes"]; pn && check_map(pn, vpath + ".nodes", {}, "a variant's `nodes`"))
            for (auto jt = pn.begin(); jt != pn.end(); ++jt) {
              const std::string name = jt->first.Scalar();
              v.info.patched_nodes.push_back(name);
              if (auto p = node(name, jt->first, jt->second, vpath + ".nodes." + name, true)) v.patches.push_back(*p);
            }
          out.file.variants.push_back(v.info);
          out.variants.push_back(std::move(v));
        }
    }
    return out;
  }

 private:
  Diagnostics& diag_;
};

ParsedFile parse_file(const std::filesystem::path& path, Diagnostics& diag) {
  const std::string file = path.string();
  Parser parser(file, diag);
  const std::optional<YAML::Node> root = parser.load("pipeline file");
  if (!root) return {};
  ParsedFile parsed = parser.file(*root, path);
  parsed.readable = true;
  return parsed;
}

void apply_variant(const ParsedVariant& v, std::vector<NodeSpec>& nodes, Diagnostics& diag) {
  for (const auto& patch : v.patches) {
    auto it = std::find_if(nodes.begin(), nodes.end(), [&](const NodeSpec& n) { return n.name == patch.spec.name; });
    if (patch.remove) {
      if (it == nodes.end())
        diag.error(patch.spec.where,
                   fmt::format("variant '{}' removes node '{}', which the pipeline does not have", v.info.name, patch.spec.name));
      else
        nodes.erase(it);
      continue;
    }
    if (it == nodes.end()) {
      if (!patch.has_type) {
        std::vector<std::string> names;
        for (const auto& n : nodes) names.push_back(n.name);
        const std::string hint = did_you_mean(patch.spec.name, names);
        diag.error(
            patch.spec.where,
            fmt::format("variant '{}' adds node '{}' without a `type`{}", v.info.name, patch.spec.name, hint.empty() ? "" : "; " + hint),
            "give the new node a type, or fix the name of the node to patch");
        continue;
      }
      nodes.push_back(patch.spec);
      continue;
    }
    NodeSpec& target = *it;
    if (patch.has_type) {
      target.type = patch.spec.type;
      target.type_where = patch.spec.type_where;
      target.params = patch.spec.params;  // parameters belong to a type
    } else {
      for (const auto& p : patch.spec.params) {
        auto q = std::find_if(target.params.begin(), target.params.end(), [&](const ParamText& x) { return x.name == p.name; });
        if (q == target.params.end())
          target.params.push_back(p);
        else
          *q = p;
      }
    }
    for (const auto& port : patch.disconnected) std::erase_if(target.inputs, [&](const Connection& c) { return c.to_port == port; });
    for (const auto& c : patch.spec.inputs) {
      auto q = std::find_if(target.inputs.begin(), target.inputs.end(), [&](const Connection& x) { return x.to_port == c.to_port; });
      if (q == target.inputs.end())
        target.inputs.push_back(c);
      else
        *q = c;
    }
    if (patch.spec.sync) target.sync = patch.spec.sync;
  }
}

// The names of the ${name} references in `text`, in order (an unterminated one ends the list).
std::vector<std::string> referenced_variables(const std::string& text) {
  std::vector<std::string> names;
  for (std::size_t open = text.find("${"); open != std::string::npos; open = text.find("${", open + 2)) {
    const auto close = text.find('}', open);
    if (close == std::string::npos) break;
    names.push_back(text.substr(open + 2, close - open - 2));
  }
  return names;
}

// One substitution: the variables being expanded (outermost first), each variable's expansion once
// it is known (a value may name another many times), and the cycles already reported.
struct Expansion {
  std::vector<std::string> chain;
  std::map<std::string, std::string> done;
  std::set<std::string> cycles_reported;
  bool failed = false, too_long = false;
};

// A value that expands past this is a mistake (variables doubling each other), not a parameter.
constexpr std::size_t kLongestExpansion = 1 << 20;

// Replaces ${name} in `text`, and in the values it brings in; reports undefined names and cycles at
// `where`.
std::string substitute(const std::string& text, const std::map<std::string, std::string>& vars, const SourceLocation& where,
                       Diagnostics& diag, Expansion& x) {
  std::string out;
  std::size_t pos = 0;
  while (true) {
    auto open = text.find("${", pos);
    if (open == std::string::npos) break;
    auto close = text.find('}', open);
    if (close == std::string::npos) {
      diag.error(where, fmt::format("unterminated variable reference in '{}'", text), "write variables as ${name}");
      x.failed = true;
      return text;
    }
    out += text.substr(pos, open - pos);
    const std::string name = text.substr(open + 2, close - open - 2);
    auto it = vars.find(name);
    if (name.empty()) {
      diag.error(where, fmt::format("'{}' refers to a variable with no name ('${{}}')", text), "write variables as ${name}");
      x.failed = true;
    } else if (it == vars.end()) {
      std::vector<std::string> names;
      for (const auto& [k, v] : vars) names.push_back(k);
      std::string hint = did_you_mean(name, names);
      diag.error(where, fmt::format("undefined variable '${{{}}}'{}", name, hint.empty() ? "" : "; " + hint),
                 fmt::format("pass `--set {}=<value>` or add `{}: <value>` under `defaults:`", name, name));
      x.failed = true;
    } else if (const auto loop = std::find(x.chain.begin(), x.chain.end(), name); loop != x.chain.end()) {
      std::vector<std::string> cycle(loop, x.chain.end());
      // One cycle, whichever member it was entered by: known by its members from the smallest name on.
      std::vector<std::string> canonical = cycle;
      std::rotate(canonical.begin(), std::min_element(canonical.begin(), canonical.end()), canonical.end());
      cycle.push_back(name);
      if (x.cycles_reported.insert(fmt::format("{}", fmt::join(canonical, " "))).second)
        diag.error(where, fmt::format("variable '{}' refers to itself: {}", name, fmt::join(cycle, " -> ")),
                   "give one of them a value that does not use the others");
      x.failed = true;
      return text;
    } else if (const auto known = x.done.find(name); known != x.done.end()) {
      out += known->second;
    } else {
      x.chain.push_back(name);
      std::string value = substitute(it->second, vars, where, diag, x);
      x.chain.pop_back();
      if (x.too_long) return text;
      // Kept even when it failed: its errors are reported, and expanding it again would cost as much.
      x.done.emplace(name, value);
      out += value;
    }
    if (out.size() > kLongestExpansion) {
      if (!x.too_long)
        diag.error(where, fmt::format("the value expands to more than {} characters", kLongestExpansion),
                   "check the variables it refers to: one of them repeats another");
      x.too_long = x.failed = true;
      return text;
    }
    pos = close + 1;
  }
  return out + text.substr(pos);
}

std::string substitute(const std::string& text, const std::map<std::string, std::string>& vars, const SourceLocation& where,
                       Diagnostics& diag) {
  Expansion x;
  return substitute(text, vars, where, diag, x);
}

}  // namespace

PipelineFile read_pipeline_header(const std::filesystem::path& path) {
  Diagnostics diag;
  ParsedFile parsed = parse_file(path, diag);
  if (!diag.empty()) throw InvalidPipeline(std::move(diag));
  return parsed.file;
}

LoadedPipeline load_pipeline(const PipelineRequest& request) {
  Diagnostics diag;
  LoadedPipeline out = load_pipeline(request, diag);
  if (!diag.empty()) throw InvalidPipeline(std::move(diag));
  return out;
}

LoadedPipeline load_pipeline(const PipelineRequest& request, Diagnostics& diag) {
  ParsedFile parsed = parse_file(request.path, diag);
  LoadedPipeline out;
  out.file = parsed.file;
  out.nodes = parsed.nodes;
  // An unreadable file has no variables or variants to check --set and --variant against.
  if (!parsed.readable) return out;

  if (!request.variant.empty() && request.variant != "base") {
    if (request.variant.back() == '+')
      diag.error(SourceLocation{"--variant " + request.variant, 0, 0, ""}, fmt::format("'{}' ends with '+'", request.variant),
                 "join variant names with single '+' signs, e.g. a+b");
    std::set<std::string> applied;
    std::string_view rest = request.variant;
    while (!rest.empty()) {
      auto plus = rest.find('+');
      std::string name(rest.substr(0, plus));
      if (name.empty()) {
        diag.error(SourceLocation{"--variant " + request.variant, 0, 0, ""}, fmt::format("'{}' names an empty variant", request.variant),
                   "join variant names with single '+' signs, e.g. a+b");
        if (plus == std::string_view::npos) break;
        rest.remove_prefix(plus + 1);
        continue;
      }
      auto v = std::find_if(parsed.variants.begin(), parsed.variants.end(), [&](const ParsedVariant& x) { return x.info.name == name; });
      if (name == "base") {  // alone (`base+` has had its error) it is the pipeline as written
        if (request.variant.find_first_not_of('+', 4) != std::string::npos || request.variant.rfind("base", 0) != 0)
          diag.error(SourceLocation{"--variant " + request.variant, 0, 0, ""},
                     fmt::format("'{}' joins base with other variants, but base is the pipeline without any", request.variant),
                     "leave base out: the other variants already apply to the base pipeline");
      } else if (v == parsed.variants.end()) {
        std::vector<std::string> names;
        for (const auto& x : parsed.variants) names.push_back(x.info.name);
        std::string hint = did_you_mean(name, names);
        SourceLocation where = parsed.variants_where.line ? parsed.variants_where : SourceLocation{request.path.string(), 0, 0, "variants"};
        diag.error(where, fmt::format("unknown variant '{}'{}", name, hint.empty() ? "" : "; " + hint),
                   names.empty() ? "this pipeline defines no variants"
                                 : fmt::format("variants of this pipeline: base, {}", fmt::join(names, ", ")));
      } else if (!applied.insert(name).second) {
        diag.error(SourceLocation{"--variant " + request.variant, 0, 0, ""}, fmt::format("variant '{}' is named twice", name),
                   "name each variant once");
      } else {
        apply_variant(*v, out.nodes, diag);
      }
      if (plus == std::string_view::npos) break;
      rest.remove_prefix(plus + 1);
    }
  }

  // Variables: --set wins over defaults; ${out} defaults to out/<pipeline name>.
  out.variables = parsed.file.defaults;
  for (const auto& [k, v] : request.variables) out.variables[k] = v;
  // A --set of a variable that the file never mentions (in any node, variant, default or plugin_path)
  // is a typo, not a setting: say so rather than run without it.
  std::set<std::string> mentioned{"out"};
  auto mentions_in = [&](const std::string& text) {
    for (const std::string& name : referenced_variables(text)) mentioned.insert(name);
  };
  auto mentions_of = [&](const NodeSpec& node) {
    for (const ParamText& p : node.params) {
      mentions_in(p.text);
      for (const auto& item : p.items) mentions_in(item);
    }
  };
  for (const auto& [k, v] : parsed.file.defaults) mentioned.insert(k), mentions_in(v);
  for (const auto& dir : parsed.file.plugin_path) mentions_in(dir);
  for (const NodeSpec& node : parsed.nodes) mentions_of(node);
  for (const ParsedVariant& v : parsed.variants)
    for (const NodePatch& patch : v.patches) mentions_of(patch.spec);
  for (const auto& [k, v] : request.variables)
    if (!mentioned.count(k)) {
      std::vector<std::string> names(mentioned.begin(), mentioned.end());
      const std::string hint = did_you_mean(k, names);
      diag.error(
          SourceLocation{"--set " + k, 0, 0, ""}, fmt::format("the pipeline uses no variable '{}'{}", k, hint.empty() ? "" : "; " + hint),
          fmt::format("its variables: {} (or set a node's parameter with --set <node>.<parameter>=<value>)", fmt::join(names, ", ")));
    }
  if (!out.variables.count("out")) out.variables["out"] = "out/" + parsed.file.name;

  for (const auto& [key, value] : request.overrides) {
    auto dot = key.find('.');
    std::string node = key.substr(0, dot), param = key.substr(dot + 1);
    auto it = std::find_if(out.nodes.begin(), out.nodes.end(), [&](const NodeSpec& n) { return n.name == node; });
    SourceLocation where{"--set " + key, 0, 0, ""};
    if (it == out.nodes.end()) {
      std::vector<std::string> names;
      for (const auto& n : out.nodes) names.push_back(n.name);
      const std::string hint = did_you_mean(node, names);
      diag.error(where, fmt::format("the pipeline has no node '{}'{}", node, hint.empty() ? "" : "; " + hint),
                 "use --set <node>.<parameter>=<value> with a node of this pipeline");
      continue;
    }
    ParamText p{param, false, value, {}, where, {}, where, false, {}};
    if (auto items = parse_flow_list(value)) {
      p.is_list = true;
      p.items = *items;
    }
    auto q = std::find_if(it->params.begin(), it->params.end(), [&](const ParamText& x) { return x.name == param; });
    if (q == it->params.end())
      it->params.push_back(p);
    else
      *q = p;
  }

  // An error about a substituted value is reported where the ${name} is used; it also says where
  // the value came from, since that is what to change.
  // A value that refers to other variables names theirs too (a default `${input}/camera.yaml` with
  // --set input=…): the bad part may be any of them.
  auto origin_of = [&](const std::string& text) {
    std::string origin;
    std::set<std::string> named;
    auto name_all = [&](auto& self, const std::string& of) -> void {
      for (const std::string& name : referenced_variables(of)) {
        const auto value = out.variables.find(name);
        if (value == out.variables.end() || !named.insert(name).second) continue;
        // ${out} is set by --out (the CLI passes it as a variable), else by defaults: or out/<pipeline>.
        const bool from_set = request.variables.count(name) != 0, is_out = name == "out";
        const std::string source = from_set                           ? (is_out ? "--out " : "--set " + name + "=") + value->second
                                   : parsed.file.defaults.count(name) ? std::string("defaults:")
                                                                      : std::string("the default out/<pipeline name>");
        origin += fmt::format("{}${{{}}} = '{}', from {}", origin.empty() ? "" : "; ", name, value->second, source);
        self(self, value->second);
      }
    };
    name_all(name_all, text);
    return origin;
  };
  for (auto& node : out.nodes)
    for (auto& p : node.params) {
      p.origin = origin_of(p.text);
      for (const auto& item : p.items)
        if (std::string o = origin_of(item); !o.empty()) p.origin += (p.origin.empty() ? "" : "; ") + o;
      const std::size_t before = diag.size();
      p.text = substitute(p.text, out.variables, p.where, diag);
      for (std::size_t i = 0; i < p.items.size(); ++i)
        p.items[i] = substitute(p.items[i], out.variables, i < p.item_where.size() ? p.item_where[i] : p.where, diag);
      p.unresolved = p.unresolved || diag.size() != before;
    }
  for (std::size_t i = 0; i < out.file.plugin_path.size(); ++i) {
    std::string& dir = out.file.plugin_path[i];
    const SourceLocation where =
        i < out.file.plugin_path_where.size() ? out.file.plugin_path_where[i] : SourceLocation{request.path.string(), 0, 0, "plugin_path"};
    const std::size_t before = diag.size();
    dir = substitute(dir, out.variables, where, diag);
    if (diag.size() != before) continue;
    std::filesystem::path folder(dir);
    if (folder.is_relative()) folder = request.path.parent_path() / folder;
    std::error_code ec;
    if (!std::filesystem::exists(folder, ec))
      diag.error(where, fmt::format("plugin_path '{}' does not exist{}", dir, folder.string() == dir ? "" : " ('" + folder.string() + "')"),
                 "give folders (or library files) that hold plugins; relative ones are taken from the pipeline file's folder");
    dir = folder.lexically_normal().string();
  }
  return out;
}

}  // namespace percept
