#include "scene/lighting.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace percept::scene {

LightingSpec lighting_preset(const std::string& name) {
  LightingSpec l;
  l.preset = name;
  if (name == "night") {
    // Dim warm lamps: a quarter of the day's illumination (issue 6: 20-30%), 2700 K, the sensor
    // noise of a camera working at the bottom of its range, slightly softer optics.
    l.illumination = 0.25;
    l.colour_temperature_k = 2700;
    l.noise_sigma = 5.0;
    l.blur_sigma = 0.8;
    l.window.reset();
  } else if (name == "day") {
    // Sunlight through glass: a window whose view saturates the sensor and whose light adds 80% of
    // the room's ambient light in its direction, falling off over ±50°.
    l.illumination = 1.0;
    l.colour_temperature_k = 5500;
    l.noise_sigma = 1.5;
    l.blur_sigma = 0.6;
    l.window = WindowSpec{};
  } else {
    l.window.reset();
  }
  return l;
}

std::array<double, 3> colour_temperature_gains(double kelvin) {
  auto rgb = [](double k) {
    const double t = k / 100.0;
    double r, g, b;
    if (t <= 66) {
      r = 255;
      g = 99.4708025861 * std::log(t) - 161.1195681661;
    } else {
      r = 329.698727446 * std::pow(t - 60, -0.1332047592);
      g = 288.1221695283 * std::pow(t - 60, -0.0755148492);
    }
    if (t >= 66)
      b = 255;
    else if (t <= 19)
      b = 0;
    else
      b = 138.5177312231 * std::log(t - 10) - 305.0447927307;
    auto clamp = [](double v) { return std::min(255.0, std::max(1.0, v)); };
    return std::array<double, 3>{clamp(b), clamp(g), clamp(r)};
  };
  const auto c = rgb(kelvin), ref = rgb(5500);
  std::array<double, 3> g{c[0] / ref[0], c[1] / ref[1], c[2] / ref[2]};
  const double y = 0.114 * g[0] + 0.587 * g[1] + 0.299 * g[2];
  for (double& x : g) x /= y;
  return g;
}

cv::Mat illumination_map(const LightingSpec& l, const cv::Mat& body_azimuth_deg) {
  const auto colour = colour_temperature_gains(l.colour_temperature_k);
  const double base = l.illumination * l.gain;
  cv::Mat out(body_azimuth_deg.size(), CV_32FC3);
  for (int r = 0; r < out.rows; ++r) {
    const float* az = body_azimuth_deg.ptr<float>(r);
    cv::Vec3f* o = out.ptr<cv::Vec3f>(r);
    for (int c = 0; c < out.cols; ++c) {
      double light = base;
      if (l.window) {
        const double d = wrap_deg(az[c] - l.window->azimuth_deg);
        light *= 1.0 + l.window->strength * std::exp(-d * d / (2 * l.window->spread_deg * l.window->spread_deg));
      }
      o[c] = cv::Vec3f(static_cast<float>(light * colour[0]), static_cast<float>(light * colour[1]), static_cast<float>(light * colour[2]));
    }
  }
  return out;
}

bool in_window(const LightingSpec& l, double body_azimuth_deg, double elevation_deg) {
  if (!l.window) return false;
  const WindowSpec& w = *l.window;
  return std::fabs(wrap_deg(body_azimuth_deg - w.azimuth_deg)) <= w.width_deg / 2 && elevation_deg >= w.elevation_low_deg &&
         elevation_deg <= w.elevation_high_deg;
}

void expose(const cv::Mat& scene, const cv::Mat& light, const LightingSpec& l, cv::RNG& rng, cv::Mat& work, cv::Mat& out) {
  scene.convertTo(work, CV_32FC3);
  cv::multiply(work, light, work);
  if (l.blur_sigma > 0) cv::GaussianBlur(work, work, cv::Size(0, 0), l.blur_sigma, l.blur_sigma, cv::BORDER_REPLICATE);
  if (l.noise_sigma > 0) {
    cv::Mat noise(work.size(), CV_32FC3);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, l.noise_sigma);
    work += noise;
  }
  work.convertTo(out, CV_8UC3);
}

}  // namespace percept::scene
