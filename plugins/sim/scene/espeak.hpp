// Speech synthesized by espeak-ng (Debian package espeak-ng), run at simulate time into a temporary
// WAV file. espeak-ng is deterministic: the same text, voice, speed and pitch give the same samples.
#pragma once

#include <string>

#include "scene/audio_file.hpp"

namespace percept::scene {

struct EspeakRequest {
  std::string text;
  std::string voice = "en-us";
  int speed = 160;  // words per minute
  int pitch = 50;   // 0-99
};

// Whether an espeak-ng executable is on PATH.
bool espeak_available();

// Runs espeak-ng (no shell: the text is one argument). Throws std::runtime_error when espeak-ng is not
// installed (saying how to install it), fails (with its message), or writes no audio.
MonoAudio synthesize(const EspeakRequest& request);

}  // namespace percept::scene
