// Node parameters are data: a node declares each one (name, type, default, range or choices, unit,
// one line of doc) and the runtime parses and validates YAML against that declaration before the
// node is built. The same declaration prints `percept inspect` and generates docs/nodes.md.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

namespace percept {

enum class ParamType { kBool, kInt, kDouble, kString, kChoice, kPath, kDoubleList, kIntList, kStringList };
std::string_view to_string(ParamType type);

using ParamValue =
    std::variant<bool, std::int64_t, double, std::string, std::vector<double>, std::vector<std::int64_t>, std::vector<std::string>>;
std::string format_value(const ParamValue& value);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kDouble;
  std::string doc;
  std::optional<ParamValue> default_value;  // absent: the parameter is required
  std::optional<double> min, max;           // for numbers and every element of number lists
  bool min_exclusive = false;
  std::vector<std::string> choices;  // for kChoice
  std::string unit;
  bool must_exist = false;           // a kPath the node reads: `percept run` checks it exists before anything runs
  bool may_be_folder = false;        // ... and may be a folder (else a folder is refused as well)
  std::vector<std::string> endings;  // a kPath must end in one of these (".mp4"), when any are given
  // A source (ParamSpec::source) may name a file or something else the node opens: a camera index,
  // a GStreamer pipeline. This tells which values are files, the ones `percept run` checks.
  bool (*names_a_file)(const std::string& value) = nullptr;

  static ParamSpec boolean(std::string name, std::string doc) { return make(std::move(name), ParamType::kBool, std::move(doc)); }
  static ParamSpec integer(std::string name, std::string doc) { return make(std::move(name), ParamType::kInt, std::move(doc)); }
  static ParamSpec real(std::string name, std::string doc) { return make(std::move(name), ParamType::kDouble, std::move(doc)); }
  static ParamSpec text(std::string name, std::string doc) { return make(std::move(name), ParamType::kString, std::move(doc)); }
  static ParamSpec path(std::string name, std::string doc) { return make(std::move(name), ParamType::kPath, std::move(doc)); }
  // A file the node reads (empty, when that is the default, means none): `percept run` refuses a
  // value that is missing or a folder before anything runs.
  static ParamSpec existing_file(std::string name, std::string doc) {
    ParamSpec s = make(std::move(name), ParamType::kPath, std::move(doc));
    s.must_exist = true;
    return s;
  }
  // A file or a folder the node reads (a recording folder, or one file of it).
  static ParamSpec existing_path(std::string name, std::string doc) {
    ParamSpec s = existing_file(std::move(name), std::move(doc));
    s.may_be_folder = true;
    return s;
  }
  // What a source node reads: a file (checked like an existing_file) or, where `names_a_file` says
  // the value is not one, a device or pipeline the node opens itself.
  static ParamSpec source(std::string name, std::string doc, bool (*names_a_file)(const std::string&)) {
    ParamSpec s = make(std::move(name), ParamType::kString, std::move(doc));
    s.must_exist = true;
    s.names_a_file = names_a_file;
    return s;
  }
  static ParamSpec real_list(std::string name, std::string doc) { return make(std::move(name), ParamType::kDoubleList, std::move(doc)); }
  static ParamSpec integer_list(std::string name, std::string doc) { return make(std::move(name), ParamType::kIntList, std::move(doc)); }
  static ParamSpec text_list(std::string name, std::string doc) { return make(std::move(name), ParamType::kStringList, std::move(doc)); }
  static ParamSpec choice(std::string name, std::vector<std::string> options, std::string doc) {
    ParamSpec s = make(std::move(name), ParamType::kChoice, std::move(doc));
    s.choices = std::move(options);
    return s;
  }

  // Stored with the parameter's own type: an int default of a double parameter becomes a double.
  template <class T>
  ParamSpec& defaults_to(T v) {
    if constexpr (std::is_same_v<T, bool>)
      default_value = v;
    else if constexpr (std::is_integral_v<T> || std::is_floating_point_v<T>)
      default_value = type == ParamType::kInt ? ParamValue(static_cast<std::int64_t>(v)) : ParamValue(static_cast<double>(v));
    else if constexpr (std::is_convertible_v<T, std::string>)
      default_value = std::string(v);
    else
      default_value.emplace(std::move(v));
    return *this;
  }
  ParamSpec& range(double lo, double hi) {
    min = lo;
    max = hi;
    return *this;
  }
  ParamSpec& at_least(double lo) {
    min = lo;
    return *this;
  }
  ParamSpec& greater_than(double lo) {
    min = lo;
    min_exclusive = true;
    return *this;
  }
  // For a path whose format its ending chooses: any other is refused before the run.
  ParamSpec& ending_in(std::vector<std::string> allowed) {
    endings = std::move(allowed);
    return *this;
  }
  ParamSpec& in_unit(std::string u) {
    unit = std::move(u);
    return *this;
  }

  bool required() const { return !default_value.has_value(); }
  // "number in [0.01, 1]", "one of: hann, hamming", ...: what a valid value looks like.
  std::string expectation() const;

 private:
  static ParamSpec make(std::string name, ParamType type, std::string doc) {
    ParamSpec s;
    s.name = std::move(name);
    s.type = type;
    s.doc = std::move(doc);
    return s;
  }
};

// Parses one scalar text (a YAML scalar after ${var} substitution) as `spec` says; on failure
// returns the reason, phrased as what was expected.
std::variant<ParamValue, std::string> parse_param(const ParamSpec& spec, std::string_view text);
std::variant<ParamValue, std::string> parse_param_list(const ParamSpec& spec, const std::vector<std::string>& items);
// "[1, 2.5, x]" -> {"1", "2.5", "x"}: the YAML flow-list form of a value given on the command line
// or to the test harness; nullopt when `text` is not bracketed.
std::optional<std::vector<std::string>> parse_flow_list(std::string_view text);
// Checks range and choices; returns the reason on failure.
std::optional<std::string> check_param(const ParamSpec& spec, const ParamValue& value);

// The validated parameters of one node: every declared name has a value.
class Parameters {
 public:
  void set(std::string name, ParamValue value) { values_[std::move(name)] = std::move(value); }
  bool has(std::string_view name) const { return values_.find(std::string(name)) != values_.end(); }
  const ParamValue& value(std::string_view name) const;
  const std::map<std::string, ParamValue>& all() const { return values_; }

  // T is bool, std::int64_t, int, double (an int parameter reads as double too), std::string,
  // or a vector of double, std::int64_t or std::string.
  template <class T>
  T get(std::string_view name) const;

 private:
  std::map<std::string, ParamValue> values_;
};

}  // namespace percept
