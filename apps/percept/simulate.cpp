// `percept simulate SCENE.yaml --out DIR [--seed N]` writes one recording folder (conventions.md);
// `percept simulate --dataset audio|speaker|ksera --out DIR [--seed N] [--quick]` a data set of them in
// train/, val/ and test/. Problems in a scene are listed like a pipeline's, with file:line:column (exit 2).
#include "simulate.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "cli_checks.hpp"
#include "commands.hpp"
#include "scene/audio_dataset.hpp"
#include "scene/ksera_dataset.hpp"
#include "scene/recording.hpp"
#include "scene/scene_parser.hpp"
#include "scene/speaker_dataset.hpp"

#ifndef PERCEPT_DEFAULT_DATA_DIR
#define PERCEPT_DEFAULT_DATA_DIR "../shared/data"
#endif

namespace percept::cli {

SimulateCommand::SimulateCommand(CLI::App& app) {
  cmd_ = app.add_subcommand("simulate", "simulate a scene file into a recording folder, or build a data set of them");
  cmd_->add_option("scene", scene_, "the scene file (docs/scenes.md)");
  cmd_->add_option("--out", out_, "the recording folder (or the data set's folder) to write")->required();
  seed_option_ =
      cmd_->add_option("--seed", seed_, "random seed (default: the scene's `seed`; data sets: 1)")->check(kWholeNumberAtLeastZero);
  cmd_->add_option("--dataset", dataset_, "build a data set instead of one scene")->check(CLI::IsMember({"audio", "speaker", "ksera"}));
  cmd_->add_flag("--quick", quick_, "with --dataset: a small subset of every cell, for CI tests");
  jobs_ = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  cmd_->add_option("--jobs", jobs_, "with --dataset: recordings simulated at once (the files do not depend on it)")
      ->check(CLI::Range(1, 256));
  const char* env = std::getenv("PERCEPT_DATA_DIR");
  data_ = env != nullptr && *env != '\0' ? env : PERCEPT_DEFAULT_DATA_DIR;
  cmd_->add_option("--data", data_, "with --dataset: the shared data folder (default $PERCEPT_DATA_DIR or the project's ../shared/data)");
}

std::optional<int> SimulateCommand::dispatch() const {
  if (!*cmd_) return std::nullopt;
  return run();
}

int SimulateCommand::run() const {
  using clock = std::chrono::steady_clock;
  if (scene_.empty() == dataset_.empty()) {
    fmt::print(stderr, "error: give either a scene file or --dataset audio|speaker|ksera\n");
    return kExitInvalid;
  }
  if (quick_ && dataset_.empty()) {
    fmt::print(stderr, "error: --quick applies only to --dataset\n");
    return kExitInvalid;
  }
  const auto begin = clock::now();
  if (!scene_.empty()) {
    try {
      const std::optional<std::uint64_t> seed = seed_option_->count() > 0 ? std::optional<std::uint64_t>(seed_) : std::nullopt;
      const scene::Simulation sim = scene::simulate_recording(scene_, out_, seed);
      const double wall = std::chrono::duration<double>(clock::now() - begin).count();
      std::string snr;
      for (double v : sim.snr_measured_db()) snr += fmt::format("{}{:.2f}", snr.empty() ? "" : ", ", v);
      const std::string what = sim.audio.empty() ? std::string("without sound") : fmt::format("of {}-channel audio", sim.audio.size());
      fmt::print("{}: {:.2f} s {}{} in {:.2f} s ({:.1f}x real time); recording in {}\n", scene_, sim.duration, what,
                 snr.empty() ? "" : ", SNR " + snr + " dB", wall, sim.duration / std::max(wall, 1e-9), out_);
      return kExitOk;
    } catch (const scene::InvalidScene& e) {
      fmt::print(stderr, "{}", e.diagnostics().format());
      return kExitInvalid;
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      return kExitFailure;
    }
  }
  auto last = clock::now();
  auto progress = [&](std::size_t done, std::size_t total) {
    if (done == total || clock::now() - last > std::chrono::seconds(5)) {
      fmt::print(stderr, "simulate: {}/{} recordings\n", done, total);
      last = clock::now();
    }
  };
  // The options both data sets take.
  const auto fill = [&](auto& options) {
    options.out = out_;
    options.data = data_;
    options.seed = seed_option_->count() > 0 ? seed_ : 1;
    options.quick = quick_;
    options.jobs = jobs_;
    options.progress = progress;
  };
  // Builds a data set and reports what it made; a generated scene that fails is the program's fault.
  const auto build = [&](auto make, const auto& options, const char* what, const char* media) {
    try {
      const auto summary = make(options);
      const double wall = std::chrono::duration<double>(clock::now() - begin).count();
      fmt::print("{} data set{}: {} recordings, {:.1f} s of {} in {:.1f} s ({:.2f}x real time, {} jobs); in {}\n", what,
                 quick_ ? " (quick)" : "", summary.recordings, summary.seconds, media, wall, summary.seconds / std::max(wall, 1e-9), jobs_,
                 out_);
      return kExitOk;
    } catch (const scene::InvalidScene& e) {
      fmt::print(stderr, "{}", e.diagnostics().format());
      return kExitFailure;
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      return kExitFailure;
    }
  };
  if (dataset_ == "speaker") {
    scene::SpeakerDatasetOptions options;
    fill(options);
    return build(scene::make_speaker_dataset, options, "speaker", "audio and video");
  }
  if (dataset_ == "ksera") {
    scene::KseraDatasetOptions options;
    options.out = out_;
    options.seed = seed_option_->count() > 0 ? seed_ : 1;
    options.quick = quick_;
    options.jobs = jobs_;
    options.progress = progress;
    return build(scene::make_ksera_dataset, options, "ksera", "ceiling video");
  }
  scene::AudioDatasetOptions options;
  fill(options);
  try {
    const auto summary = scene::make_audio_dataset(options);
    const double wall = std::chrono::duration<double>(clock::now() - begin).count();
    fmt::print("audio data set{}: {} recordings, {:.1f} s of audio in {:.1f} s ({:.1f}x real time, {} jobs); in {}\n",
               quick_ ? " (quick)" : "", summary.recordings, summary.audio_seconds, wall, summary.audio_seconds / std::max(wall, 1e-9),
               jobs_, out_);
    return kExitOk;
  } catch (const scene::InvalidScene& e) {
    fmt::print(stderr, "{}", e.diagnostics().format());
    return kExitFailure;  // a generated scene is the program's fault, not the user's input
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitFailure;
  }
}

}  // namespace percept::cli
