// pipelines/speaker_following.yaml closed loop over the scripted scenes (config/scenes/following_*),
// asserted against the simulator's truth (the recording's truth.csv body-frame azimuth, which the
// head's turning does not change, against the head's measured pan.csv): after the speaker's first words at a new position the head points
// within ±10° of them within 3 s, overshoots by less than 10° and, while the speaker stands still, does not oscillate; a silent walker does
// not pull the head away from a talking speaker. Then SIGINT during a following run: the last command holds the last measured pan and every
// output is complete.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <thread>

#include "sim/scene_test_support.hpp"

namespace percept::scene {
namespace {

namespace fs = std::filesystem;
using test_support::read_csv_columns;
using test_support::SceneTest;
using test_support::show;

const fs::path kRoot = PERCEPT_SOURCE_DIR;

struct Pointing {
  std::vector<double> t, pan, pointing, speaker, error, speaking;
};

double cell(const std::string& s) { return s.empty() ? NAN : std::stod(s); }

Pointing read_pointing(const fs::path& file) {
  auto cols = read_csv_columns(file);
  Pointing p;
  for (std::size_t i = 0; i < cols["t"].size(); ++i) {
    p.t.push_back(cell(cols["t"][i]));
    p.pan.push_back(cell(cols["pan_deg"][i]));
    p.pointing.push_back(cell(cols["pointing_body_deg"][i]));
    p.speaker.push_back(cell(cols["speaker_azimuth_body_deg"][i]));
    p.error.push_back(cell(cols["error_deg"][i]));
    p.speaking.push_back(cell(cols["speaking"][i]));
  }
  return p;
}

// What one target means: the speaker's first words at a new position at `words` s, standing there
// until `until` s.
struct Target {
  double words, until;
};

struct TargetResult {
  double settle_s = INFINITY;     // from the first words until |error| ≤ 10° for good (within the window)
  double overshoot_deg = 0;       // beyond the speaker in the direction of the turn
  double peak_to_peak_deg = 0;    // of the pan, from words + 3 s to `until`
  double worst_after_3s_deg = 0;  // largest |error| from words + 3 s to `until`
  // The rows from words + 3 s to `until`: the checks above mean nothing unless they span that window.
  std::size_t rows_after_3s = 0;
  double first_after_3s = NAN, last_after_3s = NAN;
};

TargetResult evaluate(const Pointing& p, const Target& target) {
  TargetResult r;
  double start_error = NAN, lo = INFINITY, hi = -INFINITY;
  double last_bad = target.words;
  for (std::size_t i = 0; i < p.t.size(); ++i) {
    if (p.t[i] < target.words || p.t[i] >= target.until) continue;
    if (std::isnan(start_error)) start_error = p.error[i];
    if (std::fabs(p.error[i]) > 10.0) last_bad = p.t[i];
    // The turn reduces |error| from start_error; going past zero by x degrees is an overshoot of x.
    if (start_error != 0) r.overshoot_deg = std::max(r.overshoot_deg, -p.error[i] * (start_error > 0 ? 1.0 : -1.0));
    if (p.t[i] >= target.words + 3.0) {
      r.worst_after_3s_deg = std::max(r.worst_after_3s_deg, std::fabs(p.error[i]));
      lo = std::min(lo, p.pan[i]);
      hi = std::max(hi, p.pan[i]);
      if (r.rows_after_3s++ == 0) r.first_after_3s = p.t[i];
      r.last_after_3s = p.t[i];
    }
  }
  r.settle_s = last_bad - target.words;
  r.peak_to_peak_deg = hi - lo;
  return r;
}

class SpeakerFollowing : public SceneTest {
 protected:
  // The scripted scenes speak CMU ARCTIC utterances from the shared data folder.
  void SetUp() override {
    SceneTest::SetUp();
    const fs::path speech = kRoot.parent_path() / "shared" / "data" / "audio" / "speech";
    if (!fs::exists(speech)) GTEST_SKIP() << "shared data not found: " << speech.string() << " (the following scenes speak its recordings)";
  }
  // Simulates the scene (for its truth and camera file) and runs the following pipeline on it.
  Pointing follow(const std::string& name, double duration) {
    const fs::path scene = kRoot / "config" / "scenes" / (name + ".yaml");
    const fs::path rec = dir_ / "rec", out = dir_ / "out";
    auto r = percept(fmt::format("simulate '{}' --out '{}'", scene.string(), rec.string()));
    EXPECT_EQ(r.code, 0) << show(r);
    r = percept(fmt::format("run '{}' --set scene='{}' --set input='{}' --set duration={} --out '{}' --quiet",
                            (kRoot / "pipelines" / "speaker_following.yaml").string(), scene.string(), rec.string(), duration,
                            out.string()));
    EXPECT_EQ(r.code, 0) << show(r);
    return scored_against_truth(read_pointing(out / "pointing.csv"), out / "pan.csv", rec / "truth.csv");
  }

  // The pointing error recomputed from the simulator's truth.csv and the head's own pan.csv (the
  // latest pan at or before each row: conventions.md, pointing = 90° + pan in the body frame), so the
  // assertions do not rest on pointing_error; its column must agree.
  static Pointing scored_against_truth(Pointing p, const fs::path& pan_csv, const fs::path& truth_csv) {
    auto pan = read_csv_columns(pan_csv), truth = read_csv_columns(truth_csv);
    std::vector<std::pair<double, double>> pans, speaker;
    for (std::size_t i = 0; i < pan["t"].size(); ++i) pans.emplace_back(std::stod(pan["t"][i]), std::stod(pan["pan_deg"][i]));
    for (std::size_t i = 0; i < truth["t"].size(); ++i)
      speaker.emplace_back(std::stod(truth["t"][i]), cell(truth["speaker_azimuth_body_deg"][i]));
    const auto at_or_before = [](const std::vector<std::pair<double, double>>& series, double t) {
      const auto after = std::upper_bound(series.begin(), series.end(), t + 1e-6, [](double x, const auto& e) { return x < e.first; });
      return after == series.begin() ? NAN : std::prev(after)->second;
    };
    int checked = 0;
    for (std::size_t i = 0; i < p.t.size(); ++i) {
      const double truth_az = at_or_before(speaker, p.t[i]), head_pan = at_or_before(pans, p.t[i]);
      double error = std::fmod(90.0 + head_pan - truth_az, 360.0);
      if (error <= -180.0) error += 360.0;
      if (error > 180.0) error -= 360.0;
      if (!std::isnan(error)) {
        EXPECT_NEAR(p.error[i], error, 1e-3) << "pointing_error at t = " << p.t[i];
        ++checked;
      }
      p.speaker[i] = truth_az, p.pan[i] = head_pan, p.error[i] = error;
    }
    EXPECT_GT(checked, 0) << "no pointing row could be scored against truth.csv";
    return p;
  }

  static void report(const std::string& what, const TargetResult& r) {
    std::printf("[following] %s: settles in %.2f s, overshoot %.1f°, pan peak-to-peak %.1f° and worst |error| %.1f° after 3 s\n",
                what.c_str(), r.settle_s, r.overshoot_deg, r.peak_to_peak_deg, r.worst_after_3s_deg);
  }

  static void expect_followed(const std::string& what, const Target& target, const TargetResult& r) {
    report(what, r);
    // A pointing.csv that stops early or has holes would pass every bound below vacuously.
    ASSERT_GT(r.rows_after_3s, 0u) << what << ": no pointing row from " << target.words + 3.0 << " s on";
    EXPECT_LE(r.first_after_3s, target.words + 3.2) << what;
    EXPECT_GE(r.last_after_3s, target.until - 0.2) << what << ": pointing.csv ends before the speaker moves on";
    EXPECT_TRUE(std::isfinite(r.peak_to_peak_deg)) << what;
    EXPECT_LE(r.settle_s, 3.0) << what << ": the head must point within ±10° within 3 s of the first words";
    EXPECT_LT(r.overshoot_deg, 10.0) << what;
    EXPECT_LE(r.worst_after_3s_deg, 10.0) << what << ": once there, it stays within ±10°";
  }
};

TEST_F(SpeakerFollowing, StepToANewPositionWithinThreeSecondsWithoutOvershoot) {
  const Pointing p = follow("following_step", 16.5);
  ASSERT_GT(p.t.size(), 400u);
  const Target first{1.5, 5.8}, second{7.5, 16.5};
  expect_followed("step, first position (60°)", first, evaluate(p, first));
  expect_followed("step, new position (115°)", second, evaluate(p, second));
}

TEST_F(SpeakerFollowing, StandingSpeakerIsReachedOnceAndTheHeadDoesNotOscillate) {
  const Pointing p = follow("following_still", 14.0);
  const Target still{1.5, 14.0};
  const TargetResult r = evaluate(p, still);
  expect_followed("still speaker (70°)", still, r);
  // No oscillation: after settling the head makes at most one small correction, never a swing
  // back and forth as large as the dead band on both sides.
  EXPECT_LT(r.peak_to_peak_deg, 5.0) << "the pan wanders while the speaker stands still";
}

TEST_F(SpeakerFollowing, SilentWalkerDoesNotPullTheHeadAwayFromTheTalkingSpeaker) {
  const Pointing p = follow("following_walker", 17.5);
  const Target talking{1.5, 17.5};
  const TargetResult r = evaluate(p, talking);
  expect_followed("speaker at 110° with a silent walker", talking, r);
  // While the speaker talks, every truth row once the head has arrived.
  double worst = 0;
  std::size_t scored = 0;
  for (std::size_t i = 0; i < p.t.size(); ++i)
    if (p.t[i] >= 4.5 && p.speaking[i] == 1.0) {
      worst = std::max(worst, std::fabs(p.error[i]));
      ++scored;
    }
  std::printf("[following] walker: worst |error| over %zu rows while the speaker talks after 4.5 s: %.1f°\n", scored, worst);
  ASSERT_GT(scored, 0u) << "no row has the speaker talking after 4.5 s";
  EXPECT_LE(worst, 10.0);
}

TEST_F(SpeakerFollowing, SigintHoldsTheCurrentPanAndLeavesCompleteOutputs) {
  const fs::path scene = kRoot / "config" / "scenes" / "following_step.yaml";
  const fs::path rec = dir_ / "rec", out = dir_ / "out";
  auto r = percept(fmt::format("simulate '{}' --out '{}'", scene.string(), rec.string()));
  ASSERT_EQ(r.code, 0) << show(r);
  const pid_t child = ::fork();
  if (child == 0) {
    ::unsetenv("PERCEPT_PLUGIN_PATH");
    const std::string log = (dir_ / "run.log").string();
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    const std::string pipeline = (kRoot / "pipelines" / "speaker_following.yaml").string();
    const std::string scene_arg = "scene=" + scene.string(), input_arg = "input=" + rec.string();
    // Paced at real time so that the interrupt lands in the middle of the run.
    ::execl(PERCEPT_CLI, PERCEPT_CLI, "run", pipeline.c_str(), "--set", scene_arg.c_str(), "--set", input_arg.c_str(), "--set",
            "duration=16.5", "--rate", "1", "--out", out.string().c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  // Interrupt once the head has been turning for a while, however loaded the machine: pan.csv is
  // stored at least once a second while the run goes on.
  const auto latest_pan_t = [&] {
    const std::string text = test_support::slurp(out / "pan.csv");
    const auto end = text.rfind('\n', text.empty() ? 0 : text.size() - 1);
    const auto start = end == std::string::npos ? std::string::npos : text.rfind('\n', end - 1);
    if (start == std::string::npos) return -1.0;
    const std::string row = text.substr(start + 1, end - start - 1);
    return std::isdigit(static_cast<unsigned char>(row.empty() ? ' ' : row[0])) != 0 ? std::stod(row) : -1.0;
  };
  for (int waited = 0; waited < 1200 && latest_pan_t() < 3.0; ++waited) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ::kill(child, SIGINT);
  int status = 0;
  ::waitpid(child, &status, 0);
  const std::string log = test_support::slurp(dir_ / "run.log");
  ASSERT_TRUE(WIFEXITED(status)) << log;
  EXPECT_EQ(WEXITSTATUS(status), 130) << log;  // a run on files stopped before its end
  EXPECT_THAT(log, ::testing::HasSubstr("(interrupted)"));

  // Every file is a complete table: each row has the header's number of cells and ends with a newline.
  for (const char* name : {"estimates.csv", "pan.csv", "commands.csv", "decisions.csv", "pointing.csv"}) {
    const std::string text = test_support::slurp(out / name);
    ASSERT_FALSE(text.empty()) << name;
    EXPECT_EQ(text.back(), '\n') << name;
    std::istringstream in(text);
    std::string header, line;
    std::getline(in, header);
    const auto cells = [](const std::string& s) {  // commas outside quoted cells
      int n = 1;
      bool quoted = false;
      for (char ch : s) {
        if (ch == '"') quoted = !quoted;
        if (ch == ',' && !quoted) ++n;
      }
      return n;
    };
    while (std::getline(in, line)) ASSERT_EQ(cells(line), cells(header)) << name << ": " << line;
  }
  // The run was cut short, not finished.
  auto pan = read_csv_columns(out / "pan.csv");
  ASSERT_FALSE(pan["t"].empty());
  const double last_t = std::stod(pan["t"].back());
  EXPECT_GT(last_t, 3.0) << "the interrupt was sent before the head had turned";
  EXPECT_LT(last_t, 16.0) << "the interrupt came after the run ended";
  // The final command holds the last measured pan.
  auto commands = read_csv_columns(out / "commands.csv");
  ASSERT_FALSE(commands["pan_deg"].empty());
  EXPECT_DOUBLE_EQ(std::stod(commands["pan_deg"].back()), std::stod(pan["pan_deg"].back()));
  auto decisions = read_csv_columns(out / "decisions.csv");
  ASSERT_FALSE(decisions["detail"].empty());
  EXPECT_THAT(decisions["detail"].back(), ::testing::HasSubstr("final hold"));
}

}  // namespace
}  // namespace percept::scene
