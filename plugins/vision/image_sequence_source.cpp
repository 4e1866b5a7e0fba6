// A folder of images, or a glob pattern ("frames/*.png"), as frames at `rate` per second: frame k
// (files in name order) is stamped k / rate (conventions.md "Time", frame 0 at t = 0). For data sets
// of stills and for image sequences exported from other tools.
#include <fmt/format.h>
#include <glob.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::vision {

class ImageSequenceSource final : public Node {
 public:
  static constexpr Output<Image> kImage{"image", "one image per file"};
  static NodeContract contract() {
    return NodeContract("image_sequence_source", "reads a folder or glob of images as frames at a fixed rate")
        .output(kImage)
        .param(ParamSpec::text("path", "a folder (every .png, .jpg, .jpeg, .bmp, .tif in it) or a glob pattern"))
        .param(ParamSpec::real("rate", "frames per second").defaults_to(10.0).greater_than(0).in_unit("Hz"))
        .param(ParamSpec::choice("color", {"bgr", "gray"}, "pixel format of the frames").defaults_to("bgr"))
        .param(ParamSpec::text("camera_id", "the camera id the images carry").defaults_to("head"));
  }

  void open(Context& ctx) override {
    const std::string path = ctx.param<std::string>("path");
    if (std::filesystem::is_directory(path)) {
      for (const auto& e : std::filesystem::directory_iterator(path)) {
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (e.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff"))
          files_.push_back(e.path().string());
      }
    } else {
      glob_t g{};
      if (::glob(path.c_str(), 0, nullptr, &g) == 0)
        for (std::size_t i = 0; i < g.gl_pathc; ++i) files_.emplace_back(g.gl_pathv[i]);
      globfree(&g);
    }
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) ctx.fail(fmt::format("param 'path': '{}' names no image (an existing folder of images or a glob pattern)", path));
    rate_ = ctx.param<double>("rate");
    grey_ = ctx.param<std::string>("color") == "gray";
    camera_id_ = ctx.param<std::string>("camera_id");
  }

  void process(Context& ctx) override {
    if (next_ == files_.size()) return ctx.stop();
    const std::string& file = files_[next_];
    cv::Mat image = cv::imread(file, grey_ ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    if (image.empty()) ctx.fail(fmt::format("'{}' is not a readable image", file));
    const Timestamp t = static_cast<Timestamp>(static_cast<double>(next_) * 1e9 / rate_ + 0.5);
    ctx.emit(kImage, t, Image{ReadOnlyMat(std::move(image)), t, camera_id_});
    ++next_;
    ctx.set_progress(static_cast<double>(next_) / static_cast<double>(files_.size()));
  }

 private:
  std::vector<std::string> files_;
  std::size_t next_ = 0;
  double rate_ = 10;
  bool grey_ = false;
  std::string camera_id_;
};

PERCEPT_REGISTER_NODE(ImageSequenceSource);

}  // namespace percept::vision
