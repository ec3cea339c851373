#pragma once
// Mesh files (OBJ, glTF, anything assimp reads) -> model::Mesh, one part per assimp mesh, with
// smooth or flat normals as the file has them and albedo from the material's diffuse colour.
#include <filesystem>
#include <optional>

#include "core/diagnostics.h"
#include "io/input_limits.h"
#include "model/mesh.h"

namespace formsim::io {

// A part's role comes from its name: "marker*" -> marker, "ptz*" -> ptz, else body.
// The file's size, vertices and triangles are held to `limits`.
std::optional<model::Mesh> load_mesh(const std::filesystem::path& path, Diagnostics& diags,
                                     const InputLimits& limits = {});

}  // namespace formsim::io
