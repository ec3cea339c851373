#pragma once
// The keys a world file and a robot file may hold, for tools and for the test that keeps
// docs/world-format.md in step with the loaders.
#include <string>
#include <vector>

namespace formsim::io {

// Every key io::load_world accepts, as a dotted path from the top level, "[]" standing for the
// elements of a list ("obstacles[].box.pose.yaw_deg"), in schema order.
std::vector<std::string> world_keys();
// Every key io::load_robot_model accepts, in the same form ("sonar.ring[].yaw_deg").
std::vector<std::string> robot_keys();

}  // namespace formsim::io
