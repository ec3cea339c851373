#pragma once
// Scenes and pixel helpers shared by the render tests.
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/math.h"
#include "model/mesh.h"
#include "model/world.h"

namespace formsim::render::testing {

// A world with an empty floor, one overhead-ish light and no robot visual yet.
inline model::World basic_world() {
  model::World w;
  w.name = "render-test";
  w.floor.size_m = {40.0, 12.0};
  w.floor.albedo = {0.55, 0.55, 0.55};
  w.lights.ambient = {{1, 1, 1}, 0.35};
  w.lights.directional = {{{-0.3, 0.2, -1.0}, {1.0, 1.0, 1.0}, 0.6, false}};
  return w;
}

// A square of side s in the plane x_B = x0 centred at (x0, 0, z0), facing -x (toward a camera
// that looks along +x at it), wound counter-clockwise seen from that side.
inline model::MeshPart facing_square(const std::string& name, model::PartRole role, double x0,
                                     double z0, double s) {
  model::MeshPart p;
  p.name = name;
  p.role = role;
  const float h = static_cast<float>(s / 2.0), x = static_cast<float>(x0),
              z = static_cast<float>(z0);
  // Seen from the camera (image right = -y, up = +z): bottom-right, top-right, top-left,
  // bottom-left, i.e. counter-clockwise for the viewer; the normal is -x.
  p.positions_m = {{x, -h, z - h}, {x, -h, z + h}, {x, h, z + h}, {x, h, z - h}};
  p.normals.assign(4, Vec3f(-1.0f, 0.0f, 0.0f));
  p.indices = {0, 1, 2, 0, 2, 3};
  p.albedo = {1.0, 1.0, 1.0};
  p.specular = 0.0;
  return p;
}

// Axis-aligned box part [lo, hi] with flat normals, wound counter-clockwise from outside.
inline model::MeshPart box_part(const std::string& name, model::PartRole role, const Vec3& lo,
                                const Vec3& hi, const Vec3& albedo) {
  model::MeshPart p;
  p.name = name;
  p.role = role;
  p.albedo = albedo;
  p.specular = 0.0;
  auto face = [&](std::vector<Vec3> q, Vec3 n) {
    const auto base = static_cast<std::uint32_t>(p.positions_m.size());
    for (const Vec3& v : q) {
      p.positions_m.push_back(v.cast<float>());
      p.normals.push_back(n.cast<float>());
    }
    p.indices.insert(p.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  };
  const double x0 = lo.x(), y0 = lo.y(), z0 = lo.z(), x1 = hi.x(), y1 = hi.y(), z1 = hi.z();
  face({{x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}}, {1, 0, 0});
  face({{x0, y1, z0}, {x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}}, {-1, 0, 0});
  face({{x1, y1, z0}, {x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}}, {0, 1, 0});
  face({{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}}, {0, -1, 0});
  face({{x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}}, {0, 0, 1});
  face({{x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0}, {x0, y0, z0}}, {0, 0, -1});
  return p;
}

inline Isometry3 planar(double x, double y, double yaw_rad, double z = 0.0) {
  Isometry3 X = Isometry3::Identity();
  X.translate(Vec3(x, y, z));
  X.rotate(Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()));
  return X;
}

// Pixels for which `keep(r, g, b)` holds.
struct PixelStats {
  int count = 0;
  Vec2 centroid{0.0, 0.0};  // pixel-centre convention (+0.5)
};

inline PixelStats select(const ImageRgba& img, const std::function<bool(int, int, int)>& keep) {
  PixelStats s;
  double su = 0.0, sv = 0.0;
  for (int y = 0; y < img.height; ++y) {
    const std::uint8_t* row = img.row(y);
    for (int x = 0; x < img.width; ++x) {
      if (!keep(row[4 * x], row[4 * x + 1], row[4 * x + 2])) continue;
      ++s.count;
      su += x + 0.5;
      sv += y + 0.5;
    }
  }
  if (s.count > 0) s.centroid = {su / s.count, sv / s.count};
  return s;
}

// Strongly coloured pixels (floor, sky and grey robot parts are not).
inline bool saturated(int r, int g, int b) {
  const int mx = std::max(r, std::max(g, b)), mn = std::min(r, std::min(g, b));
  return mx > 40 && mx - mn > 0.5 * mx;
}

// Hue in degrees of an RGB triple (HSV definition).
inline double hue_deg(double r, double g, double b) {
  const double mx = std::max(r, std::max(g, b)), mn = std::min(r, std::min(g, b));
  if (mx - mn <= 0.0) return 0.0;
  double h;
  if (mx == r)
    h = 60.0 * std::fmod((g - b) / (mx - mn), 6.0);
  else if (mx == g)
    h = 60.0 * ((b - r) / (mx - mn) + 2.0);
  else
    h = 60.0 * ((r - g) / (mx - mn) + 4.0);
  return h < 0.0 ? h + 360.0 : h;
}

// Writes a binary PPM (for looking at a failing test's image).
inline void write_ppm(const ImageRgba& img, const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  f << "P6\n" << img.width << " " << img.height << "\n255\n";
  for (std::size_t i = 0; i < img.pixels.size(); i += 4)
    f.write(reinterpret_cast<const char*>(&img.pixels[i]), 3);
}

// Minimal reader for the OBJ files generate_mesh.py writes: o/usemtl/v/vn/f with v//vn
// corners, and Kd/Ks/Ns from the .mtl next to it. Roles from part names as io::load_mesh does.
inline std::optional<model::Mesh> read_simple_obj(const std::string& path) {
  std::ifstream f(path);
  if (!f) return std::nullopt;
  struct Material {
    Vec3 kd{0.7, 0.7, 0.7};
    double ks = 0.1, ns = 16.0;
  };
  std::vector<std::pair<std::string, Material>> materials;
  const std::string dir = path.substr(0, path.find_last_of('/') + 1);
  std::vector<Vec3f> v, vn;
  model::Mesh mesh;
  std::string line;
  while (std::getline(f, line)) {
    std::istringstream in(line);
    std::string tag;
    in >> tag;
    if (tag == "mtllib") {
      std::string name;
      in >> name;
      std::ifstream m(dir + name);
      std::string ml;
      while (std::getline(m, ml)) {
        std::istringstream mi(ml);
        std::string t;
        mi >> t;
        if (t == "newmtl") {
          materials.push_back({});
          mi >> materials.back().first;
        } else if (!materials.empty() && t == "Kd") {
          Vec3& kd = materials.back().second.kd;
          mi >> kd.x() >> kd.y() >> kd.z();
        } else if (!materials.empty() && t == "Ks") {
          mi >> materials.back().second.ks;
        } else if (!materials.empty() && t == "Ns") {
          mi >> materials.back().second.ns;
        }
      }
    } else if (tag == "o") {
      mesh.parts.emplace_back();
      in >> mesh.parts.back().name;
      const std::string& n = mesh.parts.back().name;
      mesh.parts.back().role = n.rfind("marker", 0) == 0 ? model::PartRole::marker
                               : n.rfind("ptz", 0) == 0  ? model::PartRole::ptz
                                                         : model::PartRole::body;
    } else if (tag == "usemtl" && !mesh.parts.empty()) {
      std::string name;
      in >> name;
      for (const auto& [n, m] : materials)
        if (n == name) {
          mesh.parts.back().albedo = m.kd;
          mesh.parts.back().specular = m.ks;
          mesh.parts.back().shininess = m.ns;
        }
    } else if (tag == "v" || tag == "vn") {
      Vec3f p;
      in >> p.x() >> p.y() >> p.z();
      (tag == "v" ? v : vn).push_back(p);
    } else if (tag == "f" && !mesh.parts.empty()) {
      model::MeshPart& part = mesh.parts.back();
      std::vector<std::uint32_t> corners;
      std::string c;
      while (in >> c) {
        const auto slash = c.find("//");
        const int vi = std::stoi(c.substr(0, slash)) - 1;
        const int ni = std::stoi(c.substr(slash + 2)) - 1;
        corners.push_back(static_cast<std::uint32_t>(part.positions_m.size()));
        part.positions_m.push_back(v[static_cast<std::size_t>(vi)]);
        part.normals.push_back(vn[static_cast<std::size_t>(ni)]);
      }
      for (std::size_t i = 1; i + 1 < corners.size(); ++i)
        part.indices.insert(part.indices.end(), {corners[0], corners[i], corners[i + 1]});
    }
  }
  return mesh;
}

}  // namespace formsim::render::testing
