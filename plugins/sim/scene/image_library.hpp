// The real photographs the head camera composites (../shared/data/README.md): face crops with their
// hand-labelled face boxes (the PASCAL VOC photos of ../shared/data/faces with dlib's labels, and
// the Debian sample portraits astronaut.png and messi5.jpg), background photographs and object
// textures from opencv-doc's samples. Each is known by a short name; a file that is not installed
// is an error naming the file and the package that ships it. Loaded images are cached for the
// process (data sets render many recordings from the same few photos).
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace percept::scene {

// A face: a crop around the labelled box (with hair and some background) and where the box is in it.
struct FaceCrop {
  std::string id;
  cv::Mat bgr;   // CV_8UC3
  cv::Rect box;  // the labelled face box, in crop pixels
};

struct FaceSource {
  const char* id;
  const char* file;  // under the shared data folder when relative
  int x, y, w, h;    // the labelled box in the photo
};

// Every face id, in a fixed order: voc_<photo>_<k> for the labelled VOC faces, astronaut, messi.
const std::vector<FaceSource>& face_sources();
std::vector<std::string> face_ids();
// Background and texture names with their files.
const std::vector<std::pair<std::string, std::string>>& background_files();
const std::vector<std::pair<std::string, std::string>>& texture_files();
std::vector<std::string> background_names();
std::vector<std::string> texture_names();

// The shared data folder: $PERCEPT_DATA_DIR, else the project's ../shared/data.
std::filesystem::path shared_data_dir();

// Loaders; each throws std::runtime_error naming the missing file and what provides it.
const FaceCrop& load_face(const std::string& id);
const cv::Mat& load_background(const std::string& name_or_file);  // CV_8UC3
const cv::Mat& load_texture(const std::string& name);             // CV_8UC3
// A photo file as BGR (cached); throws when it cannot be read.
const cv::Mat& load_photo(const std::filesystem::path& file, const std::string& what);

}  // namespace percept::scene
