// io::load_robot_model and, through it, io::load_mesh (assimp). Input: the robot YAML, then
// optionally kSeparator and a mesh file's text, then optionally kSeparator and an OBJ material
// library. The mesh is written as mesh.ply when its text starts with "ply", else mesh.obj (the
// robot's visual_mesh names one of them; the seeds do), and the library as mesh.mtl. The mesh is
// also loaded on its own, so that mesh bytes reach assimp whatever the YAML says.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "io/mesh_loader.h"
#include "io/world_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace formsim;
  const std::vector<std::string> parts = fuzz::split_parts(data, size);
  const fuzz::Scratch& scratch = fuzz::Scratch::get();
  const std::string mesh = parts.size() > 1 ? parts[1] : std::string();
  const bool ply = mesh.rfind("ply", 0) == 0;
  // Remove the other one, so that a robot naming it does not see an earlier input's mesh.
  std::error_code ec;
  std::filesystem::remove(scratch.dir() / (ply ? "mesh.obj" : "mesh.ply"), ec);
  const auto mesh_path = scratch.write(ply ? "mesh.ply" : "mesh.obj", mesh);
  scratch.write("mesh.mtl", parts.size() > 2 ? parts[2] : std::string());
  const auto robot_path = scratch.write("robot.yaml", parts[0]);

  Diagnostics diags;
  const auto robot = io::load_robot_model(robot_path, diags);
  if (robot.has_value() == !diags.ok()) __builtin_trap();
  Diagnostics mesh_diags;
  const auto m = io::load_mesh(mesh_path, mesh_diags);
  if (m.has_value() == !mesh_diags.ok()) __builtin_trap();
  (void)diags.format_all();
  return 0;
}
