#include "record/recording.h"

#include <bit>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "formsim/error.h"
#include "vision/png_codec.h"

namespace formsim::record {

static_assert(std::endian::native == std::endian::little, "the format is little-endian");

namespace {

constexpr char kMagic[12] = {'F', 'O', 'R', 'M', 'S', 'I', 'M', '-', 'R', 'E', 'C', '\n'};
constexpr char kChunkRobot = 'A', kChunkTick = 'T', kChunkEnd = 'E';
constexpr std::uint8_t kFrameNone = 0, kFrameRepeat = 1, kFramePng = 2;
constexpr int kMaxFrameSidePx = 8192;

// ---- writing ----

class Out {
 public:
  void u8(std::uint8_t v) { s_.push_back(static_cast<char>(v)); }
  void boolean(bool v) { u8(v ? 1 : 0); }
  void u32(std::uint32_t v) { raw(&v, sizeof v); }
  void i32(std::int32_t v) { raw(&v, sizeof v); }
  void u64(std::uint64_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }  // the exact bits
  void count(std::size_t n) {
    if (n > std::numeric_limits<std::uint32_t>::max()) throw Error("recording: too many items");
    u32(static_cast<std::uint32_t>(n));
  }
  void str(const std::string& v) {
    count(v.size());
    s_.append(v);
  }
  void f64s(const std::vector<double>& v) {
    count(v.size());
    for (double x : v) f64(x);
  }
  void i32s(const std::vector<int>& v) {
    count(v.size());
    for (int x : v) i32(x);
  }
  void opt_f64(const std::optional<double>& v) {
    boolean(v.has_value());
    if (v) f64(*v);
  }
  void opt_str(const std::optional<std::string>& v) {
    boolean(v.has_value());
    if (v) str(*v);
  }
  std::string& bytes() { return s_; }

 private:
  void raw(const void* p, std::size_t n) { s_.append(static_cast<const char*>(p), n); }
  std::string s_;
};

void put_geometry(Out& o, const RobotGeometry& g) {
  for (double v : {g.camera_mount_x_m, g.camera_mount_y_m, g.laser_mount_x_m, g.laser_mount_y_m,
                   g.marker_x_m, g.marker_y_m, g.marker_radius_m, g.chassis_center_x_m,
                   g.chassis_center_y_m, g.chassis_half_length_m, g.chassis_half_width_m})
    o.f64(v);
  o.f64s(g.sonar_yaw_rad);
}

void put_command(Out& o, const Command& c) {
  o.f64(c.tspeed_m_s);
  o.f64(c.rspeed_rad_s);
  o.f64(c.pan_target_rad);
  o.opt_f64(c.pan_rate_rad_s);
  o.i32s(c.watch_ids);
  o.boolean(c.outbox.heartbeat);
  o.boolean(c.outbox.conductor.has_value());
  if (c.outbox.conductor) {
    o.i32(c.outbox.conductor->from_id);
    o.str(c.outbox.conductor->formation);
  }
  o.boolean(c.outbox.obstacle.has_value());
  if (c.outbox.obstacle) {
    o.i32(c.outbox.obstacle->from_id);
    o.i32(c.outbox.obstacle->turn_sign);
  }
}

void put_telemetry(Out& o, const Telemetry& t) {
  o.boolean(t.conductor);
  o.i32(t.friend_id);
  o.f64(t.camangle_rad);
  o.i32s(t.watch_ids);
  o.boolean(t.obstacle_ahead);
  o.f64(t.aheadbuffer_m);
  o.boolean(t.friend_seen);
  o.f64(t.friend_range_m);
  o.f64(t.friend_bearing_rad);
}

// The frame's pixels, packed (no row padding).
std::vector<std::uint8_t> packed_rgba(const ImageView& im) {
  const std::size_t row = static_cast<std::size_t>(im.width_px) * 4;
  std::vector<std::uint8_t> out(row * static_cast<std::size_t>(im.height_px));
  for (int y = 0; y < im.height_px; ++y)
    std::memcpy(out.data() + row * static_cast<std::size_t>(y),
                im.rgba + static_cast<std::ptrdiff_t>(y) * im.stride_bytes, row);
  return out;
}

}  // namespace

RecordingWriter::RecordingWriter(const std::filesystem::path& path, const RecordingHeader& header)
    : out_(path) {
  nlohmann::json j;
  j["world"] = header.world_path;
  j["world_sha256"] = header.world_sha256;
  j["overrides"] = header.overrides;
  j["seed"] = header.seed;
  Out o;
  o.bytes().append(kMagic, sizeof kMagic);
  o.u32(kFormatVersion);
  // Paths and overrides are the user's bytes: replace what is no UTF-8 rather than fail.
  o.str(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  out_.append(o.bytes());
}

void RecordingWriter::put_chunk(char type, const std::string& payload) {
  if (!error_.empty()) throw Error(error_);
  Out o;
  o.u8(static_cast<std::uint8_t>(type));
  o.u64(payload.size());
  try {
    out_.append(o.bytes());
    out_.append(payload);
  } catch (const Error& e) {
    error_ = e.what();  // a chunk cut short: nothing after it could be read
    throw;
  }
}

void RecordingWriter::add_robot(const RobotAdded& robot) {
  Out o;
  o.i32(robot.id);
  o.f64(robot.t_s);
  put_geometry(o, robot.geometry);
  put_chunk(kChunkRobot, o.bytes());
  last_frame_rgba_.erase(robot.id);
}

void RecordingWriter::add_tick(const Tick& tick) {
  Out o;
  o.f64(tick.t_s);
  o.count(tick.robots.size());
  for (const RobotStep& r : tick.robots) {
    const Observation& ob = r.observation;
    o.i32(ob.robot_id);
    o.boolean(r.external);
    o.f64(ob.t_s);
    o.boolean(ob.camera_fresh);
    o.count(ob.blobs.size());
    for (const Blob& b : ob.blobs) {
      o.i32(b.color_id);
      o.f64(b.cx_px);
      o.f64(b.cy_px);
      o.f64(b.area_px);
      o.i32(b.left_px);
      o.i32(b.top_px);
      o.i32(b.right_px);
      o.i32(b.bottom_px);
    }
    const CameraIntrinsics& k = ob.camera;
    o.f64(k.fx_px);
    o.f64(k.cx_px);
    o.i32(k.width_px);
    o.f64(k.fy_px);
    o.f64(k.cy_px);
    o.i32(k.height_px);
    if (ob.image.empty()) {
      o.u8(kFrameNone);
    } else {
      std::vector<std::uint8_t> rgba = packed_rgba(ob.image);
      auto& last = last_frame_rgba_[ob.robot_id];
      if (rgba == last) {
        o.u8(kFrameRepeat);
      } else {
        o.u8(kFramePng);
        o.i32(ob.image.width_px);
        o.i32(ob.image.height_px);
        o.str(vision::encode_png_rgba(rgba.data(), ob.image.width_px, ob.image.height_px));
        last = std::move(rgba);
      }
    }
    o.f64(ob.image_t_s);
    o.f64(ob.pan_rad);
    o.f64s(ob.laser_ranges_m);
    o.f64(ob.laser_fov_rad);
    o.f64(ob.laser_range_max_m);
    o.f64s(ob.sonar_ranges_m);
    o.f64(ob.odometry.x_m);
    o.f64(ob.odometry.y_m);
    o.f64(ob.odometry.yaw_rad);
    o.count(ob.inbox.heartbeats.size());
    for (const Heartbeat& h : ob.inbox.heartbeats) o.i32(h.from_id);
    o.count(ob.inbox.conductor.size());
    for (const ConductorMessage& m : ob.inbox.conductor) {
      o.i32(m.from_id);
      o.str(m.formation);
    }
    o.count(ob.inbox.obstacles.size());
    for (const ObstacleMessage& m : ob.inbox.obstacles) {
      o.i32(m.from_id);
      o.i32(m.turn_sign);
    }
    o.opt_str(ob.orders.switch_to);
    o.opt_f64(ob.orders.conductor_speed_m_s);
    put_command(o, r.command);
    put_telemetry(o, r.telemetry);
    ++steps_;
  }
  put_chunk(kChunkTick, o.bytes());
  ++ticks_;
}

void RecordingWriter::finish() {
  Out o;
  o.u64(ticks_);
  o.u64(steps_);
  put_chunk(kChunkEnd, o.bytes());  // throws if an earlier chunk failed
  out_.commit();
}

// ---- reading ----

namespace {

class In {
 public:
  In(const std::string& bytes, const std::string& name, std::size_t begin, std::size_t end)
      : b_(bytes), name_(name), at_(begin), end_(end) {}
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(name_ + ": error: " + what + " at byte " + std::to_string(at_));
  }
  std::size_t at() const { return at_; }
  std::size_t left() const { return end_ - at_; }
  void need(std::size_t n) const {
    if (left() < n) fail("the recording ends early (truncated?)");
  }
  std::uint8_t u8() {
    need(1);
    return static_cast<std::uint8_t>(b_[at_++]);
  }
  bool boolean() {
    const std::uint8_t v = u8();
    if (v > 1) fail("a flag is neither 0 nor 1");
    return v == 1;
  }
  template <typename T>
  T raw() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, b_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::uint32_t u32() { return raw<std::uint32_t>(); }
  std::int32_t i32() { return raw<std::int32_t>(); }
  std::uint64_t u64() { return raw<std::uint64_t>(); }
  double f64() { return raw<double>(); }
  // A count of items of at least `item_bytes` each: never more than the bytes left could hold.
  std::size_t count(std::size_t item_bytes) {
    const std::size_t n = u32();
    if (n > left() / item_bytes) fail("a count of " + std::to_string(n) + " runs past the end");
    return n;
  }
  std::string str() {
    const std::size_t n = count(1);
    std::string s = b_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::vector<double> f64s() {
    std::vector<double> v(count(8));
    for (double& x : v) x = f64();
    return v;
  }
  std::vector<int> i32s() {
    std::vector<int> v(count(4));
    for (int& x : v) x = i32();
    return v;
  }
  std::optional<double> opt_f64() {
    if (!boolean()) return std::nullopt;
    return f64();
  }
  std::optional<std::string> opt_str() {
    if (!boolean()) return std::nullopt;
    return str();
  }
  const char* here() const { return b_.data() + at_; }
  void skip(std::size_t n) {
    need(n);
    at_ += n;
  }

 private:
  const std::string& b_;
  const std::string& name_;
  std::size_t at_;
  std::size_t end_;
};

RobotGeometry get_geometry(In& in) {
  RobotGeometry g;
  for (double* v :
       {&g.camera_mount_x_m, &g.camera_mount_y_m, &g.laser_mount_x_m, &g.laser_mount_y_m,
        &g.marker_x_m, &g.marker_y_m, &g.marker_radius_m, &g.chassis_center_x_m,
        &g.chassis_center_y_m, &g.chassis_half_length_m, &g.chassis_half_width_m})
    *v = in.f64();
  g.sonar_yaw_rad = in.f64s();
  return g;
}

Command get_command(In& in) {
  Command c;
  c.tspeed_m_s = in.f64();
  c.rspeed_rad_s = in.f64();
  c.pan_target_rad = in.f64();
  c.pan_rate_rad_s = in.opt_f64();
  c.watch_ids = in.i32s();
  c.outbox.heartbeat = in.boolean();
  if (in.boolean()) {
    ConductorMessage m;
    m.from_id = in.i32();
    m.formation = in.str();
    c.outbox.conductor = std::move(m);
  }
  if (in.boolean()) {
    ObstacleMessage m;
    m.from_id = in.i32();
    m.turn_sign = in.i32();
    c.outbox.obstacle = m;
  }
  return c;
}

Telemetry get_telemetry(In& in) {
  Telemetry t;
  t.conductor = in.boolean();
  t.friend_id = in.i32();
  t.camangle_rad = in.f64();
  t.watch_ids = in.i32s();
  t.obstacle_ahead = in.boolean();
  t.aheadbuffer_m = in.f64();
  t.friend_seen = in.boolean();
  t.friend_range_m = in.f64();
  t.friend_bearing_rad = in.f64();
  return t;
}

struct Frame {
  std::shared_ptr<std::vector<std::uint8_t>> rgba;
  int width_px = 0, height_px = 0;
};

Frame decode_png(In& in) {
  Frame f;
  f.width_px = in.i32();
  f.height_px = in.i32();
  if (f.width_px <= 0 || f.height_px <= 0 || f.width_px > kMaxFrameSidePx ||
      f.height_px > kMaxFrameSidePx)
    in.fail("a frame of " + std::to_string(f.width_px) + " x " + std::to_string(f.height_px) +
            " px");
  const std::size_t n = in.count(1);
  auto decoded = vision::decode_png_rgba(in.here(), n, f.width_px, f.height_px);
  if (!decoded)
    in.fail("a frame that is not a " + std::to_string(f.width_px) + " x " +
            std::to_string(f.height_px) + " RGBA PNG");
  in.skip(n);
  f.rgba = std::make_shared<std::vector<std::uint8_t>>(std::move(*decoded));
  return f;
}

Tick get_tick(In& in, std::map<int, Frame>& last_frame, const std::map<int, RobotGeometry>& added) {
  Tick t;
  t.t_s = in.f64();
  const std::size_t n = in.count(1);
  for (std::size_t i = 0; i < n; ++i) {
    RobotStep r;
    Observation& ob = r.observation;
    ob.robot_id = in.i32();
    const auto geometry = added.find(ob.robot_id);
    if (geometry == added.end())
      in.fail("a step of robot " + std::to_string(ob.robot_id) + ", which was never added");
    ob.geometry = geometry->second;  // stored once, in the robot's chunk
    r.external = in.boolean();
    ob.t_s = in.f64();
    ob.camera_fresh = in.boolean();
    ob.blobs.resize(in.count(4 * 5 + 8 * 3));
    for (Blob& b : ob.blobs) {
      b.color_id = in.i32();
      b.cx_px = in.f64();
      b.cy_px = in.f64();
      b.area_px = in.f64();
      b.left_px = in.i32();
      b.top_px = in.i32();
      b.right_px = in.i32();
      b.bottom_px = in.i32();
    }
    CameraIntrinsics& k = ob.camera;
    k.fx_px = in.f64();
    k.cx_px = in.f64();
    k.width_px = in.i32();
    k.fy_px = in.f64();
    k.cy_px = in.f64();
    k.height_px = in.i32();
    const std::uint8_t frame = in.u8();
    if (frame == kFramePng) {
      last_frame[ob.robot_id] = decode_png(in);
    } else if (frame == kFrameRepeat) {
      if (!last_frame.count(ob.robot_id)) in.fail("a repeated frame with none before it");
    } else if (frame != kFrameNone) {
      in.fail("an unknown frame kind " + std::to_string(frame));
    }
    if (frame != kFrameNone) {
      const Frame& f = last_frame[ob.robot_id];
      ob.image = {f.rgba->data(), f.width_px, f.height_px, f.width_px * 4, f.rgba};
    }
    ob.image_t_s = in.f64();
    ob.pan_rad = in.f64();
    ob.laser_ranges_m = in.f64s();
    ob.laser_fov_rad = in.f64();
    ob.laser_range_max_m = in.f64();
    ob.sonar_ranges_m = in.f64s();
    ob.odometry.x_m = in.f64();
    ob.odometry.y_m = in.f64();
    ob.odometry.yaw_rad = in.f64();
    ob.inbox.heartbeats.resize(in.count(4));
    for (Heartbeat& h : ob.inbox.heartbeats) h.from_id = in.i32();
    ob.inbox.conductor.resize(in.count(8));
    for (ConductorMessage& m : ob.inbox.conductor) {
      m.from_id = in.i32();
      m.formation = in.str();
    }
    ob.inbox.obstacles.resize(in.count(8));
    for (ObstacleMessage& m : ob.inbox.obstacles) {
      m.from_id = in.i32();
      m.turn_sign = in.i32();
    }
    ob.orders.switch_to = in.opt_str();
    ob.orders.conductor_speed_m_s = in.opt_f64();
    r.command = get_command(in);
    r.telemetry = get_telemetry(in);
    t.robots.push_back(std::move(r));
  }
  return t;
}

}  // namespace

Recording parse_recording(const std::string& bytes, const std::string& name) {
  In in(bytes, name, 0, bytes.size());
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    in.fail("not a formsim recording (it does not start with FORMSIM-REC)");
  in.skip(sizeof kMagic);
  const std::uint32_t version = in.u32();
  if (version != kFormatVersion)
    in.fail("a recording of format version " + std::to_string(version) + "; this formsim reads " +
            std::to_string(kFormatVersion));
  Recording rec;
  {
    const std::string text = in.str();
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (!j.is_object() || !j.contains("world") || !j["world"].is_string() ||
        !j.contains("world_sha256") || !j["world_sha256"].is_string() || !j.contains("overrides") ||
        !j["overrides"].is_array() || !j.contains("seed") || !j["seed"].is_number_unsigned())
      in.fail("a header that is not the JSON object of world, world_sha256, overrides, seed");
    rec.header.world_path = j["world"];
    rec.header.world_sha256 = j["world_sha256"];
    rec.header.seed = j["seed"];
    for (const auto& o : j["overrides"]) {
      if (!o.is_string()) in.fail("an override that is not a string");
      rec.header.overrides.push_back(o);
    }
  }
  std::map<int, Frame> last_frame;
  std::map<int, RobotGeometry> added;
  bool ended = false;
  while (in.left() > 0) {
    if (ended) in.fail("bytes after the end chunk");
    const char type = static_cast<char>(in.u8());
    const std::uint64_t size = in.u64();
    if (size > in.left())
      in.fail("a chunk of " + std::to_string(size) + " bytes runs past the end");
    const std::size_t begin = in.at();
    In chunk(bytes, name, begin, begin + static_cast<std::size_t>(size));
    Recording::Entry e;
    if (type == kChunkRobot) {
      e.added.id = chunk.i32();
      e.added.t_s = chunk.f64();
      e.added.geometry = get_geometry(chunk);
      added[e.added.id] = e.added.geometry;
      last_frame.erase(e.added.id);
      rec.entries.push_back(std::move(e));
    } else if (type == kChunkTick) {
      e.is_tick = true;
      e.tick = get_tick(chunk, last_frame, added);
      rec.steps += e.tick.robots.size();
      ++rec.ticks;
      rec.entries.push_back(std::move(e));
    } else if (type == kChunkEnd) {
      const std::uint64_t ticks = chunk.u64(), steps = chunk.u64();
      if (ticks != rec.ticks || steps != rec.steps)
        chunk.fail("the end chunk counts " + std::to_string(ticks) + " ticks and " +
                   std::to_string(steps) + " steps, the file holds " + std::to_string(rec.ticks) +
                   " and " + std::to_string(rec.steps));
      ended = true;
    } else {
      in.fail(std::string("an unknown chunk type ") + std::to_string(static_cast<int>(type)));
    }
    if (chunk.left() != 0) chunk.fail("a chunk longer than what it holds");
    in.skip(static_cast<std::size_t>(size));
  }
  if (!ended) in.fail("the recording has no end chunk (was the run interrupted?)");
  return rec;
}

Recording read_recording(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path.string() + ": error: not a regular file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path.string() + ": error: cannot open it");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_recording(ss.str(), path.string());
}

}  // namespace formsim::record
