// Every world of worlds/paper/ (one per row of the paper's Tables 1-5) loads without errors and
// sets up the experiment of its row.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "io/world_loader.h"

namespace formsim::io {
namespace {

namespace fs = std::filesystem;
using Kind = model::RemoveTarget::Kind;

const fs::path kDir = fs::path(FORMSIM_SOURCE_DIR) / "worlds" / "paper";

enum class Obstacles { none, wall1, field, wall2 };

struct Expected {
  int table;
  int n;
  std::string initial;
  // The one event at 6.0 m, if any: a formation to switch to, or what is removed.
  std::optional<std::string> switch_to;
  std::optional<model::RemoveTarget> remove;
  Obstacles obstacles = Obstacles::none;
};

const std::map<std::string, Expected>& expected() {
  static const std::map<std::string, Expected> m = {
      {"t1-line-n4", {1, 4, "line", {}, {}}},
      {"t1-column-n4", {1, 4, "column", {}, {}}},
      {"t1-diamond-n4", {1, 4, "diamond", {}, {}}},
      {"t1-wedge-n4", {1, 4, "wedge", {}, {}}},
      {"t2-line-n6", {2, 6, "line", {}, {}}},
      {"t2-column-n6", {2, 6, "column", {}, {}}},
      {"t2-circle-n6", {2, 6, "circle", {}, {}}},
      {"t3-circle-n6-conductor-out", {3, 6, "circle", {}, model::RemoveTarget{Kind::conductor, 0}}},
      {"t3-diamond-n6-peripheral-out",
       {3, 6, "diamond", {}, model::RemoveTarget{Kind::peripheral, 2}}},
      {"t4-diamond-to-wedge-n4", {4, 4, "diamond", "wedge", {}}},
      {"t4-line-to-diamond-n4", {4, 4, "line", "diamond", {}}},
      {"t4-line-to-column-n4", {4, 4, "line", "column", {}}},
      {"t5-line-wall1-n4", {5, 4, "line", {}, {}, Obstacles::wall1}},
      {"t5-column-wall1-n4", {5, 4, "column", {}, {}, Obstacles::wall1}},
      {"t5-diamond-wall1-n4", {5, 4, "diamond", {}, {}, Obstacles::wall1}},
      {"t5-wedge-wall1-n4", {5, 4, "wedge", {}, {}, Obstacles::wall1}},
      {"t5-diamond-obstacles-n4", {5, 4, "diamond", {}, {}, Obstacles::field}},
      {"t5-line-wall2-n4", {5, 4, "line", {}, {}, Obstacles::wall2}},
  };
  return m;
}

std::vector<fs::path> paper_files() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kDir))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

constexpr double kTol = 1e-9;

TEST(PaperWorlds, OneFilePerRowOfTables1To5) {
  std::set<std::string> stems;
  for (const auto& f : paper_files()) stems.insert(f.stem().string());
  std::set<std::string> want;
  for (const auto& [name, e] : expected()) want.insert(name);
  EXPECT_EQ(stems, want);
  EXPECT_EQ(want.size(), 18u);  // 4 + 3 + 2 + 3 + 6 rows
}

TEST(PaperWorlds, EveryFileLoadsAndSetsUpItsRow) {
  const RadioParams default_radio;
  for (const auto& file : paper_files()) {
    const std::string stem = file.stem().string();
    SCOPED_TRACE(stem);
    const auto it = expected().find(stem);
    ASSERT_NE(it, expected().end());
    const Expected& x = it->second;

    // The first line names the paper table and row.
    std::ifstream in(file);
    std::string first;
    std::getline(in, first);
    EXPECT_EQ(first.rfind("# Paper Table " + std::to_string(x.table) + " ", 0), 0u) << first;
    EXPECT_NE(first.find("row \""), std::string::npos) << first;

    Diagnostics diags;
    const auto w = load_world(file, {}, diags);
    ASSERT_TRUE(w.has_value()) << diags.format_all();
    EXPECT_TRUE(diags.ok());
    EXPECT_EQ(w->name, stem);

    // Common set-up.
    EXPECT_EQ(w->duration.conductor_travel_m, 19.0);
    EXPECT_EQ(w->duration.max_sim_s, 150.0);
    EXPECT_EQ(w->floor.size_m, Vec2(40, 12));
    EXPECT_EQ(w->lights.ambient.intensity, 0.35);
    ASSERT_EQ(w->lights.directional.size(), 1u);
    EXPECT_FALSE(w->lights.directional[0].shadows);
    EXPECT_EQ(w->robot.name, "pioneer2dx");
    EXPECT_EQ(w->robot.sonars.size(), 8u);
    EXPECT_EQ(w->formation.d_desired_m, 0.7);
    EXPECT_TRUE(w->formation.custom.empty());
    EXPECT_EQ(w->evaluation.eps_d1_frac, 0.10);
    EXPECT_EQ(w->evaluation.eps_d2_frac, 0.10);
    EXPECT_NEAR(w->evaluation.eps_a_rad, deg_to_rad(3.6), kTol);
    EXPECT_EQ(w->controller.conductor_speed_m_s, 0.3);
    EXPECT_EQ(w->controller.rate_hz, 10.0);
    EXPECT_EQ(w->camera.width_px, 160);
    EXPECT_EQ(w->camera.height_px, 120);
    EXPECT_NEAR(w->camera.hfov_rad, deg_to_rad(48.8), kTol);
    EXPECT_NEAR(w->camera.ptz.pan_max_rad, deg_to_rad(100), kTol);
    EXPECT_NEAR(w->camera.ptz.pan_speed_max_rad_s, deg_to_rad(80), kTol);
    EXPECT_NEAR(w->laser.fov_rad, kPi, kTol);
    EXPECT_EQ(w->laser.beams, 181);
    EXPECT_EQ(w->laser.range_m, 8.0);
    EXPECT_EQ(w->radio.heartbeat_hz, default_radio.heartbeat_hz);
    EXPECT_EQ(w->radio.conductor_msg_hz, default_radio.conductor_msg_hz);
    EXPECT_EQ(w->radio.loss, default_radio.loss);
    EXPECT_EQ(w->radio.latency_s, default_radio.latency_s);
    EXPECT_EQ(w->radio.range_m, default_radio.range_m);
    EXPECT_EQ(w->radio.timeout_s, default_radio.timeout_s);
    EXPECT_EQ(w->formation.initial, x.initial);

    // Robots 1..N abreast in chain order (lowest id at +y), 1.0 m apart, heading +x, random
    // +-60 deg; the conductor (middle id, or id 1 for the column) at (-9.5, 0).
    ASSERT_EQ(w->robots.size(), static_cast<std::size_t>(x.n));
    const int conductor = x.initial == "column" ? 1 : x.n / 2 + 1;
    for (int i = 0; i < x.n; ++i) {
      const auto& r = w->robots[i];
      EXPECT_EQ(r.id, i + 1);
      EXPECT_NEAR(r.pose_W.x_m, -9.5, kTol);
      EXPECT_NEAR(r.pose_W.y_m, (conductor - r.id) * 1.0, kTol) << r.id;
      EXPECT_EQ(r.pose_W.yaw_rad, 0.0);
      ASSERT_TRUE(r.yaw_random_half_range_rad.has_value());
      EXPECT_NEAR(*r.yaw_random_half_range_rad, deg_to_rad(60), kTol);
    }

    // The event at 6 m.
    if (x.switch_to || x.remove) {
      ASSERT_EQ(w->events.size(), 1u);
      const auto& ev = w->events[0];
      EXPECT_EQ(ev.at_conductor_travel_m, 6.0);
      EXPECT_FALSE(ev.at_time_s.has_value());
      EXPECT_EQ(ev.switch_to, x.switch_to);
      if (x.remove) {
        ASSERT_EQ(ev.remove.size(), 1u);
        EXPECT_EQ(ev.remove[0].kind, x.remove->kind);
        EXPECT_EQ(ev.remove[0].value, x.remove->value);
        EXPECT_EQ(w->removal, model::RemovalMode::remove);  // robots vanish, as in Stage
      } else {
        EXPECT_TRUE(ev.remove.empty());
      }
      EXPECT_FALSE(ev.add.has_value());
    } else {
      EXPECT_TRUE(w->events.empty());
    }

    // Obstacles: static boxes 0.5 m high, light grey.
    for (const auto& o : w->obstacles) {
      EXPECT_EQ(o.shape, model::ObstacleShape::box);
      EXPECT_EQ(o.box_size_m.z(), 0.5);
      EXPECT_EQ(o.albedo, Vec3(0.8, 0.8, 0.75));
    }
    switch (x.obstacles) {
      case Obstacles::none:
        EXPECT_TRUE(w->obstacles.empty());
        break;
      case Obstacles::wall1: {  // across the conductor's path, 7.5 m after its start
        ASSERT_EQ(w->obstacles.size(), 1u);
        const auto& o = w->obstacles[0];
        EXPECT_EQ(o.box_size_m, Vec3(0.1, 1.6, 0.5));
        EXPECT_NEAR(o.pose_W.x_m, -2.0, kTol);
        EXPECT_NEAR(o.pose_W.y_m, 0.0, kTol);
        EXPECT_EQ(o.pose_W.yaw_rad, 0.0);
        break;
      }
      case Obstacles::wall2: {  // parallel, between the conductor (y 0) and its left neighbour
        ASSERT_EQ(w->obstacles.size(), 1u);
        const auto& o = w->obstacles[0];
        EXPECT_EQ(o.box_size_m, Vec3(4.0, 0.1, 0.5));
        EXPECT_NEAR(o.pose_W.x_m, -1.0, kTol);
        EXPECT_NEAR(o.pose_W.y_m, 0.35, kTol);
        EXPECT_EQ(o.pose_W.yaw_rad, 0.0);
        break;
      }
      case Obstacles::field: {  // 7 robot-sized boxes, irregular, >= 1 m apart
        ASSERT_EQ(w->obstacles.size(), 7u);
        int near_path = 0;
        for (std::size_t i = 0; i < 7; ++i) {
          const auto& o = w->obstacles[i];
          EXPECT_EQ(o.box_size_m, Vec3(0.4, 0.4, 0.5));
          EXPECT_GE(o.pose_W.x_m, -3.0);
          EXPECT_LE(o.pose_W.x_m, 3.0);
          EXPECT_LE(std::abs(o.pose_W.y_m), 1.2);
          near_path += std::abs(o.pose_W.y_m) <= 0.25;
          for (std::size_t j = 0; j < i; ++j)
            EXPECT_GE((o.pose_W.position() - w->obstacles[j].pose_W.position()).norm(), 1.0)
                << i << " " << j;
        }
        EXPECT_GE(near_path, 2);
        break;
      }
    }
  }
}

TEST(PaperWorlds, EventDistanceCanBeOverridden) {
  Diagnostics diags;
  const auto w =
      load_world(kDir / "t4-diamond-to-wedge-n4.yaml", {"events.0.at_conductor_travel_m=8"}, diags);
  ASSERT_TRUE(w.has_value()) << diags.format_all();
  ASSERT_EQ(w->events.size(), 1u);
  EXPECT_EQ(w->events[0].at_conductor_travel_m, 8.0);
  EXPECT_EQ(w->events[0].switch_to, "wedge");
}

}  // namespace
}  // namespace formsim::io
