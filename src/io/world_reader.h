#pragma once
// The world file reader shared by the loader's source files (world_loader.cc: the scene and the
// robots; world_events_reader.cc: formations and events). Private to io: not installed, not
// included outside src/io.
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/diagnostics.h"
#include "io/world_schema.h"
#include "io/yaml_schema.h"
#include "model/world.h"

namespace formsim::io::detail {

using schema::keys_at;
using schema::read_fields;
using yaml::MapView;
using yaml::Node;
using yaml::Range;

inline std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

inline std::string idx_path(const std::string& parent, std::size_t i) {
  return yaml::join_path(parent, std::to_string(i));
}

// The location of `key` in `v` when present, else of the map, else `fallback`.
inline SourceLocation loc_in(const MapView& v, std::string_view key,
                             const SourceLocation& fallback) {
  if (v.has(key)) return v.get(key)->loc;
  if (v.valid()) return v.loc();
  return fallback;
}

// pose_parent: the schema path of `parent` ("obstacles[].box").
inline void read_pose(const MapView& parent, const std::string& pose_parent, Pose2& out) {
  const MapView p = parent.map("pose", keys_at(yaml::join_path(pose_parent, "pose")));
  p.number("x", out.x_m);
  p.number("y", out.y_m);
  if (p.degrees("yaw_deg", out.yaw_rad)) out.yaw_rad = wrap_angle_rad(out.yaw_rad);
}

struct WorldReader {
  std::filesystem::path dir;
  Diagnostics& d;
  // Filled while reading, used by later sections (events).
  std::map<int, SourceLocation> robot_ids;   // id -> where it was given
  bool robots_ok = false;                    // the robots section had no error
  std::set<int> added_ids;                   // robots that events add
  std::vector<std::string> formation_names;  // built-ins and valid custom names
  InputLimits limits;
  // Robot-sized boxes (obstacles[].box.footprint_robot_sizes): obstacle index -> length and
  // width in robot-sizes, resolved once the robot model is read.
  std::vector<std::pair<std::size_t, Vec2>> robot_sized_boxes;

  std::filesystem::path resolve(const std::string& rel) const {
    return (dir / rel).lexically_normal();
  }

  void lights(const MapView& top, model::LightsSpec& out);

  // Intrinsics overrides, the pan unit and the camera corruption model (camera.effects).
  void camera_optics(const MapView& cam, model::CameraSpec& c);

  void obstacles(const MapView& top, std::vector<model::Obstacle>& out);

  void robot_model(const MapView& top, model::RobotModel& out);

  // Records `id` as given at `at`; a repeat is reported there ("duplicate robot id 2 (first at
  // 4:12)") and returns false.
  bool claim_id(std::map<int, SourceLocation>& ids, int id, const SourceLocation& at);

  // One robot with its own start: {id, pose, heading_random_deg} (robots.list, events' add).
  // Returns whether a valid id was read.
  // schema_path: "robots.list[]" or "events[].add".
  bool robot_start(const MapView& e, const std::string& schema_path, model::RobotStart& s);

  void robots(const MapView& top, std::vector<model::RobotStart>& out);

  void formation(const MapView& top, model::FormationSpec& out);

  // remove: an id, `conductor`, `peripheral:K`, or a list of those. `known` holds the ids that
  // may be named (the world's robots and those added by earlier events).
  void remove_targets(const Node& n, const std::string& path,
                      const std::map<int, SourceLocation>& known,
                      std::vector<model::RemoveTarget>& out);

  void events(const MapView& top, std::vector<model::WorldEvent>& out);
  bool fault(const MapView& f, const std::map<int, SourceLocation>& known, model::FaultSpec& out);
  bool robot_id_list(const Node& n, const std::string& path, bool scalar_ok,
                     const std::map<int, SourceLocation>& known, std::vector<int>& out);

  // `section.robots` (controller or detector): robot id -> a plugin (`plugin`: a shared library;
  // `python`: a Python file, controllers only) and its `params`, the files resolved and checked.
  void plugins(const MapView& section, bool python_ok, std::map<int, model::PluginRef>& out);

  void read(const Node& root, model::World& w);

  // The resource limits on the world's sizes (laser beams, solver iterations, physics steps).
  void check_limits(const Node& root, const model::World& w);
};

}  // namespace formsim::io::detail
