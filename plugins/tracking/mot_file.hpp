// The MOTChallenge 2-D text format, for ground truth (gt.txt) and tracker output (tracks.txt):
// one box per line, `frame,id,left,top,width,height,conf,x,y,z`, frames counted from 1, boxes in
// pixels with a top-left origin. The first six columns are required; conf defaults to 1 and
// x, y, z to -1 (the MOT15 "unused" value) when a line stops early.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "percept/messages/detections.hpp"
#include "percept/messages/tracks.hpp"
#include "percept/time.hpp"

namespace percept::tracking {

struct MotRow {
  int frame = 1;
  int id = 0;
  Box box;
  double confidence = 1.0;
  double x = -1, y = -1, z = -1;
};

// Malformed text; the message starts with `name:line:`.
class MotFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Rows in file order. `name` is what error messages call the text (the file's path). Blank lines are
// skipped; an id may appear once per frame.
std::vector<MotRow> parse_mot(std::string_view text, const std::string& name);
std::vector<MotRow> read_mot_file(const std::string& path);

// One line without its newline; numbers in their shortest exact form.
std::string format_mot_row(const MotRow& row);

// The row's floor point (x, y), unless x, y and z all hold MOT15's "unused" -1.
std::optional<FloorPosition> floor_position(const MotRow& row);
// A track as a row of `frame` (its floor point in x, y with z 0, or -1, -1, -1), and back.
MotRow mot_row_of(int frame, const Track& track);
Track track_of(const MotRow& row);

// Rows grouped by frame, frames in increasing order, rows of a frame in file order.
using MotFrames = std::map<int, std::vector<MotRow>>;
MotFrames group_by_frame(const std::vector<MotRow>& rows);

// Frames on the Percept timeline: frame f of a video at `fps` is stamped (f - 1)/fps, so frame 1 is
// t = 0 (conventions.md "Time"). mot_frame_at rounds to the nearest frame, and
// mot_frame_offset says how far from it t lies, in frames (in [-0.5, 0.5]).
Timestamp mot_frame_time(int frame, double fps);
int mot_frame_at(Timestamp t, double fps);
double mot_frame_offset(Timestamp t, double fps);

}  // namespace percept::tracking
