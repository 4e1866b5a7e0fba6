// Format version 1 of every standard message type. docs/recording-format.md describes the same
// layouts in prose; tests/recording/test_golden_bytes.cpp pins their bytes. A layout change adds
// version 2 next to version 1 (read() dispatches on the version) and never edits version 1.
#include <fmt/format.h>

#include <bit>
#include <cstring>
#include <limits>

#include "percept/messages.hpp"
#include "standard_serializers.hpp"

namespace percept {

namespace {

void write_box(const Box& b, ByteWriter& w) {
  w.f64(b.x);
  w.f64(b.y);
  w.f64(b.width);
  w.f64(b.height);
}

Box read_box(ByteReader& r) { return Box{r.f64(), r.f64(), r.f64(), r.f64()}; }

std::vector<std::string> read_strings(ByteReader& r) {
  std::vector<std::string> out(r.count(4));
  for (auto& s : out) s = r.string();
  return out;
}

void write_audio(const AudioFrame& f, ByteWriter& w) {
  w.i32(f.sample_rate);
  w.i32(f.channels);
  w.i64(f.first_sample);
  w.count(f.channel_names.size());
  for (const auto& name : f.channel_names) w.string(name);
  w.f32_array(f.samples);
}

AudioFrame read_audio(ByteReader& r, std::uint32_t) {
  AudioFrame f;
  f.sample_rate = r.i32();
  f.channels = r.i32();
  f.first_sample = r.i64();
  f.channel_names = read_strings(r);
  f.samples = r.f32_array();
  return f;
}

// Pixel depths by OpenCV's codes (CV_8U = 0 ... CV_16F = 7), which OpenCV has never renumbered.
static_assert(CV_8U == 0 && CV_8S == 1 && CV_16U == 2 && CV_16S == 3 && CV_32S == 4 && CV_32F == 5 && CV_64F == 6 && CV_16F == 7);
constexpr int kMaxDepth = CV_16F;

// Copies `n` elements of `size` bytes, reversing each element's bytes on a big-endian host.
void copy_little_endian(char* to, const char* from, std::size_t n, std::size_t size) {
  if (std::endian::native == std::endian::little || size == 1) {
    std::memcpy(to, from, n * size);
    return;
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t b = 0; b < size; ++b) to[i * size + b] = from[i * size + size - 1 - b];
}

void write_image(const Image& image, ByteWriter& w) {
  const ReadOnlyMat& m = image.pixels;
  w.i64(image.capture_time);
  w.string(image.camera_id);
  w.i32(m.rows());
  w.i32(m.cols());
  w.u8(static_cast<std::uint8_t>(CV_MAT_DEPTH(m.type())));
  w.u8(static_cast<std::uint8_t>(m.channels()));
  const std::size_t element = CV_ELEM_SIZE1(m.type());
  const std::size_t per_row = static_cast<std::size_t>(m.cols()) * static_cast<std::size_t>(m.channels());
  std::string row(per_row * element, '\0');
  for (int y = 0; y < m.rows(); ++y) {
    copy_little_endian(row.data(), reinterpret_cast<const char*>(m.ptr(y)), per_row, element);
    w.bytes(row.data(), row.size());
  }
}

Image read_image(ByteReader& r, std::uint32_t) {
  Image image;
  image.capture_time = r.i64();
  image.camera_id = r.string();
  const std::int32_t rows = r.i32(), cols = r.i32();
  const int depth = r.u8(), channels = r.u8();
  if (rows < 0 || cols < 0) throw SerializationError(fmt::format("an image of {} x {} pixels", cols, rows));
  if (depth > kMaxDepth) throw SerializationError(fmt::format("pixel depth code {} (known: 0 to {})", depth, kMaxDepth));
  if (channels < 1 || channels > CV_CN_MAX) throw SerializationError(fmt::format("{} channels per pixel", channels));
  const int type = CV_MAKETYPE(depth, channels);
  const std::size_t element = CV_ELEM_SIZE1(type);
  // rows, cols < 2^31 and channels * element <= 4096, so this product cannot overflow 64 bits.
  const std::uint64_t values = static_cast<std::uint64_t>(rows) * static_cast<std::uint64_t>(cols) * static_cast<std::uint64_t>(channels);
  if (values > r.remaining() / element)
    throw SerializationError(
        fmt::format("an image of {} x {} x {} needs {} bytes, {} are left", cols, rows, channels, values * element, r.remaining()));
  const std::string_view data = r.bytes(static_cast<std::size_t>(values) * element);
  cv::Mat m(rows, cols, type);
  const std::size_t per_row = static_cast<std::size_t>(cols) * static_cast<std::size_t>(channels);
  // An image without pixels has nothing to copy, however many rows it claims (2^31 - 1 would take long).
  if (values > 0)
    for (int y = 0; y < rows; ++y)
      copy_little_endian(reinterpret_cast<char*>(m.ptr(y)), data.data() + static_cast<std::size_t>(y) * per_row * element, per_row,
                         element);
  image.pixels = ReadOnlyMat(std::move(m));
  return image;
}

void write_histogram(const AngleHistogram& h, ByteWriter& w) {
  w.f64_array(h.edges_deg);
  w.f64_array(h.probability);
  w.u8_array(h.observed);
  w.boolean(h.has_evidence);
}

AngleHistogram read_histogram(ByteReader& r, std::uint32_t) {
  AngleHistogram h;
  h.edges_deg = r.f64_array();
  h.probability = r.f64_array();
  h.observed = r.u8_array();
  h.has_evidence = r.boolean();
  return h;
}

void write_direction(const DirectionEstimate& d, ByteWriter& w) {
  w.f64(d.azimuth_head_deg);
  w.optional_f64(d.elevation_head_deg);
  w.f64(d.confidence);
  w.optional_f64(d.head_pan_deg);
  w.optional_f64(d.azimuth_body_deg);
  w.string(d.evidence);
}

DirectionEstimate read_direction(ByteReader& r, std::uint32_t) {
  DirectionEstimate d;
  d.azimuth_head_deg = r.f64();
  d.elevation_head_deg = r.optional_f64();
  d.confidence = r.f64();
  d.head_pan_deg = r.optional_f64();
  d.azimuth_body_deg = r.optional_f64();
  d.evidence = r.string();
  return d;
}

// FusedEstimate: the posterior as an AngleHistogram, then the estimate's fields.
void write_fused(const FusedEstimate& e, ByteWriter& w) {
  write_histogram(e.posterior, w);
  w.f64(e.azimuth_head_deg);
  w.i32(e.bin);
  w.f64(e.confidence);
  w.string(e.evidence);
  w.optional_f64(e.head_pan_deg);
  w.optional_f64(e.azimuth_body_deg);
}

FusedEstimate read_fused(ByteReader& r, std::uint32_t version) {
  FusedEstimate e;
  e.posterior = read_histogram(r, version);
  e.azimuth_head_deg = r.f64();
  e.bin = r.i32();
  e.confidence = r.f64();
  e.evidence = r.string();
  e.head_pan_deg = r.optional_f64();
  e.azimuth_body_deg = r.optional_f64();
  return e;
}

void write_time_differences(const TimeDifferences& m, ByteWriter& w) {
  w.count(m.pairs.size());
  for (const auto& p : m.pairs) {
    w.i32(p.mic_a);
    w.i32(p.mic_b);
    w.f64(p.tau_s);
    w.f64(p.score);
  }
}

TimeDifferences read_time_differences(ByteReader& r, std::uint32_t) {
  TimeDifferences m;
  m.pairs.resize(r.count(24));
  for (auto& p : m.pairs) p = TimeDifference{r.i32(), r.i32(), r.f64(), r.f64()};
  return m;
}

void write_detections(const Detections& m, ByteWriter& w) {
  w.count(m.items.size());
  for (const auto& d : m.items) {
    write_box(d.box, w);
    w.f64(d.score);
    w.string(d.label);
  }
  w.i32(m.image_width);
  w.i32(m.image_height);
}

// Version 1 had no image size.
Detections read_detections(ByteReader& r, std::uint32_t version) {
  Detections m;
  m.items.resize(r.count(44));
  for (auto& d : m.items) {
    d.box = read_box(r);
    d.score = r.f64();
    d.label = r.string();
  }
  if (version >= 2) {
    m.image_width = r.i32();
    m.image_height = r.i32();
    if (m.image_width < 0 || m.image_height < 0)
      throw SerializationError(fmt::format("the image size is {}×{}; sizes are 0 (unknown) or positive", m.image_width, m.image_height));
  }
  return m;
}

void write_tracks(const Tracks& m, ByteWriter& w) {
  w.count(m.items.size());
  for (const auto& t : m.items) {
    w.i32(t.id);
    write_box(t.box, w);
    w.f64(t.confidence);
    w.boolean(t.floor.has_value());
    if (t.floor) {
      w.f64(t.floor->x);
      w.f64(t.floor->y);
    }
  }
}

// Version 1 had no floor position.
Tracks read_tracks(ByteReader& r, std::uint32_t version) {
  Tracks m;
  m.items.resize(r.count(version == 1 ? 44 : 45));
  for (auto& t : m.items) {
    t.id = r.i32();
    t.box = read_box(r);
    t.confidence = r.f64();
    if (version >= 2 && r.boolean()) {
      const double x = r.f64();
      t.floor = FloorPosition{x, r.f64()};
    }
  }
  return m;
}

void write_pose(const Pose2D& p, ByteWriter& w) {
  w.f64(p.x);
  w.f64(p.y);
  w.f64(p.heading);
  w.string(p.frame);
}

Pose2D read_pose(ByteReader& r, std::uint32_t) { return Pose2D{r.f64(), r.f64(), r.f64(), r.string()}; }

void write_particles(const ParticleSet& m, ByteWriter& w) {
  w.string(m.frame);
  w.count(m.particles.size());
  for (const auto& p : m.particles) {
    w.f64(p.x);
    w.f64(p.y);
    w.f64(p.heading);
    w.f64(p.weight);
  }
}

ParticleSet read_particles(ByteReader& r, std::uint32_t) {
  ParticleSet m;
  m.frame = r.string();
  m.particles.resize(r.count(32));
  for (auto& p : m.particles) p = Particle{r.f64(), r.f64(), r.f64(), r.f64()};
  return m;
}

void write_flag(const Flag& f, ByteWriter& w) { w.boolean(f.value); }
Flag read_flag(ByteReader& r, std::uint32_t) { return Flag{r.boolean()}; }

void write_head(const HeadCommand& c, ByteWriter& w) {
  w.f64(c.pan_deg);
  w.f64(c.tilt_deg);
  w.f64(c.max_rate_deg_s);
}

HeadCommand read_head(ByteReader& r, std::uint32_t) { return HeadCommand{r.f64(), r.f64(), r.f64()}; }

void write_base(const BaseVelocity& v, ByteWriter& w) {
  w.f64(v.speed);
  w.f64(v.turn_rate);
}

BaseVelocity read_base(ByteReader& r, std::uint32_t) { return BaseVelocity{r.f64(), r.f64()}; }

void write_event(const Event& e, ByteWriter& w) {
  w.string(e.name);
  w.string(e.detail);
}

Event read_event(ByteReader& r, std::uint32_t) { return Event{r.string(), r.string()}; }

}  // namespace

std::vector<Serializer> standard_serializers() {
  std::vector<Serializer> s;
  s.push_back(make_serializer<AudioFrame>(1, write_audio, read_audio));
  s.push_back(make_serializer<Image>(1, write_image, read_image));
  s.push_back(make_serializer<AngleHistogram>(1, write_histogram, read_histogram));
  s.push_back(make_serializer<DirectionEstimate>(1, write_direction, read_direction));
  s.push_back(make_serializer<FusedEstimate>(1, write_fused, read_fused));
  s.push_back(make_serializer<TimeDifferences>(1, write_time_differences, read_time_differences));
  s.push_back(make_serializer<Detections>(2, write_detections, read_detections));
  s.push_back(make_serializer<Tracks>(2, write_tracks, read_tracks));
  s.push_back(make_serializer<Pose2D>(1, write_pose, read_pose));
  s.push_back(make_serializer<ParticleSet>(1, write_particles, read_particles));
  s.push_back(make_serializer<Flag>(1, write_flag, read_flag));
  s.push_back(make_serializer<HeadCommand>(1, write_head, read_head));
  s.push_back(make_serializer<BaseVelocity>(1, write_base, read_base));
  s.push_back(make_serializer<Event>(1, write_event, read_event));
  return s;
}

}  // namespace percept
