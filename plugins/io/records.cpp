#include "records.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace percept::io {

namespace {

std::string number(double v) { return fmt::format("{}", v); }

class RecordCollector final : public FieldWriter {
 public:
  std::vector<Record> records;

  void begin_record() override { records.emplace_back(); }
  void field(std::string_view name, double value) override {
    if (std::isfinite(value))
      add(name, number(value), number(value));
    else
      add(name, "", "null");
  }
  void field(std::string_view name, std::int64_t value) override { add(name, std::to_string(value), std::to_string(value)); }
  void field(std::string_view name, bool value) override { add(name, value ? "1" : "0", value ? "true" : "false"); }
  void field(std::string_view name, std::string_view value) override { add(name, csv_quote(value), json_quote(value)); }
  void field(std::string_view name, std::span<const double> values) override {
    for (std::size_t i = 0; i < values.size(); ++i) field(fmt::format("{}_{}", name, i), values[i]);
  }

 private:
  void add(std::string_view name, std::string text, std::string json) {
    if (records.empty()) records.emplace_back();
    records.back().push_back(Cell{std::string(name), std::move(text), std::move(json)});
  }
};

}  // namespace

std::vector<Record> records_of(const Packet& packet) {
  if (!packet.type().write_fields) throw std::runtime_error(fmt::format("message type {} has no text form", packet.type().name));
  RecordCollector c;
  packet.type().write_fields(packet.raw(), c);
  return std::move(c.records);
}

}  // namespace percept::io
