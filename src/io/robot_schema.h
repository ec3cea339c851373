#pragma once
// The robot file's schema (internal to io), in the form of the world file's (io/world_schema.h):
// every key of every map named once, the scalar settings as tables of fields into
// model::RobotModel, the rest (`name`, the meshes, the sonar ring) read by hand.
#include <string_view>
#include <vector>

#include "io/world_schema.h"
#include "model/robot_model.h"

namespace formsim::io::schema {

const std::vector<Field<model::RobotModel>>& robot_chassis_fields();
const std::vector<Field<model::RobotModel>>& robot_wheels_fields();
const std::vector<Field<model::RobotModel>>& robot_caster_fields();
const std::vector<Field<model::RobotModel>>& robot_limits_fields();
const std::vector<Field<model::RobotModel>>& robot_sensors_fields();
const std::vector<Field<model::RobotModel>>& robot_sonar_fields();
const std::vector<Field<model::RobotModel>>& robot_far_visual_fields();
const std::vector<Field<model::RobotModel::Sonar>>& robot_sonar_ring_fields();

// The keys of a robot-file map by its dotted path ("" for the top level, "sonar.ring[]" for the
// elements of the ring); a path named nowhere has no keys.
const std::vector<std::string_view>& robot_keys_at(std::string_view path);

}  // namespace formsim::io::schema
