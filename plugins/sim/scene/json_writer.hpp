// A small writer of indented JSON with keys in the order they are written (conditions.json,
// dataset indexes): the same values always give the same bytes. Numbers are written in their
// shortest round-trip form; non-finite ones as null.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "percept/text_quoting.hpp"

namespace percept::scene {

class JsonWriter {
 public:
  JsonWriter& begin_object(std::string_view key = {}) { return open(key, '{'); }
  JsonWriter& end_object() { return close('}'); }
  JsonWriter& begin_array(std::string_view key = {}) { return open(key, '['); }
  JsonWriter& end_array() { return close(']'); }

  JsonWriter& value(std::string_view key, std::string_view v) { return raw(key, quote(v)); }
  JsonWriter& value(std::string_view key, const char* v) { return raw(key, quote(v)); }
  JsonWriter& value(std::string_view key, double v) { return raw(key, number(v)); }
  JsonWriter& value(std::string_view key, int v) { return raw(key, std::to_string(v)); }
  JsonWriter& value(std::string_view key, std::int64_t v) { return raw(key, std::to_string(v)); }
  JsonWriter& value(std::string_view key, std::uint64_t v) { return raw(key, std::to_string(v)); }
  JsonWriter& value(std::string_view key, bool v) { return raw(key, v ? "true" : "false"); }
  JsonWriter& null(std::string_view key) { return raw(key, "null"); }
  JsonWriter& numbers(std::string_view key, const std::vector<double>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + number(v[i]);
    return raw(key, s + "]");
  }
  JsonWriter& strings(std::string_view key, const std::vector<std::string>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + quote(v[i]);
    return raw(key, s + "]");
  }

  std::string str() const { return text_ + "\n"; }

  static std::string number(double v) {
    if (!std::isfinite(v)) return "null";
    if (v == 0) return "0";
    return fmt::format("{}", v);
  }
  static std::string quote(std::string_view s) { return json_quote(s); }

 private:
  JsonWriter& open(std::string_view key, char bracket) {
    prefix(key);
    text_ += bracket;
    first_.push_back(true);
    return *this;
  }
  JsonWriter& close(char bracket) {
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty) text_ += "\n" + std::string(2 * first_.size(), ' ');
    text_ += bracket;
    return *this;
  }
  JsonWriter& raw(std::string_view key, const std::string& v) {
    prefix(key);
    text_ += v;
    return *this;
  }
  void prefix(std::string_view key) {
    if (!first_.empty()) {
      text_ += first_.back() ? "\n" : ",\n";
      first_.back() = false;
      text_ += std::string(2 * first_.size(), ' ');
    }
    if (!key.empty()) text_ += quote(key) + ": ";
  }

  std::string text_;
  std::vector<bool> first_;
};

}  // namespace percept::scene
