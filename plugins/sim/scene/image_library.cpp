#include "scene/image_library.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#ifndef PERCEPT_DEFAULT_DATA_DIR
#define PERCEPT_DEFAULT_DATA_DIR "../shared/data"
#endif

namespace percept::scene {

namespace fs = std::filesystem;

namespace {

constexpr const char* kOpencvData = "/usr/share/doc/opencv-doc/examples/data/";
constexpr const char* kSkimageData = "/usr/lib/python3/dist-packages/skimage/data/";

std::string provider(const fs::path& file) {
  const std::string s = file.string();
  if (s.rfind(kOpencvData, 0) == 0) return "the Debian package opencv-doc (apt-get install opencv-doc)";
  if (s.rfind(kSkimageData, 0) == 0) return "the Debian package python3-skimage (apt-get install python3-skimage)";
  return "the shared data folder (../shared/data/README.md; set PERCEPT_DATA_DIR to point elsewhere)";
}

fs::path resolve(const std::string& file) {
  const fs::path p(file);
  return p.is_absolute() ? p : shared_data_dir() / p;
}

std::mutex& cache_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

const std::vector<FaceSource>& face_sources() {
  // The VOC boxes are ../shared/data/faces/truth.csv's, copied so that a face keeps its id whatever
  // the file's order; astronaut and messi were labelled by hand for this table.
  static const std::vector<FaceSource> kFaces = {
      {"voc_2007_007763_0", "faces/images/2007_007763.jpg", 194, 90, 37, 37},
      {"voc_2007_007763_1", "faces/images/2007_007763.jpg", 158, 114, 37, 37},
      {"voc_2007_007763_2", "faces/images/2007_007763.jpg", 381, 89, 45, 44},
      {"voc_2007_007763_3", "faces/images/2007_007763.jpg", 94, 198, 37, 37},
      {"voc_2007_007763_4", "faces/images/2007_007763.jpg", 178, 214, 37, 37},
      {"voc_2007_007763_5", "faces/images/2007_007763.jpg", 294, 86, 37, 37},
      {"voc_2007_007763_6", "faces/images/2007_007763.jpg", 309, 233, 45, 44},
      {"voc_2008_002079_0", "faces/images/2008_002079.jpg", 407, 166, 37, 37},
      {"voc_2008_002079_1", "faces/images/2008_002079.jpg", 122, 134, 37, 37},
      {"voc_2008_002079_2", "faces/images/2008_002079.jpg", 346, 138, 37, 37},
      {"voc_2008_002079_3", "faces/images/2008_002079.jpg", 433, 171, 53, 52},
      {"voc_2008_002079_4", "faces/images/2008_002079.jpg", 62, 134, 37, 37},
      {"voc_2008_002079_5", "faces/images/2008_002079.jpg", 41, 194, 44, 44},
      {"voc_2008_001009_0", "faces/images/2008_001009.jpg", 145, 79, 76, 76},
      {"voc_2008_001009_1", "faces/images/2008_001009.jpg", 125, 214, 90, 91},
      {"voc_2008_001322_0", "faces/images/2008_001322.jpg", 104, 162, 76, 76},
      {"voc_2008_001322_1", "faces/images/2008_001322.jpg", 232, 218, 63, 63},
      {"voc_2008_001322_2", "faces/images/2008_001322.jpg", 344, 155, 90, 90},
      {"astronaut", "/usr/lib/python3/dist-packages/skimage/data/astronaut.png", 172, 72, 100, 100},
      {"messi", "/usr/share/doc/opencv-doc/examples/data/messi5.jpg", 223, 90, 39, 39},
  };
  return kFaces;
}

std::vector<std::string> face_ids() {
  std::vector<std::string> out;
  for (const auto& f : face_sources()) out.emplace_back(f.id);
  return out;
}

const std::vector<std::pair<std::string, std::string>>& background_files() {
  static const std::vector<std::pair<std::string, std::string>> kBackgrounds = {
      {"home", "home.jpg"},
      {"building", "building.jpg"},
      {"stuff", "stuff.jpg"},
      {"graffiti", "graf1.png"},
      {"leuven", "leuvenA.jpg"},
      {"aloe", "aloeL.jpg"},
      {"rubberwhale", "rubberwhale1.png"},
      {"basketball", "basketball1.png"},
      {"starry_night", "starry_night.jpg"},
      {"fruits", "fruits.jpg"},
      {"butterfly", "butterfly.jpg"},
      {"box_in_scene", "box_in_scene.png"},
  };
  return kBackgrounds;
}

const std::vector<std::pair<std::string, std::string>>& texture_files() {
  static const std::vector<std::pair<std::string, std::string>> kTextures = {
      {"fruits", "fruits.jpg"},  {"apple", "apple.jpg"}, {"orange", "orange.jpg"}, {"smarties", "smarties.png"},
      {"fish", "HappyFish.jpg"}, {"blox", "blox.jpg"},   {"leaves", "aloeL.jpg"},  {"board", "board.jpg"},
  };
  return kTextures;
}

std::vector<std::string> background_names() {
  std::vector<std::string> out;
  for (const auto& [k, v] : background_files()) out.push_back(k);
  return out;
}
std::vector<std::string> texture_names() {
  std::vector<std::string> out;
  for (const auto& [k, v] : texture_files()) out.push_back(k);
  return out;
}

fs::path shared_data_dir() {
  const char* env = std::getenv("PERCEPT_DATA_DIR");
  return env != nullptr && *env != '\0' ? fs::path(env) : fs::path(PERCEPT_DEFAULT_DATA_DIR);
}

const cv::Mat& load_photo(const fs::path& file, const std::string& what) {
  static std::map<std::string, cv::Mat> cache;
  std::lock_guard<std::mutex> lock(cache_mutex());
  const std::string key = file.string();
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  if (!fs::exists(file))
    throw std::runtime_error(fmt::format("{} needs '{}', which does not exist; it comes from {}", what, key, provider(file)));
  cv::Mat m = cv::imread(key, cv::IMREAD_COLOR);
  if (m.empty()) throw std::runtime_error(fmt::format("{}: cannot read the image '{}'", what, key));
  return cache.emplace(key, std::move(m)).first->second;
}

const FaceCrop& load_face(const std::string& id) {
  static std::map<std::string, FaceCrop> cache;
  {
    std::lock_guard<std::mutex> lock(cache_mutex());
    if (auto it = cache.find(id); it != cache.end()) return it->second;
  }
  const FaceSource* src = nullptr;
  for (const auto& f : face_sources())
    if (id == f.id) src = &f;
  if (src == nullptr) throw std::runtime_error(fmt::format("unknown face '{}'", id));
  const cv::Mat& photo = load_photo(resolve(src->file), fmt::format("face '{}'", id));
  // The crop: the box grown to 1.7 × its size (hair, ears, chin), a little more upwards, clamped.
  const double cx = src->x + src->w / 2.0, cy = src->y + src->h / 2.0;
  const double half_w = src->w * 0.85, up = src->h * 1.0, down = src->h * 0.75;
  const int x0 = std::max(0, static_cast<int>(std::floor(cx - half_w))),
            x1 = std::min(photo.cols, static_cast<int>(std::ceil(cx + half_w)));
  const int y0 = std::max(0, static_cast<int>(std::floor(cy - up))), y1 = std::min(photo.rows, static_cast<int>(std::ceil(cy + down)));
  FaceCrop crop;
  crop.id = id;
  crop.bgr = photo(cv::Rect(x0, y0, x1 - x0, y1 - y0)).clone();
  crop.box = cv::Rect(src->x - x0, src->y - y0, src->w, src->h);
  std::lock_guard<std::mutex> lock(cache_mutex());
  return cache.emplace(id, std::move(crop)).first->second;
}

const cv::Mat& load_background(const std::string& name_or_file) {
  for (const auto& [name, file] : background_files())
    if (name == name_or_file) return load_photo(fs::path(kOpencvData) / file, fmt::format("background '{}'", name));
  return load_photo(name_or_file, "the background");
}

const cv::Mat& load_texture(const std::string& name) {
  for (const auto& [n, file] : texture_files())
    if (n == name) return load_photo(fs::path(kOpencvData) / file, fmt::format("texture '{}'", n));
  throw std::runtime_error(fmt::format("unknown texture '{}'", name));
}

}  // namespace percept::scene
