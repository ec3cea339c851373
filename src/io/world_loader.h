#pragma once
// YAML world files -> validated model::World. Strict like Drake's YAML: unknown keys, wrong types
// and out-of-range values are errors, all reported in one pass as "file:line:col: error: ...".
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "io/input_limits.h"
#include "model/world.h"

namespace formsim::io {

// `overrides` are "dotted.key=value" strings (from --set) applied to the YAML tree before
// validation; a key that names no scalar of the schema is an error. Paths in the file (robot
// model, meshes) are resolved relative to the file's directory. Every file read (world, robot,
// meshes) and the world's sizes are held to `limits`.
std::optional<model::World> load_world(const std::filesystem::path& path,
                                       const std::vector<std::string>& overrides,
                                       Diagnostics& diags, const InputLimits& limits = {});

// Robot description YAML -> model::RobotModel (its visual mesh loaded and the marker geometry
// derived from the mesh part whose role is marker).
std::optional<model::RobotModel> load_robot_model(const std::filesystem::path& path,
                                                  Diagnostics& diags,
                                                  const InputLimits& limits = {});

}  // namespace formsim::io
