// The tracking half of `percept compare` (apps/percept/compare_tracks.hpp): one run's counts read
// from clear_mot.json, pooled MOTA from the pooled counts (not the mean of per-run MOTAs), and the
// seed's Table 1 columns.
#include <gtest/gtest.h>

#include <fstream>

#include "compare_tracks.hpp"
#include "pipeline_runner.hpp"

namespace percept::cli {
namespace {

using testing::fresh_temp_dir;

std::filesystem::path write_metrics(const std::filesystem::path& dir, const std::string& name, int objects, int misses, int fps,
                                    int switches, int matches, const std::string& motp) {
  const auto file = dir / name;
  std::ofstream(file) << "{\n  \"rule\": \"floor_distance\",\n  \"gate_m\": 0.3,\n  \"num_frames\": " << objects
                      << ",\n  \"num_objects\": " << objects << ",\n  \"num_detections\": " << matches << ",\n  \"num_misses\": " << misses
                      << ",\n  \"num_false_positives\": " << fps << ",\n  \"num_switches\": " << switches << ",\n  \"motp\": " << motp
                      << "\n}\n";
  return file;
}

TEST(CompareTracks, ReadsTheCountsAndPoolsMotaFromTheSums) {
  const auto dir = fresh_temp_dir("compare_tracks");
  const ClearMotTotals a = read_clear_mot_json(write_metrics(dir, "a.json", 100, 10, 5, 1, 90, "0.1"));
  const ClearMotTotals b = read_clear_mot_json(write_metrics(dir, "b.json", 300, 150, 150, 0, 150, "0.2"));
  EXPECT_EQ(a.objects, 100);
  EXPECT_EQ(a.errors(), 16);
  EXPECT_DOUBLE_EQ(a.mota(), 0.84);
  EXPECT_EQ(a.rule, "floor_distance");
  EXPECT_EQ(a.gate, "gate_m 0.3");
  ClearMotTotals all = a;
  all.add(b);
  // (16 + 300) errors over 400 boxes; the mean of the two MOTAs (0.84 and 0) would say 0.42.
  EXPECT_DOUBLE_EQ(all.mota(), 1.0 - 316.0 / 400.0);
  EXPECT_NEAR(all.motp(), (0.1 * 90 + 0.2 * 150) / 240, 1e-12);

  std::string csv;
  const std::string md = tracks_markdown({"sigma_pi", "motion_only"}, {"all"}, {{0, 1}}, {{a, b}, {b, a}}, 200, 1, csv);
  EXPECT_NE(md.find("| all | 2 | 400 | 160 | 155 | 1 | 21.0% | 0.163 |"), std::string::npos) << md;
  EXPECT_NE(csv.find("mota,sigma_pi,all,2,400,0.210000"), std::string::npos) << csv;
}

TEST(CompareTracks, AFileWithoutTheCountsIsNamed) {
  const auto dir = fresh_temp_dir("compare_tracks");
  std::ofstream(dir / "m.json") << "{\"num_frames\": 3}\n";
  try {
    read_clear_mot_json(dir / "m.json");
    FAIL() << "read a file without counts";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("m.json: no integer 'num_objects'"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "bad.json") << "{\"num_frames\": \n";
  EXPECT_THROW(read_clear_mot_json(dir / "bad.json"), std::runtime_error);
}

}  // namespace
}  // namespace percept::cli
