#include "saliency.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace percept::vision {

ProtoObjectSegmenter::ProtoObjectSegmenter(const SaliencyParams& params) : params_(params), skin_model_(params.skin) {}

namespace {

// |x − box mean of x| × gain, saturated: a centre-surround contrast.
cv::Mat contrast(const cv::Mat& channel, int centre_size, int surround, double gain) {
  cv::Mat centre, mean, diff;
  cv::blur(channel, centre, cv::Size(centre_size, centre_size));
  cv::blur(channel, mean, cv::Size(surround, surround), cv::Point(-1, -1), cv::BORDER_REFLECT);
  cv::absdiff(centre, mean, diff);
  diff.convertTo(diff, CV_8U, gain);
  return diff;
}

}  // namespace

std::vector<ProtoObject> ProtoObjectSegmenter::segment(cv::InputArray input) {
  CV_Assert(input.type() == CV_8UC3 && !input.empty());
  const cv::Mat bgr = input.getMat();  // read only
  cv::Mat small;
  if (bgr.cols > params_.work_width) {
    scale_ = static_cast<double>(bgr.cols) / params_.work_width;
    const int rows = std::max(1, static_cast<int>(std::lround(bgr.rows / scale_)));
    cv::resize(bgr, small, cv::Size(params_.work_width, rows), 0, 0, cv::INTER_AREA);
  } else {
    scale_ = 1.0;
    small = bgr;
  }
  const double sx = static_cast<double>(bgr.cols) / small.cols, sy = static_cast<double>(bgr.rows) / small.rows;
  cv::Mat ycrcb, planes[3];
  cv::cvtColor(SkinModel::apply_gains(small, skin_model_.white_balance_gains(small)), ycrcb, cv::COLOR_BGR2YCrCb);
  cv::split(ycrcb, planes);
  skin_ = skin_model_.likelihood_of_ycrcb(ycrcb);

  const SaliencyWeights& w = params_.weights;
  const int surround = std::max(3, static_cast<int>(std::lround(params_.surround * small.cols)) | 1);
  cv::Mat colour, intensity = contrast(planes[0], params_.centre, surround, params_.contrast_gain), motion;
  if (w.colour > 0)
    cv::add(contrast(planes[1], params_.centre, surround, params_.contrast_gain),
            contrast(planes[2], params_.centre, surround, params_.contrast_gain), colour);
  if (w.motion > 0 && previous_luma_.size() == planes[0].size()) {
    cv::absdiff(planes[0], previous_luma_, motion);
    cv::blur(motion, motion, cv::Size(3, 3));
    motion.convertTo(motion, CV_8U, params_.contrast_gain);
  }
  previous_luma_ = planes[0];

  const double total = w.skin + w.colour + w.intensity + w.motion;
  cv::Mat sum(small.size(), CV_32F, cv::Scalar(0)), tmp;
  for (const auto& [m, weight] : {std::pair{&skin_, w.skin}, {&colour, w.colour}, {&intensity, w.intensity}, {&motion, w.motion}}) {
    if (weight <= 0 || m->empty()) continue;
    m->convertTo(tmp, CV_32F, weight / total);
    sum += tmp;
  }
  sum.convertTo(saliency_, CV_8U);

  // Regions never cross the skin boundary: skin regions (likelihood ≥ 128) and the salient regions of
  // the rest are labelled apart, so a face does not leak into a textured background around it.
  const cv::Mat skin_mask = skin_ >= 128;
  const cv::Mat other_mask = (saliency_ >= params_.segment_level) & (skin_ < 128);
  std::vector<ProtoObject> objects;
  const double max_area = params_.max_area_fraction * bgr.cols * bgr.rows;
  for (const cv::Mat& mask : {skin_mask, other_mask}) {
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    std::vector<double> sums(static_cast<std::size_t>(n), 0.0);
    for (int r = 0; r < labels.rows; ++r) {
      const int* l = labels.ptr<int>(r);
      const uchar* s = saliency_.ptr<uchar>(r);
      for (int c = 0; c < labels.cols; ++c) sums[static_cast<std::size_t>(l[c])] += s[c];
    }
    for (int i = 1; i < n; ++i) {
      const int area = stats.at<int>(i, cv::CC_STAT_AREA);
      ProtoObject o;
      o.area = area * sx * sy;
      if (o.area < params_.min_area || o.area > max_area) continue;
      o.box = cv::Rect2d(stats.at<int>(i, cv::CC_STAT_LEFT) * sx, stats.at<int>(i, cv::CC_STAT_TOP) * sy,
                         stats.at<int>(i, cv::CC_STAT_WIDTH) * sx, stats.at<int>(i, cv::CC_STAT_HEIGHT) * sy);
      o.centroid = cv::Point2d((centroids.at<double>(i, 0) + 0.5) * sx - 0.5, (centroids.at<double>(i, 1) + 0.5) * sy - 0.5);
      o.saliency = sums[static_cast<std::size_t>(i)] / area;
      // Proto-objects are compact: an elongated region (a pole, an arm, a door frame) loses saliency
      // in proportion to how far its bounding box is from `max_aspect`.
      const double w = stats.at<int>(i, cv::CC_STAT_WIDTH), h = stats.at<int>(i, cv::CC_STAT_HEIGHT), aspect = std::max(w / h, h / w);
      if (aspect > params_.max_aspect) o.saliency *= params_.max_aspect / aspect;
      if (w / h > params_.max_width_ratio) o.saliency *= params_.max_width_ratio / (w / h);
      objects.push_back(o);
    }
  }
  return objects;
}

}  // namespace percept::vision
