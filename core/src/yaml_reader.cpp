#include "percept/runtime/yaml_reader.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <utility>

namespace percept {

namespace {

// The first tab in the indentation of a line with content, up to `last_line` (0-based; -1: any
// line), as a 1-based line and column. Blank and comment lines may hold tabs.
std::optional<std::pair<int, int>> indentation_tab(const std::string& file, int last_line) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  for (int n = 0; std::getline(in, line) && (last_line < 0 || n <= last_line); ++n) {
    const std::size_t content = line.find_first_not_of(" \t\r");
    if (content == std::string::npos || line[content] == '#') continue;
    if (const std::size_t tab = line.find('\t'); tab < content) return std::pair{n + 1, static_cast<int>(tab) + 1};
  }
  return std::nullopt;
}

// Whether `line` ends in a block scalar's header (`key: |`, `- >-`, `|2  # comment`).
bool opens_block_scalar(const std::string& line) {
  std::string text = line.substr(0, line.find(" #"));
  text.erase(text.find_last_not_of(" \t\r") + 1);
  const std::size_t start = text.find_last_of(' ') + 1;  // npos + 1 == 0: the whole line
  const std::string token = text.substr(start);
  if (token.empty() || (token[0] != '|' && token[0] != '>') || token.find_first_not_of("+-123456789", 1) != std::string::npos) return false;
  return start == 0 || (start >= 2 && (text[start - 2] == ':' || text[start - 2] == '-'));
}

// In a flow collection (`{ … }`, `[ … ]`) `{` and `}` are indicators, so an unquoted `${name}` there
// ends the value early and yaml-cpp reports a collection never closed. That `${` (1-based line and
// column) when the flow it stands in is still open at `last_line` (0-based). A light scan of YAML's
// rules: a quote or a bracket means something only where a value starts (a plain scalar may hold
// `don't` or `data[1]`), quoted scalars and flows may span lines ('' and \" inside quotes are
// escapes), `#` starts a comment only after a space, and block scalars (`|`, `>`) are skipped.
std::optional<std::pair<int, int>> unquoted_variable_in_flow(const std::string& file, int last_line) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  std::optional<std::pair<int, int>> found;
  int depth = 0;                     // open flow collections
  char quote = 0;                    // the quote of a scalar still open
  std::optional<std::size_t> block;  // the indentation of the line a block scalar belongs to
  for (int n = 0; std::getline(in, line) && n <= last_line; ++n) {
    const std::size_t indent = std::min(line.find_first_not_of(' '), line.size());
    if (block && (indent == line.size() || indent > *block)) continue;  // inside the block scalar
    block.reset();
    bool value_start = true;  // only spaces since the line began or since an indicator
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quote == '\'') {
        if (c == '\'' && i + 1 < line.size() && line[i + 1] == '\'')
          ++i;
        else if (c == '\'')
          quote = 0;
        continue;
      }
      if (quote == '"') {
        if (c == '\\')
          ++i;
        else if (c == '"')
          quote = 0;
        continue;
      }
      if (c == ' ' || c == '\t') continue;
      if (c == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) break;
      if (value_start && (c == '"' || c == '\'')) {
        quote = c;
      } else if ((value_start || depth > 0) && (c == '{' || c == '[')) {
        ++depth;
      } else if (depth > 0 && (c == '}' || c == ']')) {
        if (--depth == 0) found.reset();  // that flow closed, so its variables were read right
      } else if (depth > 0 && c == '$' && i + 1 < line.size() && line[i + 1] == '{') {
        found = std::pair{n + 1, static_cast<int>(i) + 1};
        break;  // the rest of the line is what yaml-cpp misread
      }
      value_start = c == ':' || c == '-' || c == ',' || c == '{' || c == '[';
    }
    if (quote == 0 && depth == 0 && opens_block_scalar(line)) block = indent;
  }
  return depth > 0 ? found : std::nullopt;
}

}  // namespace

std::optional<YAML::Node> YamlReader::load(const std::string& what) const {
  std::error_code ec;
  if (std::filesystem::is_directory(file_, ec)) {
    diag_.error(SourceLocation{file_, 0, 0, ""}, fmt::format("this is a folder, not a {}", what), "give the path of a YAML file");
    return std::nullopt;
  }
  try {
    return YAML::LoadFile(file_);
  } catch (const YAML::BadFile&) {
    diag_.error(SourceLocation{file_, 0, 0, ""}, fmt::format("cannot open the {}", what),
                "check the path (run from the project root, or give an absolute path)");
  } catch (const YAML::ParserException& e) {
    // yaml-cpp reports a tab in the indentation as a structural error further on ("end of map not
    // found"); the tab itself is what to fix, so it is named where it is.
    if (auto tab = indentation_tab(file_, e.mark.is_null() ? -1 : e.mark.line))
      diag_.error(SourceLocation{file_, tab->first, tab->second, ""},
                  fmt::format("YAML syntax error: a tab in the indentation ({})", e.msg),
                  "indent with spaces: YAML does not allow tabs there");
    else if (auto variable = e.msg.find("flow") != std::string::npos && !e.mark.is_null() ? unquoted_variable_in_flow(file_, e.mark.line)
                                                                                          : std::nullopt)
      diag_.error(SourceLocation{file_, variable->first, variable->second, ""},
                  fmt::format("YAML syntax error: an unquoted ${{…}} inside {{ }} or [ ] ({})", e.msg),
                  "quote the value, as in {path: \"${input}/audio.wav\"}: there a bare { or } is YAML syntax");
    else
      diag_.error(at(e.mark, ""), fmt::format("YAML syntax error: {}", e.msg), "fix the YAML syntax at this position");
  } catch (const std::exception& e) {  // a device or special file that cannot be read as text
    diag_.error(SourceLocation{file_, 0, 0, ""}, fmt::format("cannot read the {}: {}", what, e.what()), "give the path of a YAML file");
  }
  return std::nullopt;
}

SourceLocation YamlReader::at(const YAML::Mark& mark, const std::string& path) const {
  if (mark.is_null()) return SourceLocation{file_, 0, 0, path};
  return SourceLocation{file_, mark.line + 1, mark.column + 1, path};
}

bool YamlReader::check_map(const YAML::Node& node, const std::string& path, const std::set<std::string>& allowed,
                           const std::string& what) const {
  if (!node.IsMap()) {
    diag_.error(at(node, path), fmt::format("{} must be a map", what),
                fmt::format("write {} as `key: value` lines", path.empty() ? "it" : path));
    return false;
  }
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    // A copy: the iterator's proxy dies at the end of this expression (an ASan finding).
    const YAML::Node key = it->first;
    const std::string& name = key.Scalar();
    const std::string key_path = join(path, name);
    if (!seen.insert(name).second)
      diag_.error(at(key, key_path), fmt::format("duplicate key '{}' in {}", name, what),
                  "remove one of them (YAML would silently keep only the first)");
    if (!allowed.empty() && !allowed.count(name)) {
      std::vector<std::string> names(allowed.begin(), allowed.end());
      std::string hint = did_you_mean(name, names);
      diag_.error(at(key, key_path), fmt::format("unknown key '{}' in {}{}", name, what, hint.empty() ? "" : "; " + hint),
                  fmt::format("allowed keys are {}", fmt::join(names, ", ")));
    }
  }
  return true;
}

std::vector<std::pair<YAML::Node, YAML::Node>> YamlReader::entries(const YAML::Node& map) {
  std::vector<std::pair<YAML::Node, YAML::Node>> out;
  if (!map.IsMap()) return out;
  std::set<std::string> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node key = it->first;
    const YAML::Node value = it->second;
    if (seen.insert(key.Scalar()).second) out.emplace_back(key, value);
  }
  return out;
}

std::optional<std::string> YamlReader::scalar(const YAML::Node& node, const std::string& path, const std::string& what) const {
  if (!node.IsScalar()) {
    diag_.error(at(node, path), fmt::format("{} must be a single value", what));
    return std::nullopt;
  }
  return node.Scalar();
}

std::optional<double> YamlReader::real(const YAML::Node& node, const std::string& path, const std::string& what) const {
  if (!node.IsScalar()) {
    diag_.error(at(node, path), fmt::format("{} must be a number", what));
    return std::nullopt;
  }
  try {
    const double v = node.as<double>();
    if (std::isfinite(v)) return v;
  } catch (const YAML::Exception&) {
  }
  diag_.error(at(node, path), fmt::format("{} must be a finite number, got '{}'", what, node.Scalar()));
  return std::nullopt;
}

std::optional<std::int64_t> YamlReader::integer(const YAML::Node& node, const std::string& path, const std::string& what) const {
  if (node.IsScalar()) {
    try {
      return node.as<std::int64_t>();
    } catch (const YAML::Exception&) {
    }
  }
  diag_.error(at(node, path), fmt::format("{} must be a whole number, got '{}'", what, node.IsScalar() ? node.Scalar() : "a collection"));
  return std::nullopt;
}

std::optional<bool> YamlReader::boolean(const YAML::Node& node, const std::string& path, const std::string& what) const {
  if (node.IsScalar()) {
    const std::string& s = node.Scalar();
    if (s == "true") return true;
    if (s == "false") return false;
  }
  diag_.error(at(node, path), fmt::format("{} must be true or false, got '{}'", what, node.IsScalar() ? node.Scalar() : "a collection"));
  return std::nullopt;
}

std::optional<std::vector<double>> YamlReader::reals(const YAML::Node& node, const std::string& path, const std::string& what,
                                                     std::size_t count) const {
  const std::string shape = count > 0 ? fmt::format("a list of {} numbers", count) : "a list of numbers";
  if (!node.IsSequence()) {
    diag_.error(at(node, path), fmt::format("{} must be {}", what, shape), count == 3 ? "write it as [x, y, z] in metres" : "");
    return std::nullopt;
  }
  if (count > 0 && node.size() != count) {
    diag_.error(at(node, path), fmt::format("{} must be {}, got {}", what, shape, node.size()));
    return std::nullopt;
  }
  std::vector<double> out;
  bool ok = true;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node item = node[i];
    auto v = real(item, join(path, i), fmt::format("element {} of {}", i, what));
    ok = ok && v.has_value();
    out.push_back(v.value_or(0.0));
  }
  if (!ok) return std::nullopt;
  return out;
}

}  // namespace percept
