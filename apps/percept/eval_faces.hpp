// Face-detector scoring for `percept eval` and `percept compare` (issue 8): a run folder's
// detections.csv (csv_sink of a Detections stream: t, x, y, width, height, ...; one row per detection)
// against the recording's faces.csv (frame, id, x, y, w, h: every face the head camera shows). The
// frame of a detection is the truth.csv row with its time (one row per video frame). Per frame,
// detections in order of falling score take the unmatched true face of highest IoU, if at least
// `min_iou` (PASCAL VOC's rule): recall = matched / true faces, precision = matched / detections.
#pragma once

#include <filesystem>
#include <string>

namespace percept::cli {

struct FaceScore {
  int frames = 0;      // video frames scored
  int true_faces = 0;  // faces.csv rows in them
  int detections = 0;  // detections.csv rows
  int matched = 0;     // one-to-one matches at IoU ≥ min_iou
  double recall() const;
  double precision() const;
  void add(const FaceScore& other);
};

// Throws std::runtime_error as `file:line:column: problem` (missing column, bad cell, a detection at
// a time that is no video frame, a face in a frame the truth does not have).
// The score as a Markdown paragraph and table, and as CSV (frames, true_faces, detections, matched,
// recall, precision).
std::string face_score_markdown(const FaceScore& score, double min_iou = 0.5);
std::string face_score_csv(const FaceScore& score);

FaceScore score_faces(const std::filesystem::path& detections_csv, const std::filesystem::path& recording, double min_iou = 0.5);

}  // namespace percept::cli
