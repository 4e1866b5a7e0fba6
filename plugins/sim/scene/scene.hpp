// A scene, as read from a scene file (docs/scenes.md): a shoebox room, the robot head with its
// microphones, people who move along timed waypoints and speak utterances, and noise sources. Every
// element keeps where it was written, so problems found after parsing (a voice file that cannot be
// read, overlapping utterances) still point at the scene file's line and column.
//
// Positions are in the room frame (acoustics/room.hpp: a corner at the origin, z up, metres) unless
// they say otherwise; a person's position is their mouth. File paths are resolved against the scene
// file's folder when the scene is read.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "acoustics/room.hpp"
#include "percept/runtime/diagnostics.hpp"
#include "scene/ceiling.hpp"
#include "scene/head.hpp"
#include "scene/visual.hpp"

namespace percept::scene {

// The longest scene the simulator renders (its audio is held in memory whole).
inline constexpr double kMaxSceneSeconds = 3600;

enum class SampleFormat { kFloat32, kPcm16 };

struct RoomSpec {
  Vec3 size;
  std::optional<double> t60;                        // target T60 (s); 0 is anechoic
  std::optional<std::array<double, 6>> absorption;  // per wall (acoustics::Wall order), when no t60
  acoustics::T60Formula formula = acoustics::T60Formula::kImageLattice;
  int max_order = -1;  // −1: every image within the RIR's length
  bool high_pass = true;
  SourceLocation where;

  acoustics::ShoeboxRoom shoebox(double speed_of_sound) const;  // throws std::invalid_argument
};

struct MicrophoneSpec {
  std::string preset;           // robot_head, square_4, or empty for explicit positions
  std::vector<Vec3> positions;  // head frame, from the head centre; channel order
  std::vector<std::string> names;
  SourceLocation where;
};

// Where a person is at a time: a room position, or a direction and distance from the head.
struct Waypoint {
  double t = 0;
  Vec3 position;      // room frame (resolved from a head-relative placement when parsed)
  WaypointPose pose;  // what the ceiling camera sees of the person's posture (ceiling.hpp)
  SourceLocation where;
};

struct Voice {
  std::filesystem::path file;  // a recording (mono); empty when synthesized
  std::string text;            // espeak-ng text when `file` is empty
  std::string espeak_voice = "en-us";
  int espeak_speed = 160;  // words per minute
  int espeak_pitch = 50;   // 0-99
  SourceLocation where;
};

struct Utterance {
  double start = 0;                // s: the first voiced sample (leading silence is trimmed)
  std::optional<double> duration;  // cut after this many seconds
  Voice voice;
  SourceLocation where;
};

struct Person {
  std::string name;
  bool target = false;               // the speaker truth.csv describes
  std::vector<Waypoint> trajectory;  // time-ordered, at least one
  std::vector<Utterance> utterances;
  double level_db = -30;  // speech RMS 1 m in front of the mouth (free field), dB re full scale
  SourceLocation where;
};

enum class NoiseKind { kPoint, kDiffuse, kSensor, kBabble };

struct NoiseSpec {
  NoiseKind kind = NoiseKind::kSensor;
  std::string name;
  // Exactly one: the SNR of this source alone (conventions.md, measured over the target's speech),
  // or an absolute level (point and babble: RMS at 1 m; diffuse and sensor: RMS at each microphone).
  std::optional<double> snr_db;
  std::optional<double> level_db;
  // point: a recording played in a loop from `offset` s, at `position`
  std::filesystem::path file;
  Vec3 position;
  double offset = 0;
  bool random_offset = false;
  // diffuse: the spectrum and the field's geometry
  std::string spectrum = "pink";    // white, pink
  std::string field = "spherical";  // spherical, cylindrical
  // babble: `talkers` people at random places, each looping a shuffled list of `files`
  int talkers = 6;
  std::vector<std::filesystem::path> files;
  SourceLocation where;
};

struct Scene {
  std::filesystem::path path;  // the scene file
  std::string text;            // its bytes, copied into recordings
  std::string name;
  std::string doc;
  std::uint64_t seed = 0;
  std::optional<double> duration;  // s; absent: the last utterance's end + 1 s (resolved with the voices)
  int sample_rate = 16000;
  double speed_of_sound = acoustics::kSpeedOfSound;
  SampleFormat format = SampleFormat::kFloat32;
  RoomSpec room;
  HeadPose head;
  MicrophoneSpec microphones;
  std::vector<Person> people;
  std::vector<NoiseSpec> noise;
  Visuals visuals;                                // the head camera and what it sees (visual.hpp)
  std::optional<CeilingScene> ceiling;            // the ceiling camera and what it sees (ceiling.hpp)
  std::map<std::string, std::string> conditions;  // free labels for conditions.json

  // Whether the scene has sound: a ceiling scene without a `head` has no microphones.
  bool has_audio() const { return has_head; }
  bool has_head = true;

  // The target person (the one marked `target`, else the first); nullptr when there is nobody.
  const Person* target() const;
  std::vector<Vec3> microphone_positions() const;  // room frame, channel order
};

const char* to_string(NoiseKind kind);
const char* to_string(SampleFormat format);
const char* to_string(acoustics::T60Formula formula);

}  // namespace percept::scene
