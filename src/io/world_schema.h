#pragma once
// The world file's schema (internal to io): every key of every map, each named once here. The
// scalar settings of a section are a table of fields (key -> member of the section's struct,
// type and range); keys whose values need more than a typed read (lists, nested maps, names and
// cross-checks) are `by_hand` entries the loader reads itself. The order of a table is the order
// of the "expected one of" list in an unknown-key error.
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "io/yaml_schema.h"
#include "model/world.h"

namespace formsim::io::schema {

template <class S>
struct Field {
  std::string_view key;
  // std::monostate: read by the loader itself.
  std::variant<std::monostate, double S::*, int S::*, bool S::*, Vec2 S::*, Vec3 S::*> member;
  yaml::Range range = yaml::Range::any();  // for vectors: of each element
  bool degrees = false;                    // the file holds degrees, the member radians
};

template <class S>
Field<S> number(std::string_view key, double S::*m, yaml::Range r = yaml::Range::any()) {
  return {key, m, r, false};
}
template <class S>
Field<S> degrees(std::string_view key, double S::*m, yaml::Range r_deg = yaml::Range::any()) {
  return {key, m, r_deg, true};
}
template <class S>
Field<S> integer(std::string_view key, int S::*m, yaml::Range r = yaml::Range::any()) {
  return {key, m, r, false};
}
template <class S>
Field<S> boolean(std::string_view key, bool S::*m) {
  return {key, m, yaml::Range::any(), false};
}
template <class S>
Field<S> vec2(std::string_view key, Vec2 S::*m, yaml::Range each = yaml::Range::any()) {
  return {key, m, each, false};
}
template <class S>
Field<S> vec3(std::string_view key, Vec3 S::*m, yaml::Range each = yaml::Range::any()) {
  return {key, m, each, false};
}
template <class S>
Field<S> by_hand(std::string_view key) {
  return {key, std::monostate{}, yaml::Range::any(), false};
}

template <class S>
std::vector<std::string_view> keys_of(const std::vector<Field<S>>& fields) {
  std::vector<std::string_view> keys;
  for (const auto& f : fields) keys.push_back(f.key);
  return keys;
}

inline std::vector<std::string_view> concat(std::vector<std::string_view> a,
                                            const std::vector<std::string_view>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// One map of a file: its dotted path ("" for the top level, "[]" for the elements of a list) and
// every key it may hold, in the order of an unknown-key error's "expected one of" list.
struct Section {
  std::string path;
  std::vector<std::string_view> keys;
};
// The keys of the section at `path` (none for a path named nowhere).
const std::vector<std::string_view>& keys_in(const std::vector<Section>& sections,
                                             std::string_view path);
// Every key of `sections` as a dotted path from the top level, in order.
std::vector<std::string> dotted_keys(const std::vector<Section>& sections);

// The keys of `fields` that are present in `v` but invalid (reported already).
class ReadResult {
 public:
  bool ok(std::string_view key) const;  // absent, or present and valid
  void fail(std::string_view key) { failed_.push_back(key); }

 private:
  std::vector<std::string_view> failed_;
};

// Reads every table entry of `fields` present in `v` into `out` (absent keys keep its defaults).
template <class S>
ReadResult read_fields(const yaml::MapView& v, const std::vector<Field<S>>& fields, S& out) {
  ReadResult result;
  for (const auto& f : fields) {
    if (!v.has(f.key)) continue;
    bool ok = true;
    if (auto m = std::get_if<double S::*>(&f.member))
      ok = f.degrees ? v.degrees(f.key, out.**m, f.range) : v.number(f.key, out.**m, f.range);
    else if (auto mi = std::get_if<int S::*>(&f.member))
      ok = v.integer(f.key, out.**mi, f.range);
    else if (auto mb = std::get_if<bool S::*>(&f.member))
      ok = v.boolean(f.key, out.**mb);
    else if (auto m2 = std::get_if<Vec2 S::*>(&f.member))
      ok = v.vec2(f.key, out.**m2, f.range);
    else if (auto m3 = std::get_if<Vec3 S::*>(&f.member))
      ok = v.vec3(f.key, out.**m3, f.range);
    if (!ok) result.fail(f.key);
  }
  return result;
}

// The tables, one per section struct.
const std::vector<Field<model::PhysicsSpec>>& physics_fields();
const std::vector<Field<model::DurationSpec>>& duration_fields();
const std::vector<Field<model::FloorSpec>>& floor_fields();
const std::vector<Field<model::AmbientLight>>& ambient_fields();
const std::vector<Field<model::PointLight>>& point_light_fields();
const std::vector<Field<model::DirectionalLight>>& directional_light_fields();
const std::vector<Field<model::CameraSpec>>& camera_fields();
// The camera's pan unit: its limits are keys of `camera`, its servo keys of `camera.ptz`.
const std::vector<Field<PtzDef>>& pan_limit_fields();
const std::vector<Field<PtzDef>>& ptz_fields();
const std::vector<Field<CameraEffects>>& effects_fields();
const std::vector<Field<LensDistortion>>& distortion_fields();
const std::vector<Field<AutoExposure>>& auto_exposure_fields();
const std::vector<Field<RollingShutter>>& rolling_shutter_fields();
const std::vector<Field<model::LaserSpec>>& laser_fields();
const std::vector<Field<model::SonarSpec>>& sonar_fields();
const std::vector<Field<model::OdometrySpec>>& odometry_fields();
const std::vector<Field<ControllerDef>>& controller_fields();
const std::vector<Field<RegainDef>>& regain_fields();
const std::vector<Field<RadioParams>>& radio_fields();
const std::vector<Field<model::EvaluationSpec>>& evaluation_fields();
const std::vector<Field<OracleParams>>& oracle_fields();
const std::vector<Field<BlobDetectorParams>>& detector_fields();
const std::vector<Field<model::MarkerAppearance>>& marker_fields();

// The keys of a map read by hand, by its dotted path ("[]" for the elements of a list, as in
// world_keys()); a path named nowhere has no keys.
const std::vector<std::string_view>& keys_at(std::string_view path);

// The maps whose keys are robot ids ("controller.robots"); their elements' keys are at
// "<path>.<id>" ("controller.robots.<id>").
const std::vector<std::string>& id_keyed_maps();

}  // namespace formsim::io::schema
