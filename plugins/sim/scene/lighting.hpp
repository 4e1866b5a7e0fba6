// The head camera's lighting and sensor (docs/scenes.md `lighting`): the scene irradiance relative
// to the day's ambient light, a colour temperature the camera (white-balanced for 5500 K daylight)
// sees as a tint, the day window's light falling off with azimuth, camera gain, lens blur and sensor
// noise. The presets fix the difficulty before anything is tuned on it (issue 6): `day` has a window
// whose view saturates, `night` is dim warm lamps at 25% of the day's illumination with visible noise.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>

#include "percept/angles.hpp"
#include "scene/visual.hpp"

namespace percept::scene {

// The preset's values: day, night, or custom (= day without a window).
LightingSpec lighting_preset(const std::string& name);

// BGR gains of light of `kelvin` seen by a camera balanced for 5500 K, scaled to keep luminance
// (0.114 B + 0.587 G + 0.299 R = 1). From Tanner Helland's fit of the black-body colours.
std::array<double, 3> colour_temperature_gains(double kelvin);

// The light arriving at each pixel (CV_32FC3, BGR, in units of the day's ambient light times the
// camera gain and colour gains), given each pixel's body-frame azimuth (CV_32F, degrees).
cv::Mat illumination_map(const LightingSpec& l, const cv::Mat& body_azimuth_deg);

// Whether a body-frame direction is inside the day window (looking out of it).
bool in_window(const LightingSpec& l, double body_azimuth_deg, double elevation_deg);

// The sensor: `scene` (the composited albedo, CV_8UC3) lit by `light`, blurred, with noise drawn
// from `rng`, quantized to 8 bits with saturation. `work` is scratch space reused between frames.
void expose(const cv::Mat& scene, const cv::Mat& light, const LightingSpec& l, cv::RNG& rng, cv::Mat& work, cv::Mat& out);

}  // namespace percept::scene
