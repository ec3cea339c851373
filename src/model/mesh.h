#pragma once
// Triangle meshes as loaded from disk, in the frame of the body that carries them (metres).
#include <cstdint>
#include <string>
#include <vector>

#include "core/math.h"

namespace formsim::model {

// What a part of a robot's visual mesh is; the renderer treats some roles specially.
enum class PartRole {
  body,    // rigid with the chassis
  ptz,     // the camera head: rotates with the pan angle about the camera mount's vertical axis
  marker,  // the colour marker: its albedo is replaced by the robot's id colour
};

struct MeshPart {
  std::string name;  // the mesh/group name from the file
  PartRole role = PartRole::body;
  std::vector<Vec3f> positions_m;
  std::vector<Vec3f> normals;          // one per position, unit length
  std::vector<std::uint32_t> indices;  // triangles
  Vec3 albedo{0.7, 0.7, 0.7};          // linear RGB in [0, 1]
  double specular = 0.1;               // specular strength in [0, 1]
  double shininess = 16.0;             // Phong exponent

  std::size_t triangle_count() const { return indices.size() / 3; }
};

struct Mesh {
  std::vector<MeshPart> parts;

  std::size_t triangle_count() const {
    std::size_t n = 0;
    for (const auto& p : parts) n += p.triangle_count();
    return n;
  }
};

}  // namespace formsim::model
