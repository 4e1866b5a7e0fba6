// pointing_error against hand-worked rows: pointing = 90° + pan (straight ahead in the head frame is
// 90°, conventions.md), error = pointing − speaker wrapped to (−180°, 180°], one row per truth row once
// a pan is known. Its type is local to the plugin, so the rows are read through its text fields, as
// the CSV sink reads them.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "percept/harness.hpp"

namespace percept::actuators {
namespace {

struct Fields : FieldWriter {
  std::map<std::string, double, std::less<>> values;
  void begin_record() override {}
  void field(std::string_view name, double v) override { values[std::string(name)] = v; }
  void field(std::string_view name, std::int64_t v) override { values[std::string(name)] = static_cast<double>(v); }
  void field(std::string_view name, bool v) override { values[std::string(name)] = v ? 1 : 0; }
  void field(std::string_view, std::string_view) override {}
  void field(std::string_view, std::span<const double>) override {}
};

TruthRow speaker_at(double body_deg, bool speaking) {
  TruthRow row;
  row.speaker_azimuth_body_deg = body_deg;
  row.speaking = speaking;
  return row;
}

TEST(PointingError, PointsAtNinetyPlusPanAndWrapsTheError) {
  setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1);
  NodeHarness h("pointing_error");
  h.feed("truth", 0, speaker_at(100, true));  // before any pan: no row
  h.feed("pan", seconds_to_ns(0.5), HeadCommand{30, 0, 90});
  h.feed("truth", seconds_to_ns(1), speaker_at(100, true));     // 120 − 100 = 20
  h.feed("pan", seconds_to_ns(1.5), HeadCommand{-100, 0, 90});  // pointing −10°
  h.feed("truth", seconds_to_ns(2), speaker_at(170, false));    // −10 − 170 = −180 → 180
  h.feed("truth", seconds_to_ns(3), speaker_at(-170, false));   // −10 + 170 = 160
  h.run();
  const auto& rows = h.outputs("sample");
  ASSERT_EQ(rows.size(), 3u);
  const double expected[3][4] = {{30, 120, 20, 1}, {-100, -10, 180, 0}, {-100, -10, 160, 0}};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE(i);
    Fields f;
    rows[i].type().write_fields(rows[i].raw(), f);
    EXPECT_DOUBLE_EQ(f.values["pan_deg"], expected[i][0]);
    EXPECT_DOUBLE_EQ(f.values["pointing_body_deg"], expected[i][1]);
    EXPECT_DOUBLE_EQ(f.values["error_deg"], expected[i][2]);
    EXPECT_DOUBLE_EQ(f.values["speaking"], expected[i][3]);
  }
}

}  // namespace
}  // namespace percept::actuators
