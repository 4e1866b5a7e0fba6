// CLEAR MOT and the ID measures against py-motmetrics' published values on the TUD sequences
// (../shared/data/clearmot/EXPECTED.md) and against hand-derived small cases.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "tracking/clear_mot.hpp"

namespace percept::tracking {
namespace {

const std::filesystem::path kClearMotData = std::filesystem::path(PERCEPT_SOURCE_DIR "/../shared/data") / "clearmot";
constexpr double kAtol = 1e-3;  // the peer's own tolerance

// One row of EXPECTED.md.
struct PeerRow {
  double recall, precision;
  std::int64_t gt_ids, mt, pt, ml, fp, fn, idsw, frag;
  double mota, motp, idf1, idp, idr;
};
const PeerRow kCampus{0.582173, 0.941441, 8, 1, 6, 1, 13, 150, 7, 7, 0.526462, 0.277201, 0.557659, 0.729730, 0.451253};
const PeerRow kStadtmitte{0.608997, 0.939920, 10, 5, 4, 1, 45, 452, 7, 6, 0.564014, 0.345904, 0.644619, 0.819760, 0.531142};
const PeerRow kOverall{0.602640, 0.940268, 18, 6, 10, 2, 58, 602, 14, 13, 0.555116, 0.330177, 0.624296, 0.799176, 0.512211};

void expect_peer_values(const ClearMotCounts& c, const PeerRow& want) {
  EXPECT_NEAR(c.recall(), want.recall, kAtol);
  EXPECT_NEAR(c.precision(), want.precision, kAtol);
  EXPECT_EQ(c.unique_objects, want.gt_ids);
  EXPECT_EQ(c.mostly_tracked, want.mt);
  EXPECT_EQ(c.partially_tracked, want.pt);
  EXPECT_EQ(c.mostly_lost, want.ml);
  EXPECT_EQ(c.false_positives, want.fp);
  EXPECT_EQ(c.misses, want.fn);
  EXPECT_EQ(c.switches, want.idsw);
  EXPECT_EQ(c.fragmentations, want.frag);
  EXPECT_NEAR(c.mota(), want.mota, kAtol);
  EXPECT_NEAR(c.motp(), want.motp, kAtol);
  EXPECT_NEAR(c.idf1(), want.idf1, kAtol);
  EXPECT_NEAR(c.idp(), want.idp, kAtol);
  EXPECT_NEAR(c.idr(), want.idr, kAtol);
}

class ClearMotTud : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kClearMotData / "TUD-Campus" / "gt.txt"))
      GTEST_SKIP() << "py-motmetrics' TUD files are not at " << kClearMotData << " (shared data, see ../shared/data/README.md)";
  }
  static ClearMotCounts score(const std::string& sequence) {
    const auto dir = kClearMotData / sequence;
    return score_sequence(group_by_frame(read_mot_file((dir / "gt.txt").string())),
                          group_by_frame(read_mot_file((dir / "test.txt").string())), iou_rule(0.5));
  }
};

TEST_F(ClearMotTud, CampusReproducesPyMotmetrics) {
  const ClearMotCounts c = score("TUD-Campus");
  EXPECT_EQ(c.objects, 359);
  EXPECT_EQ(c.predictions, 222);
  EXPECT_EQ(c.detections, 209);
  expect_peer_values(c, kCampus);
}

TEST_F(ClearMotTud, StadtmitteReproducesPyMotmetrics) {
  const ClearMotCounts c = score("TUD-Stadtmitte");
  EXPECT_EQ(c.objects, 1156);
  EXPECT_EQ(c.predictions, 749);
  EXPECT_EQ(c.detections, 704);
  expect_peer_values(c, kStadtmitte);
}

TEST_F(ClearMotTud, OverallRowPoolsTheCountsNotTheRatios) {
  ClearMotCounts c = score("TUD-Campus");
  c += score("TUD-Stadtmitte");
  EXPECT_EQ(c.objects, 1515);
  expect_peer_values(c, kOverall);
}

// Bernardin & Stiefelhagen (2008), fig. 3: 4 objects missed in 4 frames, then 1 object matched in 4
// frames. MOTA comes from the totals, 1 - 16/20 = 0.2, not from the mean of per-frame values (0.5).
TEST(ClearMot, MotaComesFromSequenceTotalsNotPerFrameMeans) {
  ClearMotAccumulator acc(iou_rule(0.5));
  int frame = 1;
  for (int i = 0; i < 4; ++i) acc.update(frame++, {1, 2, 3, 4}, {}, CostMatrix(4, 0));
  for (int i = 0; i < 4; ++i) acc.update(frame++, {4}, {4}, CostMatrix(1, 1, 0.0));
  const ClearMotCounts c = acc.counts();
  EXPECT_EQ(c.misses, 16);
  EXPECT_NEAR(c.mota(), 0.2, 1e-12);
}

TEST(ClearMot, NothingToScoreIsUndefinedNotPerfect) {
  ClearMotAccumulator acc(iou_rule(0.5));
  acc.update(1, std::vector<Labeled>{}, {});
  const ClearMotCounts c = acc.counts();
  EXPECT_EQ(c.frames, 0);
  EXPECT_TRUE(std::isnan(c.mota()));
  EXPECT_TRUE(std::isnan(c.motp()));
  EXPECT_TRUE(std::isnan(c.recall()));
  EXPECT_TRUE(std::isnan(c.precision()));
  EXPECT_TRUE(std::isnan(c.idf1()));
}

// Distances given directly; the expected values follow from the recipe by hand:
//   frame 0: two hypotheses, no objects            -> 2 false positives
//   frame 1: two objects, no hypotheses            -> 2 misses
//   frame 2: [[1, .5], [.3, 1]]: cheapest is o1-h2 + o2-h1 = 0.8, no history yet -> 2 matches
//   frame 3: [[.2, -], [-, .1]]: last pairs forbidden; o1-h1, o2-h2 differ from the last -> 2 switches
//   frame 4: [[5, 1], [1, 5]]: last pairs still allowed, kept although 1 + 1 < 5 + 5
// MOTA = 1 - (2 + 2 + 2)/8, MOTP = (0.8 + 0.3 + 10)/6.
TEST(ClearMot, KeepsLastFramePairsWhileAllowedAndCountsSwitchesOtherwise) {
  const double no = kForbidden;
  auto matrix = [](std::initializer_list<std::initializer_list<double>> rows) {
    CostMatrix m(static_cast<int>(rows.size()), static_cast<int>(rows.begin()->size()));
    int r = 0;
    for (const auto& row : rows) {
      int c = 0;
      for (double v : row) m(r, c++) = v;
      ++r;
    }
    return m;
  };
  ClearMotAccumulator acc(iou_rule(0.5));
  acc.update(0, {}, {1, 2}, CostMatrix(0, 2));
  acc.update(1, {1, 2}, {}, CostMatrix(2, 0));
  acc.update(2, {1, 2}, {1, 2}, matrix({{1, 0.5}, {0.3, 1}}));
  acc.update(3, {1, 2}, {1, 2}, matrix({{0.2, no}, {no, 0.1}}));
  acc.update(4, {1, 2}, {1, 2}, matrix({{5, 1}, {1, 5}}));
  const ClearMotCounts c = acc.counts();
  EXPECT_EQ(c.false_positives, 2);
  EXPECT_EQ(c.misses, 2);
  EXPECT_EQ(c.switches, 2);
  EXPECT_EQ(c.detections, 6);
  EXPECT_NEAR(c.mota(), 1.0 - 6.0 / 8.0, 1e-12);
  EXPECT_NEAR(c.motp(), 11.1 / 6.0, 1e-12);
}

// One object over five frames: tracked, tracked, missed, tracked, missed. One fragmentation (the
// final miss is not followed by tracking), tracked 3/5 = 60%: partially tracked. A second object
// tracked in 4 of 5 frames is mostly tracked (80% counts), a third never tracked is mostly lost.
TEST(ClearMot, FragmentationsAndTrackedSharesFollowTheObjectsHistories) {
  ClearMotAccumulator acc(iou_rule(0.5));
  const bool first[] = {true, true, false, true, false}, second[] = {true, true, true, false, true};
  for (int f = 0; f < 5; ++f) {
    CostMatrix d(3, 2);
    if (first[f]) d(0, 0) = 0.1;
    if (second[f]) d(1, 1) = 0.1;
    acc.update(f + 1, {1, 2, 3}, {10, 20}, d);
  }
  const ClearMotCounts c = acc.counts();
  EXPECT_EQ(c.unique_objects, 3);
  EXPECT_EQ(c.mostly_tracked, 1);
  EXPECT_EQ(c.partially_tracked, 1);
  EXPECT_EQ(c.mostly_lost, 1);
  EXPECT_EQ(c.fragmentations, 2) << "object 1 once, object 2 once (frame 4 to 5)";
  EXPECT_EQ(c.switches, 0);
}

// conventions.md "Metrics": scoring the target person only, a track on a distracter is a false
// positive, and the unseen target a miss: 1 object, 1 miss, 1 false positive -> MOTA = -1.
TEST(ClearMot, TargetIdScoresOneObjectAndCountsTracksOnOthersAsFalsePositives) {
  const Box target{100, 100, 50, 100}, distracter{300, 100, 50, 100};
  ClearMotAccumulator acc(iou_rule(0.5), 1);
  acc.update(1, {{1, target}, {2, distracter}}, {{7, distracter}});
  const ClearMotCounts c = acc.counts();
  EXPECT_EQ(c.objects, 1);
  EXPECT_EQ(c.unique_objects, 1);
  EXPECT_EQ(c.false_positives, 1);
  EXPECT_EQ(c.misses, 1);
  EXPECT_NEAR(c.mota(), -1.0, 1e-12);

  ClearMotAccumulator all(iou_rule(0.5));
  all.update(1, {{1, target}, {2, distracter}}, {{7, distracter}});
  EXPECT_EQ(all.counts().detections, 1);
}

// The floor points decide, not the boxes: the same box matches or not by where the two stand.
TEST(ClearMot, FloorDistanceRuleGatesTheDistanceBetweenFloorPoints) {
  const Box box{300, 240, 40, 80};
  const Labeled person{1, box, FloorPosition{2.0, 1.0}};
  ClearMotAccumulator acc(floor_distance_rule(0.3));
  acc.update(1, {person}, {{5, Box{0, 0, 5, 5}, FloorPosition{2.2, 1.2}}});  // 0.283 m
  acc.update(2, {person}, {{5, box, FloorPosition{2.0, 1.35}}});             // 0.35 m
  acc.update(3, {person}, {{5, box, FloorPosition{1.75, 1.0}}});             // 0.25 m
  const ClearMotCounts c = acc.counts();
  EXPECT_EQ(c.detections, 2);
  EXPECT_EQ(c.misses, 1);
  EXPECT_EQ(c.false_positives, 1);
  EXPECT_NEAR(c.motp(), (std::hypot(0.2, 0.2) + 0.25) / 2, 1e-12);
  EXPECT_EQ(acc.rule().unit, "m");
}

TEST(ClearMot, FloorDistanceRuleNamesTheSideWithoutAFloorPoint) {
  ClearMotAccumulator acc(floor_distance_rule(0.3));
  try {
    acc.update(1, {{1, Box{}, FloorPosition{1, 1}}}, {{5, Box{}}});
    FAIL() << "a track without a floor point was scored";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("track 5 has no floor point"), std::string::npos) << e.what();
  }
  EXPECT_THROW(acc.update(2, {{1, Box{}}}, {{5, Box{}, FloorPosition{1, 1}}}), std::invalid_argument);
}

TEST(ClearMot, IouRuleMatchesAtTheThresholdAndNotBelowIt) {
  const Box a{0, 0, 10, 10};
  EXPECT_DOUBLE_EQ(iou(a, Box{5, 0, 10, 10}), 50.0 / 150.0);
  EXPECT_DOUBLE_EQ(iou(a, Box{20, 20, 5, 5}), 0.0);
  const MatchRule rule = iou_rule(0.5);
  EXPECT_DOUBLE_EQ(rule.gated({1, a}, {2, Box{0, 0, 10, 20}}), 0.5) << "IoU exactly 0.5 matches";
  EXPECT_EQ(rule.gated({1, a}, {2, Box{0, 0, 10, 21}}), kForbidden);
}

TEST(ClearMot, RejectsFramesOutOfOrderAndRepeatedIds) {
  ClearMotAccumulator acc(iou_rule(0.5));
  acc.update(5, {{1, Box{}}}, {});
  EXPECT_THROW(acc.update(5, {{1, Box{}}}, {}), std::invalid_argument);
  EXPECT_THROW(acc.update(6, {{1, Box{}}, {1, Box{}}}, {}), std::invalid_argument);
  EXPECT_THROW(acc.update(7, {}, {{3, Box{}}, {3, Box{}}}), std::invalid_argument);
}

}  // namespace
}  // namespace percept::tracking
