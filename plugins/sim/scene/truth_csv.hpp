// truth.csv (conventions.md "Recording folders"): one row per video frame, at 30 Hz when there is no
// video, with the columns t, speaker_azimuth_head_deg, speaker_elevation_head_deg,
// speaker_azimuth_body_deg, speaking, in_view, head_pan_deg; an empty cell is unknown. The simulator
// writes it; truth_source, trainers and evaluation read it with the checks below.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "percept/messages/truth.hpp"
#include "percept/time.hpp"

namespace percept::scene {

struct TruthSample {
  Timestamp t = 0;
  TruthRow row;
};

inline constexpr const char* kTruthColumns[] = {
    "t", "speaker_azimuth_head_deg", "speaker_elevation_head_deg", "speaker_azimuth_body_deg", "speaking", "in_view", "head_pan_deg"};

// The file's text: the header, then one line per sample; t exact to the nanosecond, angles to 1e-4°.
std::string format_truth_csv(const std::vector<TruthSample>& rows);

// Reads a truth file. Columns may come in any order and extra ones are ignored; every column above
// must be there. Throws std::runtime_error as `file:line:column: problem` for a missing column, a
// row with the wrong number of cells, a cell that is not a number (or 0/1 for speaking and in_view),
// or times that do not increase.
std::vector<TruthSample> read_truth_csv(const std::filesystem::path& path);

// "1.25" -> 1250000000 exactly (no binary rounding); nullopt for anything but a plain decimal ≥ 0.
std::optional<Timestamp> parse_seconds(const std::string& text);

}  // namespace percept::scene
