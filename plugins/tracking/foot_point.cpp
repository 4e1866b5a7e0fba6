// A tracked person's floor position from their foreground silhouette: at their feet while they stand
// or walk, under their lap while they sit.
//
// Why: pf_update maps its estimate to the floor at one assumed height (the shoulders of a standing
// adult). Through a fish-eye a dozen pixels near the image edge span a third of a metre, so a person 20 cm
// shorter than assumed, or sitting, lands outside the 0.3 m gate even when the box is on them. Seen
// from above, the head lies outward and the feet inward of the body, and the feet are on the floor.
// On the KSERA val/ recordings, with the silhouette taken inside the ground-truth box, the feet
// mapped at height 0 were within 0.3 m of the truth in 99-100% of the frames of standing and walking
// people (the centroid at 1.4 m: 61-100%, worst for the shortest) and 61% (against 42%) while seated.
//
// A seated person's feet are half a metre ahead of them, so their feet are the wrong point. Which
// posture: the silhouette's thickest point (the maximum of its distance transform: the shoulders of
// a standing person; the lap with the forearms on it of a seated one) lies above the feet at the
// height h* at which its ray meets the feet's distance from the nadir. Standing, h* is about the
// shoulders' height (1.2-1.9 m, 5th-95th percentile of the tracked silhouettes of train/; 0.94-1.91
// on val/); seated, 0.7-1.4 (train/) and 0.2-1.3 (val/), mostly below 0.9. Below `seated_below`
// (1 m) the person sits and their floor position is the thickest point mapped at `lap_height`.
// Within 0.3 m of the truth on those silhouettes (train/ / val/, motion_only): seated 66% / 78% of the
// frames by the feet, 83% / 79% with the switch; standing 95.9% / 96.5% by the feet, 96.4% /
// 96.8% with it. 0.9 m and 1 m tie there; 1 m keeps the demo scene's seated person (h* 0.86-0.95,
// config/scenes/ksera_moving_sitting.yaml) seated.
//
// Feet that cannot be seen: in the dark a walker's legs are as dark as the floor and only their upper
// body is foreground, so its pixel nearest the nadir is a shoulder, which mapped to the floor lies
// about twice as far from the point below the lens as they stand (train/009 by night: 0.5-2 m out,
// the track's own floor position within 0.2 m). A person who walks is not seated, and their feet are
// under them, so while the track's own floor position moves at `walking_speed` or faster (over the
// last second) a "feet" point more than `hidden_feet_ratio` times as far from the point below the
// lens as that position is not believed, and the track keeps its own. Measured on train/ (one draw,
// the floor point within 0.3 m of the truth): night 74.5% -> 91.7%, sitting 97.0% -> 96.6%,
// standing and walking 99.9% -> 99.9%.
//
// For each track: the foreground within `window` of the box centre and `half_width` of the radial
// line through it (from the nadir); its `percentile` nearest pixel to the nadir (robust to a stray
// pixel), on that line, is the feet. The box is re-centred half-way between the floor point and the
// top at `target_height`, as pf_update draws it. A track with too small a silhouette keeps its own
// floor position.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <vector>

#include "cue_node.hpp"
#include "particle_filter.hpp"
#include "percept/camera/camera_model.hpp"
#include "percept/messages/image.hpp"
#include "percept/messages/tracks.hpp"
#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::tracking {

class FootPoint final : public Node {
 public:
  static constexpr Input<Tracks> kTracksIn{"tracks", "the filter's tracks (pf_update.tracks)"};
  static constexpr Input<Image> kForeground{"foreground", "the foreground mask of the same frame (motion_cue.foreground)"};
  static constexpr Output<Tracks> kTracks{"tracks", "the same tracks, floor position at the silhouette's feet"};
  static NodeContract contract() {
    return NodeContract("foot_point", "a tracked person's floor position at the feet of their foreground silhouette (ceiling camera)")
        .input(kTracksIn)
        .input(kForeground)
        .output(kTracks)
        .param(ParamSpec::existing_file("camera", "ceiling camera calibration; empty: the tracks pass unchanged (as pf_update without one)")
                   .defaults_to(""))
        .param(ParamSpec::integer("window", "side of the square around the box centre searched for the silhouette")
                   .defaults_to(120)
                   .range(8, 4096)
                   .in_unit("px"))
        .param(ParamSpec::real("half_width", "foreground farther than this from the radial line through the box centre is not theirs")
                   .defaults_to(20.0)
                   .greater_than(0)
                   .in_unit("px"))
        .param(
            ParamSpec::real("percentile", "share of the silhouette's pixels nearer the nadir than its feet").defaults_to(0.05).range(0, 1))
        .param(ParamSpec::integer("min_pixels", "with fewer foreground pixels than this the track keeps its floor position")
                   .defaults_to(20)
                   .at_least(1))
        .param(ParamSpec::real("feet_height", "height of the feet's visible top").defaults_to(0.0).at_least(0).in_unit("m"))
        .param(ParamSpec::real("seated_below", "a thickest point this low above the feet (h*) is a seated person's lap; 0: never seated")
                   .defaults_to(1.0)
                   .at_least(0)
                   .in_unit("m"))
        .param(ParamSpec::real("lap_height", "height at which a seated person's thickest point is mapped to the floor")
                   .defaults_to(0.4)
                   .at_least(0)
                   .in_unit("m"))
        .param(ParamSpec::real("target_height", "height of the target's top, for the box").defaults_to(1.7).at_least(0).in_unit("m"))
        .param(ParamSpec::real("walking_speed", "a track whose own floor position moves this fast is walking; 0: never")
                   .defaults_to(0.3)
                   .at_least(0)
                   .in_unit("m/s"))
        .param(ParamSpec::real("hidden_feet_ratio", "a walker's feet farther out than this times their own floor position are not believed")
                   .defaults_to(1.4)
                   .greater_than(1));
  }

  void open(Context& ctx) override {
    if (ctx.param<std::string>("camera").empty()) return;
    camera_.emplace(ceiling_camera_of(ctx, {"target_height", "feet_height", "lap_height"}));
    nadir_ = camera_->pixel_of_floor(camera_->below_lens(), 0.0);
  }

  void process(Context& ctx) override {
    if (!camera_) {
      ctx.emit(kTracks, ctx.timestamp(), ctx.require(kTracksIn));
      return;
    }
    const cv::Mat& mask = ctx.require(kForeground).pixels.view();
    if (mask.type() != CV_8U || mask.cols != camera_->width() || mask.rows != camera_->height())
      ctx.fail(fmt::format("input 'foreground' must be an 8-bit mask of the camera's {}x{} image, got {}x{} of type {}", camera_->width(),
                           camera_->height(), mask.cols, mask.rows, mask.type()));
    Tracks out = ctx.require(kTracksIn);
    for (Track& t : out.items)
      if (const std::optional<Silhouette> s = silhouette_of(ctx, mask, t.box)) {
        const bool walking = is_walking(ctx, t);
        const FloorPoint floor = floor_of(ctx, *s);
        if (walking && hidden_feet(ctx, floor, *t.floor)) continue;
        const PixelPoint centre = silhouette_centre(*camera_, floor, ctx.param<double>("target_height"));
        t.box.x = centre.u - t.box.width / 2;
        t.box.y = centre.v - t.box.height / 2;
        t.floor = FloorPosition{floor.x, floor.y};
      }
    ctx.emit(kTracks, ctx.timestamp(), std::move(out));
  }

 private:
  struct Silhouette {
    PixelPoint feet, thickest;
  };

  // The feet: the `percentile` nearest foreground pixel to the nadir within the window, among those
  // at most `half_width` from the radial line through the box centre. Not one connected component:
  // from above, the feet are a blob of their own, apart from the shoulders near the image edge. The
  // thickest point: the maximum of the distance transform of the same pixels.
  std::optional<Silhouette> silhouette_of(const Context& ctx, const cv::Mat& mask, const Box& box) const {
    const int side = static_cast<int>(ctx.param<std::int64_t>("window"));
    const double half_width = ctx.param<double>("half_width");
    const double cu = box.x + box.width / 2, cv_ = box.y + box.height / 2;
    const double du = cu - nadir_.u, dv = cv_ - nadir_.v, length = std::hypot(du, dv);
    if (length < 1e-9) return std::nullopt;  // under the lens: the feet are hidden and the floor error is small
    const double ru = du / length, rv = dv / length;
    const cv::Rect window =
        cv::Rect(static_cast<int>(std::lround(cu)) - side / 2, static_cast<int>(std::lround(cv_)) - side / 2, side, side) &
        cv::Rect(0, 0, mask.cols, mask.rows);
    if (window.empty()) return std::nullopt;
    std::vector<double> along;
    cv::Mat band(window.size(), CV_8U, cv::Scalar(0));
    for (int y = window.y; y < window.y + window.height; ++y) {
      const auto* row = mask.ptr<std::uint8_t>(y);
      auto* in_band = band.ptr<std::uint8_t>(y - window.y);
      for (int x = window.x; x < window.x + window.width; ++x) {
        if (!row[x]) continue;
        const double pu = x - nadir_.u, pv = y - nadir_.v;
        if (std::abs(pu * rv - pv * ru) > half_width) continue;
        along.push_back(pu * ru + pv * rv);
        in_band[x - window.x] = 255;
      }
    }
    if (along.size() < static_cast<std::size_t>(ctx.param<std::int64_t>("min_pixels"))) return std::nullopt;
    const auto nth = along.begin() + static_cast<std::ptrdiff_t>(ctx.param<double>("percentile") * static_cast<double>(along.size() - 1));
    std::nth_element(along.begin(), nth, along.end());
    cv::Mat distance;
    cv::distanceTransform(band, distance, cv::DIST_L2, 3);
    cv::Point deepest;
    cv::minMaxLoc(distance, nullptr, nullptr, nullptr, &deepest);
    return Silhouette{{nadir_.u + ru * *nth, nadir_.v + rv * *nth},
                      {static_cast<double>(window.x + deepest.x), static_cast<double>(window.y + deepest.y)}};
  }

  // Whether the track's own floor position (pf_update's) has moved at `walking_speed` or faster over
  // the last second; the positions of each track id are kept for that second.
  bool is_walking(const Context& ctx, const Track& t) {
    const double speed = ctx.param<double>("walking_speed");
    if (speed <= 0 || !t.floor) return false;
    auto& history = history_[t.id];
    const Timestamp now = ctx.timestamp();
    history.push_back({now, *t.floor});
    while (history.size() > 1 && now - history.front().first > kWalkWindow) history.pop_front();
    const auto& [then, at] = history.front();
    const double dt = ns_to_seconds(now - then);
    return dt >= 0.5 * ns_to_seconds(kWalkWindow) && std::hypot(t.floor->x - at.x, t.floor->y - at.y) >= speed * dt;
  }

  bool hidden_feet(const Context& ctx, const FloorPoint& feet, const FloorPosition& own) const {
    const FloorPoint lens = camera_->below_lens();
    return std::hypot(feet.x - lens.x, feet.y - lens.y) >
           ctx.param<double>("hidden_feet_ratio") * std::hypot(own.x - lens.x, own.y - lens.y);
  }

  // The feet while standing; the thickest point at lap height while seated (h* below `seated_below`).
  // Every ray's floor point moves linearly toward the point below the lens as the plane rises, so
  // the distance from there at height h is r(0)·(1 − h/H).
  FloorPoint floor_of(const Context& ctx, const Silhouette& s) const {
    const FloorPoint feet = camera_->floor_of(s.feet, ctx.param<double>("feet_height"));
    const double seated_below = ctx.param<double>("seated_below");
    if (seated_below <= 0) return feet;
    const FloorPoint lens = camera_->below_lens(), thickest = camera_->floor_of(s.thickest, 0.0);
    const double r_thickest = std::hypot(thickest.x - lens.x, thickest.y - lens.y);
    const double r_feet = std::hypot(feet.x - lens.x, feet.y - lens.y);
    if (r_thickest < 1e-9) return feet;
    const double h_star = camera_->mounting_height_m() * (1.0 - r_feet / r_thickest);
    return h_star < seated_below ? camera_->floor_of(s.thickest, ctx.param<double>("lap_height")) : feet;
  }

  static constexpr Timestamp kWalkWindow = 1'000'000'000;  // ns

  std::optional<CameraModel> camera_;
  PixelPoint nadir_;
  std::map<int, std::deque<std::pair<Timestamp, FloorPosition>>> history_;
};

PERCEPT_REGISTER_NODE(FootPoint);

}  // namespace percept::tracking
