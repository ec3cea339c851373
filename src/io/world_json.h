#pragma once
// world.json: what a run's figures need of its compiled world (the floor, the obstacles'
// footprints, the robot's size, the desired distance and Definition 1's tolerances), written by
// `formsim run` beside its other outputs (docs/architecture.md, the output contract).
#include <filesystem>
#include <string>

#include "model/world.h"

namespace formsim::io {

std::string world_json(const model::World& world);

// Writes dir/world.json atomically. Throws formsim::Error.
void write_world_json(const std::filesystem::path& dir, const model::World& world);

}  // namespace formsim::io
