#include "io/mesh_loader.h"

#include <assimp/material.h>
#include <assimp/mesh.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/MemoryIOWrapper.h>
#include <algorithm>
#include <assimp/IOSystem.hpp>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "io/yaml_schema.h"

namespace formsim::io {
namespace {

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

model::PartRole role_from_name(std::string_view name) {
  if (starts_with(name, "marker")) return model::PartRole::marker;
  if (starts_with(name, "ptz")) return model::PartRole::ptz;
  return model::PartRole::body;
}

double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

void read_material(const aiMaterial* mat, model::MeshPart& part) {
  if (!mat) return;
  aiColor3D diffuse;
  if (mat->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS)
    part.albedo = Vec3(clamp01(diffuse.r), clamp01(diffuse.g), clamp01(diffuse.b));
  aiColor3D specular;
  if (mat->Get(AI_MATKEY_COLOR_SPECULAR, specular) == AI_SUCCESS)
    part.specular = clamp01(std::max({specular.r, specular.g, specular.b}));
  float shininess = 0.0f;
  if (mat->Get(AI_MATKEY_SHININESS, shininess) == AI_SUCCESS && shininess > 0.0f)
    part.shininess = shininess;
}

std::string material_name(const aiMaterial* mat) {
  aiString name;
  if (mat && mat->Get(AI_MATKEY_NAME, name) == AI_SUCCESS) return name.C_Str();
  return {};
}

struct Walker {
  const aiScene* scene;
  model::Mesh mesh;

  void node(const aiNode* n, const aiMatrix4x4& parent) {
    const aiMatrix4x4 X = parent * n->mTransformation;
    aiMatrix3x3 N(X);  // normals: inverse transpose of the linear part
    N.Inverse().Transpose();
    const bool is_root = n == scene->mRootNode;
    for (unsigned i = 0; i < n->mNumMeshes; ++i)
      add(scene->mMeshes[n->mMeshes[i]], is_root ? std::string_view() : n->mName.C_Str(), X, N);
    for (unsigned i = 0; i < n->mNumChildren; ++i) node(n->mChildren[i], X);
  }

  void add(const aiMesh* m, std::string_view node_name, const aiMatrix4x4& X,
           const aiMatrix3x3& N) {
    const aiMaterial* mat =
        m->mMaterialIndex < scene->mNumMaterials ? scene->mMaterials[m->mMaterialIndex] : nullptr;
    model::MeshPart part;
    // assimp names an OBJ mesh after its o/g group; the second and later materials of one
    // group get the material's name, so the group (node) name also decides the role.
    part.name = m->mName.C_Str();
    if (part.name.empty()) part.name = std::string(node_name);
    if (part.name.empty()) part.name = material_name(mat);
    part.role = role_from_name(part.name);
    if (part.role == model::PartRole::body) part.role = role_from_name(node_name);
    read_material(mat, part);

    part.positions_m.reserve(m->mNumVertices);
    part.normals.reserve(m->mNumVertices);
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const aiVector3D p = X * m->mVertices[v];
      part.positions_m.emplace_back(p.x, p.y, p.z);
      Vec3f nn(0.0f, 0.0f, 1.0f);
      if (m->mNormals) {
        const aiVector3D t = N * m->mNormals[v];
        const Vec3f c(t.x, t.y, t.z);
        const float len = c.norm();
        if (std::isfinite(len) && len > 1e-12f) nn = c / len;
      }
      part.normals.push_back(nn);
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines are not drawn
      part.indices.insert(part.indices.end(), face.mIndices, face.mIndices + 3);
    }
    if (!part.indices.empty()) mesh.parts.push_back(std::move(part));
  }
};

// Vertices and triangles the walk would copy, each mesh counted at every node that uses it.
void count(const aiScene* scene, const aiNode* n, std::size_t& vertices, std::size_t& faces) {
  for (unsigned i = 0; i < n->mNumMeshes; ++i) {
    const aiMesh* m = scene->mMeshes[n->mMeshes[i]];
    vertices += m->mNumVertices;
    faces += m->mNumFaces;
  }
  for (unsigned i = 0; i < n->mNumChildren; ++i) count(scene, n->mChildren[i], vertices, faces);
}

// The blank-separated words of a line.
std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  for (std::size_t at = 0;;) {
    at = line.find_first_not_of(" \t\r", at);
    if (at == std::string_view::npos) return out;
    const std::size_t end = std::min(line.find_first_of(" \t\r", at), line.size());
    out.push_back(line.substr(at, end - at));
    at = end;
  }
}

bool is_ply_scalar_type(std::string_view t) {
  static constexpr std::string_view kTypes[] = {
      "char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
      "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  return std::find(std::begin(kTypes), std::end(kTypes), t) != std::end(kTypes);
}

// What is wrong with a PLY file's header, or nullopt. assimp 5.2 reads a file as PLY when its
// first three bytes are "ply" in any case, and its header reader keeps reading at the end of a
// file forever on a header it does not see end (found by fuzz/robot_mesh_fuzz three times: no
// end_header, "end_headerx", a first line "ply\xff"). So the header is checked here first, line
// by line against PLY's grammar (ply; format ascii|binary_little_endian|binary_big_endian 1.0;
// comment and obj_info lines; element NAME COUNT; property TYPE NAME; property list TYPE TYPE
// NAME; end_header), stricter than assimp's reader, never looser. Only the header is read.
std::optional<std::string> ply_header_problem(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line.size() < 3 ||
      std::tolower(static_cast<unsigned char>(line[0])) != 'p' ||
      std::tolower(static_cast<unsigned char>(line[1])) != 'l' ||
      std::tolower(static_cast<unsigned char>(line[2])) != 'y')
    return std::nullopt;  // not PLY to assimp
  const auto bad = [](int n, const std::string& why) {
    return "line " + std::to_string(n) + " of the PLY header " + why;
  };
  if (words(line) != std::vector<std::string_view>{"ply"}) return bad(1, "is not 'ply'");
  bool format = false;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.find('\0') != std::string::npos) return bad(n, "holds a NUL byte");
    const std::vector<std::string_view> w = words(line);
    const std::string_view key = w.empty() ? std::string_view() : w[0];
    if (key == "end_header" && w.size() == 1 && starts_with(line, key))
      return format ? std::nullopt
                    : std::optional<std::string>("the PLY header has no format line");
    if (key == "comment" || key == "obj_info") continue;
    bool ok = false;
    if (key == "format") {
      ok = !format && w.size() == 3 && w[2] == "1.0" &&
           (w[1] == "ascii" || w[1] == "binary_little_endian" || w[1] == "binary_big_endian");
      format = true;
    } else if (key == "element") {
      ok = w.size() == 3 && w[2].size() <= 10 &&
           w[2].find_first_not_of("0123456789") == std::string_view::npos;
    } else if (key == "property") {
      ok =
          (w.size() == 3 && is_ply_scalar_type(w[1])) ||
          (w.size() == 5 && w[1] == "list" && is_ply_scalar_type(w[2]) && is_ply_scalar_type(w[3]));
    }
    if (!ok) return bad(n, "is not PLY: '" + std::string(line.substr(0, 60)) + "'");
  }
  return "the PLY header has no end_header line";
}

// What is wrong with a text file of an OBJ mesh read as a material library, or nullopt. assimp
// 5.2's MTL parser applies a texture statement (map_*, bump, disp, norm) and an anisotropy one (a
// word starting with 'a') to its current material, which is null before the library's first
// newmtl: it writes through a null pointer (found by fuzz/robot_mesh_fuzz: "map_emissive" first).
// Every text file of an OBJ mesh is checked, the mesh too, since `mtllib` may name any of them.
// Stricter than assimp, never looser: lines are cut at \n, \r and \f (assimp's line ends) and
// read without leading blanks, any case; a newmtl counts only where assimp sees one (it does not
// skip the blanks that begin the file, so a first line " newmtl" is not one).
std::optional<std::string> material_statement_problem(std::string_view text) {
  int line_number = 1;
  for (std::size_t begin = 0; begin <= text.size();) {
    std::size_t end = text.find_first_of("\n\r\f", begin);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view raw = text.substr(begin, end - begin);
    const std::size_t first = raw.find_first_not_of(" \t");
    const std::string_view line = first == std::string_view::npos ? "" : raw.substr(first);
    const std::vector<std::string_view> w = words(line);
    if (!w.empty() && w[0] == "newmtl" && (begin > 0 || first == 0)) return std::nullopt;
    std::string key = w.empty() ? std::string() : std::string(w[0]);
    for (char& c : key) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (starts_with(key, "map_") || starts_with(key, "bump") || starts_with(key, "disp") ||
        starts_with(key, "norm") || starts_with(key, "a"))
      return "line " + std::to_string(line_number) + ": '" + std::string(w[0].substr(0, 40)) +
             "' before the first newmtl (a texture or anisotropy statement needs a material)";
    if (end < text.size() && text[end] == '\n') ++line_number;
    begin = end + 1;
  }
  return std::nullopt;
}

// Every file assimp opens for one mesh (the mesh itself and, for OBJ, its material libraries)
// goes through this, so that each is held to what the mesh file is: a regular file (a FIFO or
// device named by `mtllib` would block or never end) within the size limit, read whole into
// memory by yaml::read_text_file. A text file (OBJ, MTL: every file of an OBJ mesh, whatever its
// library's name) holding a NUL byte is refused: assimp 5.2's OBJ material parser runs past its
// buffer on one and writes through a wild pointer (found by fuzz/robot_mesh_fuzz). A refused file
// is named in refused(), for the error.
class GuardedIOSystem : public Assimp::IOSystem {
 public:
  GuardedIOSystem(const std::filesystem::path& mesh, std::uintmax_t max_bytes)
      : max_bytes_(max_bytes), obj_mesh_(is_text_format(mesh)) {}

  bool Exists(const char* file) const override {
    std::error_code ec;
    return std::filesystem::exists(file, ec);
  }
  char getOsSeparator() const override { return '/'; }

  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (std::strchr(mode, 'w') || std::strchr(mode, 'a')) return nullptr;  // never written
    const std::filesystem::path path(file);
    std::error_code ec;
    // A missing file: assimp's own handling (a material library is optional).
    if (!std::filesystem::exists(path, ec)) return nullptr;
    Diagnostics why;
    std::optional<std::string> text = yaml::read_text_file(path, max_bytes_, why);
    if (!text) {
      refuse(path, why.items().front().message);
      return nullptr;
    }
    if ((obj_mesh_ || is_text_format(path)) && text->find('\0') != std::string::npos) {
      refuse(path, "a text file (OBJ, MTL) with a NUL byte");
      return nullptr;
    }
    if (obj_mesh_ || is_text_format(path)) {
      if (const auto problem = material_statement_problem(*text)) {
        refuse(path, *problem);
        return nullptr;
      }
    }
    auto data = std::make_unique<std::uint8_t[]>(text->size());
    std::memcpy(data.get(), text->data(), text->size());
    return new Assimp::MemoryIOStream(data.release(), text->size(), /*own=*/true);
  }
  void Close(Assimp::IOStream* stream) override { delete stream; }

  const std::string& refused() const { return refused_; }

 private:
  static bool is_text_format(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".obj" || ext == ".mtl";
  }
  void refuse(const std::filesystem::path& path, const std::string& why) {
    if (!refused_.empty()) refused_ += "; ";
    refused_.append("'").append(path.string()).append("': ").append(why);
  }

  std::uintmax_t max_bytes_;
  bool obj_mesh_;  // the mesh is OBJ: the other files it opens are its material libraries
  std::string refused_;
};

}  // namespace

std::optional<model::Mesh> load_mesh(const std::filesystem::path& path, Diagnostics& diags,
                                     const InputLimits& limits) {
  const SourceLocation where{path.string(), 0, 0};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    diags.error(where, std::filesystem::exists(path, ec) ? "cannot load mesh: not a regular file"
                                                         : "cannot load mesh: file not found");
    return std::nullopt;
  }
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > limits.mesh_file_bytes) {
    diags.error(where, "cannot load mesh: the file has " + std::to_string(bytes) +
                           " bytes, more than the limit of " +
                           std::to_string(limits.mesh_file_bytes) + kLiftLimits);
    return std::nullopt;
  }
  if (const auto problem = ply_header_problem(path)) {
    diags.error(where, "cannot load mesh: " + *problem);
    return std::nullopt;
  }
  Assimp::Importer importer;
  auto* files = new GuardedIOSystem(path, limits.mesh_file_bytes);
  importer.SetIOHandler(files);  // the importer owns it
  // ValidateDataStructure runs before the other steps: it rejects a face that indexes past the
  // vertices, which JoinIdenticalVertices would otherwise follow out of bounds. The other steps
  // run only on a scene without empty faces: on one (a PLY whose vertex count is short of its
  // vertex lines reads them as faces of 0 indices), Triangulate's assertion aborts the process
  // (found by fuzz/robot_mesh_fuzz).
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
  if (!files->refused().empty()) {  // also when assimp went on without a material library
    diags.error(where, "cannot load mesh: refused to read " + files->refused());
    return std::nullopt;
  }
  auto failed = [](const aiScene* sc) {
    return !sc || (sc->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !sc->mRootNode;
  };
  if (failed(scene)) {
    diags.error(where, std::string("cannot load mesh: ") + importer.GetErrorString());
    return std::nullopt;
  }
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      if (mesh->mFaces[f].mNumIndices == 0) {
        diags.error(where, "cannot load mesh: a face has no vertices");
        return std::nullopt;
      }
    }
  }
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                       aiProcess_GenSmoothNormals);
  if (failed(scene)) {
    diags.error(where, std::string("cannot load mesh: ") + importer.GetErrorString());
    return std::nullopt;
  }
  std::size_t vertices = 0, faces = 0;
  count(scene, scene->mRootNode, vertices, faces);
  if (vertices > limits.mesh_vertices || faces > limits.mesh_triangles) {
    diags.error(where, "cannot load mesh: " + std::to_string(vertices) + " vertices and " +
                           std::to_string(faces) + " triangles, more than the limits of " +
                           std::to_string(limits.mesh_vertices) + " and " +
                           std::to_string(limits.mesh_triangles) + kLiftLimits);
    return std::nullopt;
  }
  Walker w{scene, {}};
  w.node(scene->mRootNode, aiMatrix4x4());
  // A vertex that is not finite (or beyond float range, read as inf) would reach the renderer and
  // the outputs; an index past its part's vertices would be read out of bounds.
  for (const model::MeshPart& part : w.mesh.parts) {
    for (const Vec3f& p : part.positions_m) {
      if (!p.allFinite()) {
        diags.error(where, "cannot load mesh: part '" + part.name +
                               "' has a vertex that is not a finite number");
        return std::nullopt;
      }
    }
    for (const auto i : part.indices) {
      if (i >= part.positions_m.size()) {
        diags.error(
            where, "cannot load mesh: part '" + part.name + "' has a face index past its vertices");
        return std::nullopt;
      }
    }
  }
  if (w.mesh.parts.empty()) {
    diags.error(where, "cannot load mesh: the file has no triangles");
    return std::nullopt;
  }
  return std::move(w.mesh);
}

}  // namespace formsim::io
