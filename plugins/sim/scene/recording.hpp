// A recording folder as conventions.md lays it out, from a simulated scene: audio.wav (channel order
// of the scene's microphones: ch0 left, ch1 right for the robot head), microphones.yaml, truth.csv
// (one row per video frame, else 30 Hz), conditions.json and scene.yaml (the scene file's bytes);
// with a head camera also video.avi, faces.csv and head_camera.yaml (head_video.hpp); with a ceiling
// camera ceiling.avi, ceiling_camera.yaml, gt.txt, robot_pose.csv and robot_commands.csv
// (ceiling_video.hpp). A ceiling scene without a head has no sound and no audio.wav, microphones.yaml
// or truth.csv. Nothing in these files depends
// on the output folder, the time or the machine's load: the same scene and seed give the same bytes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "scene/ceiling_video.hpp"
#include "scene/head_video.hpp"
#include "scene/scene.hpp"
#include "scene/simulation.hpp"

namespace percept::scene {

// Writes every file into `dir` (created). Throws std::runtime_error naming a file it cannot write.
void write_recording(const Scene& scene, const Simulation& sim, std::uint64_t seed, const std::filesystem::path& dir);
// Removes the files a recording may hold (conventions.md, "Recording folders") from `dir`, and
// nothing else.
void remove_recording_files(const std::filesystem::path& dir);

// Reads, simulates and writes in one go (the `percept simulate SCENE` command); `seed` overrides the
// scene's. Throws InvalidScene for a scene with problems, std::runtime_error otherwise.
Simulation simulate_recording(const std::filesystem::path& scene_file, const std::filesystem::path& dir, std::optional<std::uint64_t> seed);

// The texts of the small files.
std::string microphones_yaml(const Scene& scene, const Simulation& sim);
std::string conditions_json(const Scene& scene, const Simulation& sim, std::uint64_t seed, const VideoReport* video = nullptr,
                            const CeilingVideoReport* ceiling = nullptr);

}  // namespace percept::scene
