#include "io/mesh_loader.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "support/scratch_dir.h"

namespace formsim::io {
namespace {

std::string data(const std::string& rel) {
  return std::string(FORMSIM_SOURCE_DIR) + "/tests/io/data/" + rel;
}

TEST(MeshLoader, PartsNamesRolesAndTriangles) {
  Diagnostics diags;
  const auto mesh = load_mesh(data("robot/test_robot.obj"), diags);
  ASSERT_TRUE(mesh.has_value()) << diags.format_all();
  ASSERT_EQ(mesh->parts.size(), 4u);
  EXPECT_EQ(mesh->parts[0].name, "body");
  EXPECT_EQ(mesh->parts[0].role, model::PartRole::body);
  EXPECT_EQ(mesh->parts[1].name, "ptz_head");
  EXPECT_EQ(mesh->parts[1].role, model::PartRole::ptz);
  EXPECT_EQ(mesh->parts[2].name, "marker");
  EXPECT_EQ(mesh->parts[2].role, model::PartRole::marker);
  EXPECT_EQ(mesh->parts[3].name, "top_plate");
  EXPECT_EQ(mesh->parts[3].role, model::PartRole::body);
  EXPECT_EQ(mesh->parts[0].triangle_count(), 12u);  // a box of 6 quads
  EXPECT_EQ(mesh->parts[3].triangle_count(), 2u);
  EXPECT_EQ(mesh->triangle_count(), 38u);
}

TEST(MeshLoader, NormalsAreUnitAndIndicesValid) {
  Diagnostics diags;
  const auto mesh = load_mesh(data("robot/test_robot.obj"), diags);
  ASSERT_TRUE(mesh.has_value()) << diags.format_all();
  for (const auto& p : mesh->parts) {
    ASSERT_EQ(p.normals.size(), p.positions_m.size()) << p.name;
    for (const auto& n : p.normals) EXPECT_NEAR(n.norm(), 1.0f, 1e-5f) << p.name;
    for (auto i : p.indices) EXPECT_LT(i, p.positions_m.size()) << p.name;
  }
  // The top plate carries its own normal (vn 0 0 1), which is kept.
  for (const auto& n : mesh->parts[3].normals) EXPECT_EQ(n, Vec3f(0, 0, 1));
  // Generated smooth normals on the box point away from its centre.
  const auto& body = mesh->parts[0];
  const Vec3f centre(-0.02f, 0.0f, 0.14f);
  for (std::size_t i = 0; i < body.positions_m.size(); ++i)
    EXPECT_GT(body.normals[i].dot(body.positions_m[i] - centre), 0.0f);
}

TEST(MeshLoader, MaterialsFromTheMtl) {
  Diagnostics diags;
  const auto mesh = load_mesh(data("robot/test_robot.obj"), diags);
  ASSERT_TRUE(mesh.has_value()) << diags.format_all();
  const auto& body = mesh->parts[0];
  EXPECT_NEAR(body.albedo.x(), 0.8, 1e-6);
  EXPECT_NEAR(body.albedo.y(), 0.1, 1e-6);
  EXPECT_NEAR(body.albedo.z(), 0.1, 1e-6);
  EXPECT_NEAR(body.specular, 0.5, 1e-6);  // max channel of Ks 0.5 0.4 0.3
  EXPECT_NEAR(body.shininess, 32.0, 1e-6);
  const auto& ptz = mesh->parts[1];
  EXPECT_NEAR(ptz.albedo.x(), 0.1, 1e-6);
  EXPECT_NEAR(ptz.specular, 0.2, 1e-6);
  EXPECT_NEAR(ptz.shininess, 8.0, 1e-6);
  EXPECT_EQ(mesh->parts[2].albedo, Vec3(1, 1, 1));
}

TEST(MeshLoader, MissingFile) {
  Diagnostics diags;
  EXPECT_FALSE(load_mesh(data("meshes/nothere.obj"), diags).has_value());
  EXPECT_EQ(diags.format_all(),
            data("meshes/nothere.obj") + ": error: cannot load mesh: file not found\n");
}

TEST(MeshLoader, AssimpErrorIsReported) {
  Diagnostics diags;
  EXPECT_FALSE(load_mesh(data("meshes/garbage.obj"), diags).has_value());
  ASSERT_EQ(diags.items().size(), 1u);
  EXPECT_EQ(diags.items()[0].where.file, data("meshes/garbage.obj"));
  EXPECT_EQ(diags.items()[0].message.rfind("cannot load mesh: ", 0), 0u) << diags.format_all();
}

// Writes `text` to a fresh file under the test's temporary directory and returns its path.
std::string temp_mesh(const std::string& name, const std::string& text) {
  const auto dir = formsim::testing::scratch_root() / "mesh_loader_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

const char* kPlyHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";

TEST(MeshLoader, FaceIndexPastTheVerticesIsAnErrorNotACrash) {
  const std::string path =
      temp_mesh("bad_index.ply", std::string(kPlyHeader) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  Diagnostics diags;
  EXPECT_FALSE(load_mesh(path, diags).has_value());
  ASSERT_EQ(diags.items().size(), 1u);
  EXPECT_EQ(diags.items()[0].message.rfind("cannot load mesh: ", 0), 0u) << diags.format_all();
}

TEST(MeshLoader, VerticesThatAreNotFiniteAreAnError) {
  for (const char* bad : {"nan", "1e39", "inf"}) {
    const std::string path =
        temp_mesh(std::string("bad_vertex_") + bad + ".obj",
                  std::string("o body\nv 0 0 0\nv 1 0 0\nv 0 ") + bad + " 0\nf 1 2 3\n");
    Diagnostics diags;
    EXPECT_FALSE(load_mesh(path, diags).has_value()) << bad;
    ASSERT_EQ(diags.items().size(), 1u) << bad;
    EXPECT_EQ(diags.items()[0].message.rfind("cannot load mesh: ", 0), 0u) << diags.format_all();
  }
}

// Regression (fuzz/robot_mesh_fuzz): assimp loops forever on a PLY header it does not see end,
// so a header is held to PLY's grammar first. "end_headerx" is not the keyword for assimp either,
// and assimp reads "ply\xff" and "PLY" as PLY too (both found by 30-minute fuzz runs).
TEST(MeshLoader, PlyHeaderOutsideTheGrammarIsAnErrorNotAHang) {
  const std::string body = "format ascii 1.0\nelement vertex 3\n";
  const std::pair<std::string, std::string> cases[] = {
      {"ply\n" + body, "the PLY header has no end_header line"},
      {"ply\n" + body + "0 0 0\n1 0 0\n", "line 4 of the PLY header is not PLY: '0 0 0'"},
      {"ply\n" + body + "property float y\nname: not a mesh\n",
       "line 5 of the PLY header is not PLY: 'name: not a mesh'"},
      {"ply\n" + body + "property float x\nend_headerx\n0 0 0\n",
       "line 5 of the PLY header is not PLY: 'end_headerx'"},
      {"ply\xff\n" + body, "line 1 of the PLY header is not 'ply'"},
      {"PLY\n" + body, "line 1 of the PLY header is not 'ply'"},
      {"ply\n" + body + " end_header\n", "line 4 of the PLY header is not PLY: ' end_header'"},
      {"ply\nelement vertex 3\nend_header\n", "the PLY header has no format line"},
      {"ply\n" + body + "property list uchar int\nend_header\n", "line 4 of the PLY header"},
      {"ply\n" + body + std::string("\0\n", 2) + "end_header\n",
       "line 4 of the PLY header holds a NUL byte"}};
  for (const auto& [text, message] : cases) {
    Diagnostics diags;
    EXPECT_FALSE(load_mesh(temp_mesh("bad_header.ply", text), diags).has_value()) << text;
    ASSERT_EQ(diags.items().size(), 1u) << text;
    EXPECT_EQ(diags.items()[0].message.rfind("cannot load mesh: " + message, 0), 0u)
        << diags.format_all();
  }
}

// Regression (fuzz/robot_mesh_fuzz): a PLY with more vertex lines than its header declares reads
// the rest as faces of 0 indices, on which assimp's Triangulate asserts and aborts the process.
TEST(MeshLoader, EmptyFaceIsAnErrorNotAnAbort) {
  const std::string path =
      temp_mesh("empty_face.ply",
                "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
                "y\nproperty float z\nelement face 2\nproperty list uchar int "
                "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n");
  Diagnostics diags;
  EXPECT_FALSE(load_mesh(path, diags).has_value());
  ASSERT_EQ(diags.items().size(), 1u) << diags.format_all();
  EXPECT_EQ(diags.items()[0].message.rfind("cannot load mesh: ", 0), 0u) << diags.format_all();
}

TEST(MeshLoader, AValidPlyStillLoads) {
  const std::string path =
      temp_mesh("good.ply", std::string(kPlyHeader) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  Diagnostics diags;
  const auto mesh = load_mesh(path, diags);
  ASSERT_TRUE(mesh.has_value()) << diags.format_all();
  EXPECT_EQ(mesh->triangle_count(), 1u);
  // CRLF line ends and blanks after end_header end the header too.
  std::string crlf = std::string(kPlyHeader) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  crlf.replace(crlf.find("end_header\n"), 11, "end_header \t\r\n");
  Diagnostics d2;
  EXPECT_TRUE(load_mesh(temp_mesh("good_crlf.ply", crlf), d2).has_value()) << d2.format_all();
}

TEST(MeshLoader, SizeVertexAndTriangleLimits) {
  InputLimits few;
  few.mesh_vertices = 3;
  Diagnostics d;
  EXPECT_FALSE(load_mesh(data("meshes/crate.obj"), d, few));
  EXPECT_NE(d.format_all().find("more than the limits of 3 and 4000000 (formsim run --no-limits"),
            std::string::npos)
      << d.format_all();
  InputLimits tiny_file;
  tiny_file.mesh_file_bytes = 10;
  Diagnostics f;
  EXPECT_FALSE(load_mesh(data("meshes/crate.obj"), f, tiny_file));
  EXPECT_NE(f.format_all().find("bytes, more than the limit of 10 (formsim run --no-limits"),
            std::string::npos)
      << f.format_all();
  Diagnostics ok;
  EXPECT_TRUE(load_mesh(data("meshes/crate.obj"), ok));
}

// Regression (fuzz/robot_mesh_fuzz): an OBJ's material library is held to what the mesh is. A
// NUL byte in it made assimp's material parser write through a wild pointer (SIGSEGV); a FIFO
// would block the load forever; one over the size limit is read no more than such a mesh.
TEST(MeshLoader, MaterialLibrariesAreHeldToTheMeshsRules) {
  const std::string obj = "mtllib lib.mtl\no body\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const std::string mesh = temp_mesh("with_lib.obj", obj);
  const std::filesystem::path lib = std::filesystem::path(mesh).parent_path() / "lib.mtl";
  std::filesystem::remove(lib);
  Diagnostics none;  // no library at all: assimp's default material, as before
  EXPECT_TRUE(load_mesh(mesh, none).has_value()) << none.format_all();

  std::ofstream(lib, std::ios::binary) << std::string("l\0a\0 45}", 8);
  Diagnostics nul;
  EXPECT_FALSE(load_mesh(mesh, nul).has_value());
  EXPECT_NE(nul.format_all().find("lib.mtl': a text file (OBJ, MTL) with a NUL byte"),
            std::string::npos)
      << nul.format_all();
  // The same bytes in the OBJ itself.
  Diagnostics nul_obj;
  EXPECT_FALSE(load_mesh(temp_mesh("nul.obj", obj + std::string("\0", 1)), nul_obj));
  EXPECT_NE(nul_obj.format_all().find("with a NUL byte"), std::string::npos);

  const std::string library = "newmtl m\nKd 1 0 0\n# " + std::string(60, 'x') + "\n";
  std::ofstream(lib, std::ios::trunc) << library;
  InputLimits tiny;
  tiny.mesh_file_bytes = obj.size();  // the OBJ fits, its library does not
  Diagnostics big;
  EXPECT_FALSE(load_mesh(mesh, big, tiny).has_value());
  EXPECT_NE(big.format_all().find("lib.mtl': the file has " + std::to_string(library.size()) +
                                  " bytes, more than the limit of " + std::to_string(obj.size())),
            std::string::npos)
      << big.format_all();

  std::filesystem::remove(lib);
  ASSERT_EQ(::mkfifo(lib.c_str(), 0600), 0);
  Diagnostics fifo;
  EXPECT_FALSE(load_mesh(mesh, fifo).has_value());
  EXPECT_NE(fifo.format_all().find("lib.mtl': not a regular file"), std::string::npos)
      << fifo.format_all();
  std::filesystem::remove(lib);
}

// Regression (fuzz/robot_mesh_fuzz): assimp 5.2 applies a texture or anisotropy statement to its
// current material, which is null before a library's first newmtl (a write through a null
// pointer: SIGSEGV). Every text file of an OBJ mesh is checked, since mtllib may name the mesh.
TEST(MeshLoader, ATextureStatementBeforeAnyMaterialIsAnErrorNotACrash) {
  const std::string obj = "mtllib lib.mtl\no body\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const std::string mesh = temp_mesh("texture_first.obj", obj);
  const std::filesystem::path lib = std::filesystem::path(mesh).parent_path() / "lib.mtl";
  const std::pair<std::string, std::string> refused[] = {
      {"map_emissive x.png\nnewmtl m\n",
       "lib.mtl': line 1: 'map_emissive' before the first newmtl"},
      {"# c\n\n\tMAP_Kd x.png\nnewmtl m\n", "line 3: 'MAP_Kd' before the first newmtl"},
      {"bump b.png\r\nnewmtl m\r\n", "line 1: 'bump'"},
      {"Kd 1 0 0\fnorm n.png\n", "line 1: 'norm'"},
      {"a 1\nnewmtl m\n", "line 1: 'a'"},
      // assimp skips a first line that begins with blanks, so this newmtl is not one to it.
      {"  newmtl m\ndisp d.png\n", "line 2: 'disp'"},
  };
  for (const auto& [library, expected] : refused) {
    std::ofstream(lib, std::ios::binary | std::ios::trunc) << library;
    Diagnostics d;
    EXPECT_FALSE(load_mesh(mesh, d).has_value()) << library;
    EXPECT_NE(d.format_all().find(expected), std::string::npos) << d.format_all();
  }
  // The same statement after a newmtl is a material's texture, as before.
  std::ofstream(lib, std::ios::trunc) << "# lib\n\nnewmtl m\nKd 1 0 0\nmap_Kd x.png\nbump b.png\n";
  Diagnostics ok;
  EXPECT_TRUE(load_mesh(mesh, ok).has_value()) << ok.format_all();
  // An OBJ that names itself as its material library is read as one too.
  const std::string self =
      temp_mesh("self.obj", "mtllib self.obj\nmap_Kd x.png\n" + obj.substr(15));
  Diagnostics s;
  EXPECT_FALSE(load_mesh(self, s).has_value());
  EXPECT_NE(s.format_all().find("self.obj': line 2: 'map_Kd' before the first newmtl"),
            std::string::npos)
      << s.format_all();
  std::filesystem::remove(lib);
}

}  // namespace
}  // namespace formsim::io
