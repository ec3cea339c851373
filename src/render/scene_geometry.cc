#include "render/scene_geometry.h"

#include <algorithm>
#include <cmath>

namespace formsim::render {

namespace {

constexpr int kCylinderSides = 24;

// Unit vertex normals: the part's own, else area-weighted from its triangles (+z where none).
std::vector<Vec3> vertex_normals(const model::MeshPart& p) {
  std::vector<Vec3> normals(p.positions_m.size(), Vec3::Zero());
  if (p.normals.size() == p.positions_m.size()) {
    for (std::size_t i = 0; i < normals.size(); ++i) normals[i] = p.normals[i].cast<double>();
  } else {
    for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
      const Vec3 a = p.positions_m[p.indices[t]].cast<double>();
      const Vec3 b = p.positions_m[p.indices[t + 1]].cast<double>();
      const Vec3 c = p.positions_m[p.indices[t + 2]].cast<double>();
      const Vec3 n = (b - a).cross(c - a);  // length = 2 * area
      for (int k = 0; k < 3; ++k) normals[p.indices[t + k]] += n;
    }
  }
  for (Vec3& n : normals) n = n.norm() > 0.0 ? Vec3(n.normalized()) : Vec3::UnitZ();
  return normals;
}

// The part's triangles on one side of the plane z = z_m (above it when `above`), cut where they
// cross it, with normals interpolated along the cut edges, so that each band of a two-band
// marker gets vertices of its own colour and the colour changes sharply at z_m under per-vertex
// lighting. A triangle lying in the plane goes above only.
model::MeshPart clip_at_height(const model::MeshPart& p, double z_m, bool above) {
  const std::vector<Vec3> normals = vertex_normals(p);
  model::MeshPart out = p;
  out.positions_m.clear();
  out.normals.clear();
  out.indices.clear();
  struct Corner {
    Vec3 p, n;
  };
  const auto side = [&](const Vec3& q) { return above ? q.z() - z_m : z_m - q.z(); };
  for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
    Corner tri[3];
    bool in_plane = true;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = p.indices[t + static_cast<std::size_t>(k)];
      tri[k] = {p.positions_m[i].cast<double>(), normals[i]};
      in_plane = in_plane && tri[k].p.z() == z_m;
    }
    if (in_plane && !above) continue;
    // Sutherland-Hodgman against one plane: at most four corners.
    std::vector<Corner> poly;
    for (int k = 0; k < 3; ++k) {
      const Corner& a = tri[k];
      const Corner& b = tri[(k + 1) % 3];
      const double sa = side(a.p), sb = side(b.p);
      if (sa >= 0.0 || in_plane) poly.push_back(a);
      if (!in_plane && ((sa < 0.0 && sb > 0.0) || (sa > 0.0 && sb < 0.0))) {
        const double f = sa / (sa - sb);
        Vec3 n = a.n + f * (b.n - a.n);
        n = n.norm() > 0.0 ? Vec3(n.normalized()) : a.n;
        Vec3 q = a.p + f * (b.p - a.p);
        q.z() = z_m;  // exactly on the cut, so both bands share it
        poly.push_back({q, n});
      }
    }
    if (poly.size() < 3) continue;
    const auto first = static_cast<std::uint32_t>(out.positions_m.size());
    for (const Corner& c : poly) {
      out.positions_m.push_back(c.p.cast<float>());
      out.normals.push_back(c.n.cast<float>());
    }
    for (std::uint32_t k = 1; k + 1 < poly.size(); ++k)
      out.indices.insert(out.indices.end(), {first, first + k, first + k + 1});
  }
  return out;
}

class Builder {
 public:
  explicit Builder(SceneGeometry& g) : g_(g) {}

  void set_material(const Vec3& albedo, double specular, double shininess, double checker) {
    albedo_ = albedo.cast<float>();
    specular_ = static_cast<float>(specular);
    shininess_ = static_cast<float>(shininess);
    checker_ = static_cast<float>(checker);
  }

  std::uint32_t vertex(const Vec3& p, const Vec3& n) {
    SceneVertex v{};
    for (int k = 0; k < 3; ++k) {
      v.pos[k] = static_cast<float>(p[k]);
      v.normal[k] = static_cast<float>(n[k]);
      v.albedo[k] = albedo_[k];
    }
    v.material[0] = specular_;
    v.material[1] = shininess_;
    v.material[2] = checker_;
    g_.vertices.push_back(v);
    return static_cast<std::uint32_t>(g_.vertices.size() - 1);
  }

  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    g_.indices.insert(g_.indices.end(), {a, b, c});
  }

  // Planar convex polygon, counter-clockwise seen from the side its normal points to.
  void polygon(const std::vector<Vec3>& pts) {
    const Vec3 n = (pts[1] - pts[0]).cross(pts[2] - pts[0]).normalized();
    const std::uint32_t first = vertex(pts[0], n);
    for (std::size_t i = 1; i < pts.size(); ++i) vertex(pts[i], n);
    for (std::uint32_t i = 1; i + 1 < pts.size(); ++i) triangle(first, first + i, first + i + 1);
  }

  // Box with half extents h about the origin of the frame X_W_O.
  void box(const Isometry3& X, const Vec3& h) {
    auto P = [&](double sx, double sy, double sz) {
      return Vec3(X * Vec3(sx * h.x(), sy * h.y(), sz * h.z()));
    };
    polygon({P(1, -1, -1), P(1, 1, -1), P(1, 1, 1), P(1, -1, 1)});
    polygon({P(-1, 1, -1), P(-1, -1, -1), P(-1, -1, 1), P(-1, 1, 1)});
    polygon({P(1, 1, -1), P(-1, 1, -1), P(-1, 1, 1), P(1, 1, 1)});
    polygon({P(-1, -1, -1), P(1, -1, -1), P(1, -1, 1), P(-1, -1, 1)});
    polygon({P(-1, -1, 1), P(1, -1, 1), P(1, 1, 1), P(-1, 1, 1)});
    polygon({P(-1, 1, -1), P(1, 1, -1), P(1, -1, -1), P(-1, -1, -1)});
  }

  // Vertical cylinder, base at the origin of X, smooth sides and flat caps.
  void cylinder(const Isometry3& X, double r, double height) {
    std::vector<Vec3> top, bottom;
    const std::uint32_t first = static_cast<std::uint32_t>(g_.vertices.size());
    for (int i = 0; i < kCylinderSides; ++i) {
      const double a = 2.0 * kPi * i / kCylinderSides;
      const Vec3 radial(std::cos(a), std::sin(a), 0.0);
      const Vec3 n = X.linear() * radial;
      bottom.push_back(X * Vec3(r * radial.x(), r * radial.y(), 0.0));
      top.push_back(X * Vec3(r * radial.x(), r * radial.y(), height));
      vertex(bottom.back(), n);
      vertex(top.back(), n);
    }
    for (std::uint32_t i = 0; i < kCylinderSides; ++i) {
      const std::uint32_t j = (i + 1) % kCylinderSides;
      const std::uint32_t b0 = first + 2 * i, t0 = b0 + 1, b1 = first + 2 * j, t1 = b1 + 1;
      triangle(b0, b1, t1);
      triangle(b0, t1, t0);
    }
    polygon(top);
    polygon({bottom.rbegin(), bottom.rend()});
  }

  // A mesh part transformed by X (normals rotated; computed when missing), after scaling its
  // positions by `scale` about `centre` (uniform, so the normals stay as they are).
  void part(const Isometry3& X, const model::MeshPart& p, double scale = 1.0,
            const Vec3& centre = Vec3::Zero()) {
    const std::uint32_t first = static_cast<std::uint32_t>(g_.vertices.size());
    const std::vector<Vec3> normals = vertex_normals(p);
    for (std::size_t i = 0; i < p.positions_m.size(); ++i) {
      Vec3 q = p.positions_m[i].cast<double>();
      if (scale != 1.0) q = centre + scale * (q - centre);
      vertex(X * q, X.linear() * normals[i]);
    }
    for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3)
      triangle(first + p.indices[t], first + p.indices[t + 1], first + p.indices[t + 2]);
  }

  std::uint32_t index_count() const { return static_cast<std::uint32_t>(g_.indices.size()); }

 private:
  SceneGeometry& g_;
  Vec3f albedo_{0.7f, 0.7f, 0.7f};
  float specular_ = 0.0f, shininess_ = 1.0f, checker_ = 0.0f;
};

Isometry3 planar_pose(const Pose2& p, double z = 0.0) {
  Isometry3 X = Isometry3::Identity();
  X.translate(Vec3(p.x_m, p.y_m, z));
  X.rotate(Eigen::AngleAxisd(p.yaw_rad, Vec3::UnitZ()));
  return X;
}

}  // namespace

SceneGeometry build_scene_geometry(const model::World& world, double floor_checker_contrast) {
  SceneGeometry g;
  Builder b(g);
  auto begin = [&](IndexRange& r) { r.first = b.index_count(); };
  auto end = [&](IndexRange& r) { r.count = b.index_count() - r.first; };

  begin(g.obstacles_two_sided);
  for (const model::Obstacle& o : world.obstacles) {
    if (o.shape != model::ObstacleShape::mesh) continue;
    const Isometry3 X = planar_pose(o.pose_W);
    for (const model::MeshPart& p : o.mesh.parts) {
      b.set_material(p.albedo, p.specular, p.shininess, 0.0);
      b.part(X, p);
      for (const Vec3f& q : p.positions_m) g.obstacles_bounds_W.extend(X * q.cast<double>());
    }
  }
  end(g.obstacles_two_sided);

  begin(g.obstacles_culled);
  for (const model::Obstacle& o : world.obstacles) {
    b.set_material(o.albedo, 0.1, 16.0, 0.0);
    if (o.shape == model::ObstacleShape::box) {
      b.box(planar_pose(o.pose_W, o.box_size_m.z() / 2.0), o.box_size_m / 2.0);
      const Vec3 c(o.pose_W.x_m, o.pose_W.y_m, 0.0);
      const double r = std::hypot(o.box_size_m.x(), o.box_size_m.y()) / 2.0;
      g.obstacles_bounds_W.extend(c - Vec3(r, r, 0.0));
      g.obstacles_bounds_W.extend(c + Vec3(r, r, o.box_size_m.z()));
    } else if (o.shape == model::ObstacleShape::cylinder) {
      b.cylinder(planar_pose(o.pose_W), o.cylinder_radius_m, o.cylinder_height_m);
      const Vec3 c(o.pose_W.x_m, o.pose_W.y_m, 0.0);
      const double r = o.cylinder_radius_m;
      g.obstacles_bounds_W.extend(c - Vec3(r, r, 0.0));
      g.obstacles_bounds_W.extend(c + Vec3(r, r, o.cylinder_height_m));
    }
  }
  end(g.obstacles_culled);

  begin(g.floor);
  {
    const double hx = world.floor.size_m.x() / 2.0, hy = world.floor.size_m.y() / 2.0;
    b.set_material(world.floor.albedo, 0.0, 1.0, floor_checker_contrast);
    b.polygon({Vec3(-hx, -hy, 0), Vec3(hx, -hy, 0), Vec3(hx, hy, 0), Vec3(-hx, hy, 0)});
  }
  end(g.floor);

  // With two bands the marker parts are drawn twice, cut at the marker centre's height: the
  // part above it (robot_marker) and the part below (robot_marker_lower).
  enum class Band { whole, upper, lower };
  const model::MarkerAppearance& look = world.appearance.marker;
  const bool two_bands = look.bands == 2;
  const struct {
    model::PartRole role;
    IndexRange* range;
    Band band;
    const model::Mesh* mesh;
  } groups[] = {{model::PartRole::body, &g.robot_body, Band::whole, &world.robot.visual},
                {model::PartRole::ptz, &g.robot_ptz, Band::whole, &world.robot.visual},
                {model::PartRole::marker, &g.robot_marker, two_bands ? Band::upper : Band::whole,
                 &world.robot.visual},
                {model::PartRole::marker, &g.robot_marker_lower, Band::lower, &world.robot.visual},
                {model::PartRole::body, &g.robot_body_far, Band::whole, &world.robot.far_visual}};
  const Vec2 mount_xy = world.robot.camera_mount_B_m.head<2>();
  const Vec3& marker_centre = world.robot.marker_center_B_m;
  bool any_robot_vertex = false;
  for (const auto& grp : groups) {
    begin(*grp.range);
    if (grp.band == Band::lower && !two_bands) {
      end(*grp.range);
      continue;
    }
    for (const model::MeshPart& whole : grp.mesh->parts) {
      if (whole.role != grp.role) continue;
      const model::MeshPart p = grp.band == Band::whole ? whole
                                                        : clip_at_height(whole, marker_centre.z(),
                                                                         grp.band == Band::upper);
      const bool marker = p.role == model::PartRole::marker;
      const double scale = marker ? look.scale : 1.0;
      b.set_material(p.albedo, marker ? look.specular.value_or(p.specular) : p.specular,
                     marker ? look.shininess.value_or(p.shininess) : p.shininess, 0.0);
      b.part(Isometry3::Identity(), p, scale, marker_centre);
      // The far body lies within the full mesh's bounds (the loader checks): the bounds, hence
      // culling and shadow-map fits, are the full mesh's whether or not a world has one.
      if (grp.range == &g.robot_body_far) continue;
      for (const Vec3f& pf : p.positions_m) {
        Vec3 q = pf.cast<double>();
        if (scale != 1.0) q = marker_centre + scale * (q - marker_centre);
        const Vec2 xy = q.head<2>();
        const double r =
            p.role == model::PartRole::ptz ? mount_xy.norm() + (xy - mount_xy).norm() : xy.norm();
        g.robot_radius_m = std::max(g.robot_radius_m, r);
        g.robot_z_min_m = any_robot_vertex ? std::min(g.robot_z_min_m, q.z()) : q.z();
        g.robot_z_max_m = any_robot_vertex ? std::max(g.robot_z_max_m, q.z()) : q.z();
        any_robot_vertex = true;
      }
    }
    end(*grp.range);
  }
  return g;
}

}  // namespace formsim::render
