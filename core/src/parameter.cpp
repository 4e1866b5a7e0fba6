#include "percept/parameter.hpp"

#include "percept/time.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace percept {

std::string_view to_string(ParamType type) {
  switch (type) {
    case ParamType::kBool:
      return "bool";
    case ParamType::kInt:
      return "int";
    case ParamType::kDouble:
      return "double";
    case ParamType::kString:
      return "string";
    case ParamType::kChoice:
      return "choice";
    case ParamType::kPath:
      return "path";
    case ParamType::kDoubleList:
      return "list of double";
    case ParamType::kIntList:
      return "list of int";
    case ParamType::kStringList:
      return "list of string";
  }
  return "?";
}

namespace {

std::string format_double(double v) { return fmt::format("{}", v); }

template <class T>
std::string join(const std::vector<T>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += ", ";
    if constexpr (std::is_same_v<T, std::string>)
      out += items[i];
    else
      out += fmt::format("{}", items[i]);
  }
  return out + "]";
}

std::optional<std::int64_t> parse_int(std::string_view text) {
  std::int64_t v = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

std::optional<double> parse_double(std::string_view text) {
  if (text.empty()) return std::nullopt;
  std::string s(text);
  if (s == ".inf" || s == "+.inf") return INFINITY;
  if (s == "-.inf") return -INFINITY;
  try {
    std::size_t used = 0;
    double v = std::stod(s, &used);
    if (used != s.size() || std::isnan(v)) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<bool> parse_bool(std::string_view text) {
  if (text == "true" || text == "True" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "False" || text == "no" || text == "off") return false;
  return std::nullopt;
}

bool is_list(ParamType t) { return t == ParamType::kDoubleList || t == ParamType::kIntList || t == ParamType::kStringList; }

}  // namespace

std::string format_value(const ParamValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>)
          return v ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::int64_t>)
          return std::to_string(v);
        else if constexpr (std::is_same_v<T, double>)
          return format_double(v);
        else if constexpr (std::is_same_v<T, std::string>)
          return v;
        else
          return join(v);
      },
      value);
}

std::string ParamSpec::expectation() const {
  std::string what;
  switch (type) {
    case ParamType::kBool:
      return "true or false";
    case ParamType::kChoice: {
      what = "one of: ";
      for (std::size_t i = 0; i < choices.size(); ++i) what += (i ? ", " : "") + choices[i];
      return what;
    }
    case ParamType::kString:
      return "a string";
    case ParamType::kPath:
      if (!endings.empty()) return fmt::format("a path ending in {}", fmt::join(endings, " or "));
      return must_exist ? (may_be_folder ? "an existing file or folder" : "an existing file") : "a file or folder path";
    case ParamType::kStringList:
      return "a list of strings";
    case ParamType::kInt:
      what = "an integer";
      break;
    case ParamType::kDouble:
      what = "a number";
      break;
    case ParamType::kIntList:
      what = "a list of integers";
      break;
    case ParamType::kDoubleList:
      what = "a list of numbers";
      break;
  }
  if (min && max)
    what += fmt::format(" in {}{}, {}]", min_exclusive ? "(" : "[", *min, *max);
  else if (min)
    what += fmt::format(" {} {}", min_exclusive ? ">" : ">=", *min);
  else if (max)
    what += fmt::format(" <= {}", *max);
  if (!unit.empty()) what += " (" + unit + ")";
  return what;
}

std::variant<ParamValue, std::string> parse_param(const ParamSpec& spec, std::string_view text) {
  auto fail = [&]() -> std::variant<ParamValue, std::string> { return fmt::format("expected {}, got '{}'", spec.expectation(), text); };
  switch (spec.type) {
    case ParamType::kBool:
      if (auto b = parse_bool(text)) return ParamValue(*b);
      return fail();
    case ParamType::kInt:
      if (auto i = parse_int(text)) return ParamValue(*i);
      return fail();
    case ParamType::kDouble:
      if (auto d = parse_double(text)) return ParamValue(*d);
      return fail();
    case ParamType::kString:
    case ParamType::kPath:
    case ParamType::kChoice:
      return ParamValue(std::string(text));
    case ParamType::kDoubleList:
    case ParamType::kIntList:
    case ParamType::kStringList:
      return fmt::format("expected {} (a YAML sequence such as [1, 2]), got the scalar '{}'", spec.expectation(), text);
  }
  return fail();
}

std::variant<ParamValue, std::string> parse_param_list(const ParamSpec& spec, const std::vector<std::string>& items) {
  if (!is_list(spec.type)) return fmt::format("expected {}, got a sequence", spec.expectation());
  if (spec.type == ParamType::kStringList) return ParamValue(items);
  if (spec.type == ParamType::kIntList) {
    std::vector<std::int64_t> out;
    for (const auto& item : items) {
      auto v = parse_int(item);
      if (!v) return fmt::format("expected {}, got element '{}'", spec.expectation(), item);
      out.push_back(*v);
    }
    return ParamValue(out);
  }
  std::vector<double> out;
  for (const auto& item : items) {
    auto v = parse_double(item);
    if (!v) return fmt::format("expected {}, got element '{}'", spec.expectation(), item);
    out.push_back(*v);
  }
  return ParamValue(out);
}

std::optional<std::vector<std::string>> parse_flow_list(std::string_view text) {
  if (text.size() < 2 || text.front() != '[' || text.back() != ']') return std::nullopt;
  std::vector<std::string> items;
  std::string_view rest = text.substr(1, text.size() - 2);
  while (!rest.empty()) {
    auto comma = rest.find(',');
    std::string item(rest.substr(0, comma));
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) items.push_back(item);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return items;
}

std::optional<std::string> check_param(const ParamSpec& spec, const ParamValue& value) {
  auto in_range = [&](double v) {
    if (spec.min && (spec.min_exclusive ? v <= *spec.min : v < *spec.min)) return false;
    if (spec.max && v > *spec.max) return false;
    return true;
  };
  auto out_of_range = [&](const std::string& shown) {
    return fmt::format("value {} is out of range: expected {}", shown, spec.expectation());
  };
  // Infinity and NaN reach no node sensibly (a sine at .inf Hz is NaN samples); and a time in seconds
  // becomes int64 nanoseconds, which end near 292 years.
  auto unusable = [&](double v) -> std::optional<std::string> {
    if (!std::isfinite(v)) return fmt::format("value {} is not a finite number: expected {}", format_double(v), spec.expectation());
    if (spec.unit == "s" && std::abs(v) > kLargestSeconds)
      return fmt::format("value {} s is beyond the largest time Percept can represent ({:.3g} s, int64 nanoseconds)", format_double(v),
                         kLargestSeconds);
    // A positive time shorter than Percept's 1-ns tick would become 0 ns: a period of 0 divides by zero.
    if (spec.unit == "s" && spec.min == 0.0 && spec.min_exclusive && v > 0 && v < 1e-9)
      return fmt::format("value {} s is shorter than 1 ns, the resolution of Percept's time stamps: expected {}", format_double(v),
                         spec.expectation());
    if (spec.unit == "Hz" && v > 0 && 1.0 / v > kLargestSeconds)
      return fmt::format("value {} Hz is a period beyond the largest time Percept can represent ({:.3g} s, int64 nanoseconds)",
                         format_double(v), kLargestSeconds);
    return std::nullopt;
  };
  if (const auto* d = std::get_if<double>(&value))
    if (auto why = unusable(*d)) return why;
  if (const auto* list = std::get_if<std::vector<double>>(&value))
    for (double v : *list)
      if (auto why = unusable(v)) return why;
  // Nodes read integers as int (sizes, counts, rates): a wider value would wrap without a word.
  auto too_wide = [](std::int64_t v) {
    return v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max();
  };
  auto wide = [&](std::int64_t v) {
    return fmt::format("value {} does not fit a 32-bit integer (-2147483648 to 2147483647){}", v,
                       spec.min || spec.max ? ": expected " + spec.expectation() : "");
  };
  if (const auto* i = std::get_if<std::int64_t>(&value); i && too_wide(*i)) return wide(*i);
  if (const auto* list = std::get_if<std::vector<std::int64_t>>(&value))
    for (auto v : *list)
      if (too_wide(v)) return wide(v);
  if (const auto* d = std::get_if<double>(&value); d && !in_range(*d)) return out_of_range(format_double(*d));
  if (const auto* i = std::get_if<std::int64_t>(&value); i && !in_range(static_cast<double>(*i))) return out_of_range(std::to_string(*i));
  if (const auto* list = std::get_if<std::vector<double>>(&value))
    for (double v : *list)
      if (!in_range(v)) return out_of_range(format_double(v));
  if (const auto* list = std::get_if<std::vector<std::int64_t>>(&value))
    for (auto v : *list)
      if (!in_range(static_cast<double>(v))) return out_of_range(std::to_string(v));
  if (spec.type == ParamType::kPath && !spec.endings.empty()) {
    const auto& s = std::get<std::string>(value);
    const bool ends_well = std::any_of(spec.endings.begin(), spec.endings.end(), [&](const std::string& e) {
      return s.size() > e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
    });
    if (!s.empty() && !ends_well)
      return fmt::format("'{}' does not end in {}: expected {}", s, fmt::join(spec.endings, " or "), spec.expectation());
  }
  if (spec.type == ParamType::kChoice) {
    const auto& s = std::get<std::string>(value);
    if (std::find(spec.choices.begin(), spec.choices.end(), s) == spec.choices.end())
      return fmt::format("'{}' is not a valid choice: expected {}", s, spec.expectation());
  }
  return std::nullopt;
}

const ParamValue& Parameters::value(std::string_view name) const {
  auto it = values_.find(std::string(name));
  if (it == values_.end()) throw std::logic_error("no parameter '" + std::string(name) + "' was declared");
  return it->second;
}

template <class T>
T Parameters::get(std::string_view name) const {
  const ParamValue& v = value(name);
  if constexpr (std::is_same_v<T, double>) {
    if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  }
  if constexpr (std::is_same_v<T, int>) {
    return static_cast<int>(std::get<std::int64_t>(v));
  } else {
    if (const auto* p = std::get_if<T>(&v)) return *p;
    throw std::logic_error("parameter '" + std::string(name) + "' read with the wrong type");
  }
}

template bool Parameters::get<bool>(std::string_view) const;
template int Parameters::get<int>(std::string_view) const;
template std::int64_t Parameters::get<std::int64_t>(std::string_view) const;
template double Parameters::get<double>(std::string_view) const;
template std::string Parameters::get<std::string>(std::string_view) const;
template std::vector<double> Parameters::get<std::vector<double>>(std::string_view) const;
template std::vector<std::int64_t> Parameters::get<std::vector<std::int64_t>>(std::string_view) const;
template std::vector<std::string> Parameters::get<std::vector<std::string>>(std::string_view) const;

}  // namespace percept
