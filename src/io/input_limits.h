#pragma once
// Resource limits on inputs, so that a hostile or mistaken file fails with an error instead of
// exhausting memory or time (docs/world-format.md, "Limits"). Each is a documented constant; an
// error past one names it and the flag that lifts them all (`formsim run --no-limits`).
#include <cstddef>
#include <cstdint>
#include <limits>

namespace formsim::io {

struct InputLimits {
  std::uintmax_t yaml_file_bytes = 16u << 20;   // a world, robot or sweep file
  std::uintmax_t mesh_file_bytes = 256u << 20;  // a mesh file
  // Nodes of one YAML document as walked, an alias counted at every use (a "billion laughs"
  // document of a few hundred bytes expands to billions).
  std::size_t yaml_nodes = 1'000'000;
  std::size_t mesh_vertices = 2'000'000;  // over all parts of one mesh
  std::size_t mesh_triangles = 4'000'000;
  int laser_beams = 100'000;
  int solver_iterations = 10'000;
  double physics_steps = 1e8;  // duration.max_sim_s x physics.step_hz

  // No limit at all (--no-limits).
  static InputLimits none();
};

inline InputLimits InputLimits::none() {
  InputLimits l;
  l.yaml_file_bytes = l.mesh_file_bytes = UINTMAX_MAX;
  l.yaml_nodes = l.mesh_vertices = l.mesh_triangles = SIZE_MAX;
  l.laser_beams = l.solver_iterations = INT32_MAX;
  l.physics_steps = 1e300;
  return l;
}

// Ends an error past a limit: "(formsim run --no-limits lifts the limits)".
inline constexpr const char* kLiftLimits = " (formsim run --no-limits lifts the limits)";

}  // namespace formsim::io
