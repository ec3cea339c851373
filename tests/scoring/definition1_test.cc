#include "scoring/definition1.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <string>

#include "core/math.h"
#include "formation/builtin.h"
#include "formation/shape.h"

namespace formsim::scoring {
namespace {

constexpr double kD = 0.7;  // the paper's inter-robot distance
const Definition1Tolerances kTol = paper_tolerances(kD);
const char* const kShapes[] = {"line", "column", "diamond", "wedge", "circle"};
constexpr double kHeading = 0.7;  // rad, an arbitrary conductor yaw
const Vec2 kOrigin(3.0, -2.0);    // where the conductor stands, world frame

formation::FormationDef formation(const std::string& name, int n) {
  auto f = formation::builtin_formation(name, n);
  EXPECT_TRUE(f.has_value()) << name;
  return *f;
}

std::vector<int> ids_1_to(int n) {
  std::vector<int> ids(static_cast<std::size_t>(n));
  std::iota(ids.begin(), ids.end(), 1);
  return ids;
}

Vec2 rotate(const Vec2& v, double a_rad) {
  return {std::cos(a_rad) * v.x() - std::sin(a_rad) * v.y(),
          std::sin(a_rad) * v.x() + std::cos(a_rad) * v.y()};
}

// The formation's desired spots for `ids`, laid out in the world at the conductor's pose
// (kOrigin, heading), spacing scale * kD.
std::vector<RobotPosition> exact(const std::string& name, const std::vector<int>& ids,
                                 double heading = kHeading, double scale = 1.0) {
  std::vector<int> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  const auto slots = formation::assign_chain(formation(name, static_cast<int>(ids.size())), sorted);
  const auto spots = formation::desired_spots(slots, scale * kD);
  std::vector<RobotPosition> out;
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const Vec2 p = kOrigin + rotate({spots[i].x_m, spots[i].y_m}, heading);
    out.push_back({slots[i].id, p.x(), p.y()});
  }
  return out;
}

Definition1Result judge(const std::string& name, const std::vector<RobotPosition>& robots,
                        const std::vector<int>& ids, double heading = kHeading) {
  return evaluate_definition1(robots, formation(name, static_cast<int>(ids.size())), ids, kD,
                              heading, kTol);
}

RobotPosition& robot(std::vector<RobotPosition>& robots, int id) {
  return *std::find_if(robots.begin(), robots.end(),
                       [id](const RobotPosition& r) { return r.id == id; });
}

void move(std::vector<RobotPosition>& robots, int id, const Vec2& by_W) {
  RobotPosition& r = robot(robots, id);
  r.x_m += by_W.x();
  r.y_m += by_W.y();
}

// Turns the whole set about the conductor's spot.
std::vector<RobotPosition> turned(std::vector<RobotPosition> robots, double a_rad) {
  for (auto& r : robots) {
    const Vec2 p = kOrigin + rotate(Vec2(r.x_m, r.y_m) - kOrigin, a_rad);
    r.x_m = p.x();
    r.y_m = p.y();
  }
  return robots;
}

// Deterministic noise: each coordinate displaced uniformly within +-amplitude_m (mt19937 output
// is fixed by the standard; the distributions are not, so they are not used).
std::vector<RobotPosition> noisy(std::vector<RobotPosition> robots, std::uint32_t seed,
                                 double amplitude_m) {
  std::mt19937 gen(seed);
  auto centred = [&gen] { return 2.0 * static_cast<double>(gen()) / 4294967296.0 - 1.0; };
  for (auto& r : robots) {
    r.x_m += amplitude_m * centred();
    r.y_m += amplitude_m * centred();
  }
  return robots;
}

std::string where(const std::string& name, int n) { return name + " N=" + std::to_string(n); }

// --- the shape's runs ---------------------------------------------------------------------------

TEST(ShapeRuns, LineAndColumnAreOneRun) {
  for (int n = 2; n <= 8; ++n) {
    for (const char* name : {"line", "column"}) {
      const auto runs = shape_runs(formation::assign_chain(formation(name, n), ids_1_to(n)), kD);
      ASSERT_EQ(runs.size(), 1u) << where(name, n);
      EXPECT_EQ(runs[0].ids, ids_1_to(n)) << where(name, n);
    }
  }
}

TEST(ShapeRuns, WedgeIsTwoRunsMeetingAtTheConductor) {
  for (int n = 3; n <= 8; ++n) {
    const auto slots = formation::assign_chain(formation("wedge", n), ids_1_to(n));
    const int conductor = n / 2 + 1;
    const auto runs = shape_runs(slots, kD);
    ASSERT_EQ(runs.size(), 2u) << n;
    EXPECT_EQ(runs[0].ids.front(), 1);
    EXPECT_EQ(runs[0].ids.back(), conductor);
    EXPECT_EQ(runs[1].ids.front(), conductor);
    EXPECT_EQ(runs[1].ids.back(), n);
    EXPECT_EQ(runs[0].edges() + runs[1].edges(), n - 1);
    // The V opens backward at 90 deg: left wing at -45 deg (towards the conductor), right
    // wing at -135 deg (away from it).
    EXPECT_NEAR(runs[0].desired_direction_rad, deg_to_rad(-45.0), 1e-9);
    EXPECT_NEAR(runs[1].desired_direction_rad, deg_to_rad(-135.0), 1e-9);
  }
}

TEST(ShapeRuns, DiamondsAreTheEdgesOfTheirOutline) {
  // N = 4: four two-robot runs forming a square.
  const auto four = shape_runs(formation::assign_chain(formation("diamond", 4), ids_1_to(4)), kD);
  ASSERT_EQ(four.size(), 4u);
  for (const auto& r : four) EXPECT_EQ(r.ids.size(), 2u);
  for (std::size_t a = 0; a < 4; ++a) {
    int perpendicular = 0;
    for (std::size_t b = 0; b < 4; ++b) {
      const double diff =
          wrap_angle_rad(four[a].desired_direction_rad - four[b].desired_direction_rad);
      if (std::abs(std::abs(diff) - kPi / 2) < 1e-9) ++perpendicular;
    }
    EXPECT_EQ(perpendicular, 2) << "each side of the square meets two perpendicular sides";
  }
  // N = 8: the outline of the 3 x 3 lattice square, four three-robot runs.
  const auto eight = shape_runs(formation::assign_chain(formation("diamond", 8), ids_1_to(8)), kD);
  ASSERT_EQ(eight.size(), 4u);
  for (const auto& r : eight) EXPECT_EQ(r.ids.size(), 3u);
  // N = 6 (incomplete): the 3 x 2 rectangle, two three-robot runs and three two-robot rungs.
  const auto six = shape_runs(formation::assign_chain(formation("diamond", 6), ids_1_to(6)), kD);
  ASSERT_EQ(six.size(), 5u);
  int long_runs = 0;
  for (const auto& r : six) long_runs += r.ids.size() == 3u;
  EXPECT_EQ(long_runs, 2);
}

// --- exact shapes, noise, rotation, displacement, scaling ---------------------------------------

TEST(Definition1, ExactShapesPass) {
  for (const char* name : kShapes) {
    for (int n = 3; n <= 8; ++n) {
      const auto ids = ids_1_to(n);
      const auto r = judge(name, exact(name, ids), ids);
      EXPECT_TRUE(r.in_formation) << where(name, n) << ": " << r.failed;
      EXPECT_EQ(r.failed, "");
      EXPECT_FALSE(r.input_problem.has_value());
      EXPECT_NEAR(r.dispersion.margin_m, kTol.eps_d1_m, 1e-9) << where(name, n);
      EXPECT_NEAR(r.dispersion.d_m, kD, 1e-9) << where(name, n);
      EXPECT_NEAR(r.shape.distance_margin_m, kTol.eps_d2_m, 1e-9) << where(name, n);
      const double angle_limit =
          std::string(name) == "circle" ? kCircleGapFactor * kTol.eps_a_rad : kTol.eps_a_rad;
      EXPECT_NEAR(r.shape.angle_margin_rad, angle_limit, 1e-9) << where(name, n);
      EXPECT_NEAR(r.orientation.error_rad, 0.0, 1e-9) << where(name, n);
    }
  }
}

TEST(Definition1, OneCentimetreNoisePasses) {
  for (const char* name : kShapes) {
    for (int n = 3; n <= 8; ++n) {
      const auto ids = ids_1_to(n);
      for (std::uint32_t seed = 1; seed <= 20; ++seed) {
        const auto r = judge(name, noisy(exact(name, ids), seed, 0.01), ids);
        EXPECT_TRUE(r.in_formation) << where(name, n) << " seed " << seed << ": " << r.failed;
      }
    }
  }
}

TEST(Definition1, TurnedFiveDegreesFailsOrientationOnly) {
  for (const char* name : kShapes) {
    for (int n = 3; n <= 8; ++n) {
      const auto ids = ids_1_to(n);
      for (double sign : {1.0, -1.0}) {
        const auto r = judge(name, turned(exact(name, ids), sign * deg_to_rad(5.0)), ids);
        EXPECT_FALSE(r.in_formation) << where(name, n);
        EXPECT_TRUE(r.dispersion.passed) << where(name, n) << ": " << r.failed;
        EXPECT_TRUE(r.shape.passed) << where(name, n) << ": " << r.failed;
        EXPECT_FALSE(r.orientation.passed) << where(name, n);
        EXPECT_NEAR(r.orientation.error_rad, sign * deg_to_rad(5.0), 1e-9) << where(name, n);
        EXPECT_NEAR(r.orientation.margin_rad, deg_to_rad(3.6 - 5.0), 1e-9) << where(name, n);
        EXPECT_EQ(r.failed.rfind("orientation: ", 0), 0u) << r.failed;
      }
    }
  }
}

TEST(Definition1, OneRobotMovedThreeCentimetresPasses) {
  for (const char* name : kShapes) {
    for (int n = 3; n <= 8; ++n) {
      const auto ids = ids_1_to(n);
      for (int id : ids) {
        for (int k = 0; k < 8; ++k) {
          auto robots = exact(name, ids);
          move(robots, id, rotate({0.03, 0.0}, k * kPi / 4));
          const auto r = judge(name, robots, ids);
          EXPECT_TRUE(r.in_formation)
              << where(name, n) << " robot " << id << " dir " << k << ": " << r.failed;
        }
      }
    }
  }
}

TEST(Definition1, OneRobotMovedTwentyFiveCentimetresFails) {
  for (const char* name : kShapes) {
    for (int n = 3; n <= 8; ++n) {
      const auto ids = ids_1_to(n);
      for (int id : ids) {
        for (int k = 0; k < 8; ++k) {
          auto robots = exact(name, ids);
          move(robots, id, rotate({0.25, 0.0}, k * kPi / 4));
          const auto r = judge(name, robots, ids);
          EXPECT_FALSE(r.in_formation) << where(name, n) << " robot " << id << " dir " << k;
          const bool named = r.failed.rfind("dispersion: ", 0) == 0 ||
                             r.failed.rfind("shape: ", 0) == 0 ||
                             r.failed.rfind("orientation: ", 0) == 0;
          EXPECT_TRUE(named) << r.failed;
        }
      }
    }
  }
}

TEST(Definition1, TwentyFiveCentimetresNamesTheCriterion) {
  // Sideways out of a line: the spacing barely changes (0.743 m), the shape breaks.
  {
    const auto ids = ids_1_to(5);
    auto robots = exact("line", ids);
    move(robots, 3, rotate({-0.25, 0.0}, kHeading));  // the conductor falls back
    const auto r = judge("line", robots, ids);
    EXPECT_TRUE(r.dispersion.passed) << r.failed;
    EXPECT_FALSE(r.shape.passed);
    EXPECT_EQ(r.shape.farthest_robot, 3);
    EXPECT_EQ(r.failed.rfind("shape: robot 3 is ", 0), 0u) << r.failed;
  }
  // Along a column: the spacing breaks.
  {
    const auto ids = ids_1_to(6);
    auto robots = exact("column", ids);
    move(robots, 6, rotate({-0.25, 0.0}, kHeading));  // the last robot lags
    const auto r = judge("column", robots, ids);
    EXPECT_FALSE(r.dispersion.passed);
    EXPECT_TRUE(r.shape.passed) << r.failed;
    EXPECT_EQ(r.dispersion.farthest, std::make_pair(5, 6));
    EXPECT_EQ(r.failed.rfind("dispersion: ", 0), 0u) << r.failed;
  }
  // A 4-diamond's rear robot pushed sideways: its two sides turn, the angles stretch.
  {
    const auto ids = ids_1_to(4);
    auto robots = exact("diamond", ids);
    const auto slots = formation::assign_chain(formation("diamond", 4), ids);
    const auto spots = formation::desired_spots(slots, kD);
    int rear = 0;
    double rear_x = 0.0;
    for (std::size_t i = 0; i < slots.size(); ++i)
      if (spots[i].x_m < rear_x) {
        rear_x = spots[i].x_m;
        rear = slots[i].id;
      }
    move(robots, rear, rotate({0.0, 0.25}, kHeading));
    const auto r = judge("diamond", robots, ids);
    EXPECT_FALSE(r.shape.passed);
    EXPECT_LT(r.shape.angle_margin_rad, 0.0);
    EXPECT_NE(r.failed.find("shape: the angle at robot "), std::string::npos) << r.failed;
  }
}

TEST(Definition1, UniformScalingFailsDispersionOnly) {
  for (const char* name : kShapes) {
    for (int n = 3; n <= 8; ++n) {
      const auto ids = ids_1_to(n);
      // 1.2 d = d_desired + 2 eps_d1: the intervals only touch, and the paper's inequalities
      // are strict. 1.19 still passes.
      for (double scale : {1.2, 1.3, 0.8}) {
        const auto r = judge(name, exact(name, ids, kHeading, scale), ids);
        EXPECT_FALSE(r.dispersion.passed) << where(name, n) << " scale " << scale;
        EXPECT_TRUE(r.shape.passed) << where(name, n) << ": " << r.failed;
        EXPECT_TRUE(r.orientation.passed) << where(name, n) << ": " << r.failed;
        EXPECT_NEAR(r.dispersion.margin_m, kTol.eps_d1_m - 0.5 * std::abs(scale - 1.0) * kD, 1e-9);
        EXPECT_EQ(r.failed.rfind("dispersion: ", 0), 0u) << r.failed;
      }
      const auto ok = judge(name, exact(name, ids, kHeading, 1.19), ids);
      EXPECT_TRUE(ok.in_formation) << where(name, n) << ": " << ok.failed;
      EXPECT_NEAR(ok.dispersion.d_m, 0.5 * (1.0 + 1.19) * kD, 1e-9);
    }
  }
}

TEST(Definition1, IncompleteDiamondPasses) {
  const auto ids = ids_1_to(6);
  const auto r = judge("diamond", exact("diamond", ids), ids);
  EXPECT_TRUE(r.in_formation) << r.failed;
  EXPECT_EQ(r.shape.runs.size(), 5u);
  for (std::uint32_t seed = 100; seed < 110; ++seed) {
    const auto rn = judge("diamond", noisy(exact("diamond", ids), seed, 0.01), ids);
    EXPECT_TRUE(rn.in_formation) << "seed " << seed << ": " << rn.failed;
  }
  // The rear rectangle's long sides are runs: bending one of them is a shape failure even
  // though no friend relation is violated more than locally.
  auto robots = exact("diamond", ids);
  const auto runs = shape_runs(formation::assign_chain(formation("diamond", 6), ids), kD);
  const auto long_run =
      std::find_if(runs.begin(), runs.end(), [](const ShapeRun& s) { return s.ids.size() == 3u; });
  ASSERT_NE(long_run, runs.end());
  const double across = long_run->desired_direction_rad + kHeading + kPi / 2;
  move(robots, long_run->ids[1], rotate({0.12, 0.0}, across));
  EXPECT_FALSE(judge("diamond", robots, ids).shape.passed);
}

// --- identity by the chain ----------------------------------------------------------------------

TEST(Definition1, ArrayOrderAndIdValuesDoNotMatter) {
  for (const char* name : kShapes) {
    for (int n = 3; n <= 8; ++n) {
      const std::vector<int> pool = {42, 7, 19, 3, 88, 15, 61, 30};
      std::vector<int> ids(pool.begin(), pool.begin() + n);
      auto robots = noisy(exact(name, ids), 7, 0.02);
      const auto base = judge(name, robots, ids);
      std::mt19937 gen(static_cast<std::uint32_t>(n));
      for (int trial = 0; trial < 5; ++trial) {
        std::shuffle(robots.begin(), robots.end(), gen);
        std::vector<int> live = ids;
        std::shuffle(live.begin(), live.end(), gen);
        // A robot that is not live is ignored, wherever it stands.
        auto with_dead = robots;
        with_dead.insert(with_dead.begin() + trial % static_cast<int>(robots.size()),
                         RobotPosition{999, 50.0, 50.0});
        const auto r = judge(name, with_dead, live);
        EXPECT_EQ(r.in_formation, base.in_formation) << where(name, n);
        EXPECT_EQ(r.failed, base.failed);
        EXPECT_DOUBLE_EQ(r.dispersion.margin_m, base.dispersion.margin_m);
        EXPECT_DOUBLE_EQ(r.shape.distance_margin_m, base.shape.distance_margin_m);
        EXPECT_DOUBLE_EQ(r.shape.angle_margin_rad, base.shape.angle_margin_rad);
        EXPECT_DOUBLE_EQ(r.orientation.error_rad, base.orientation.error_rad);
      }
    }
  }
}

TEST(Definition1, IdentityComesFromTheChain) {
  // Two neighbours of a line swap places: the same set of points, but robots 2 and 3 are now
  // out of chain order, so the 1-2 and 3-4 neighbours stand 2d apart.
  {
    const auto ids = ids_1_to(5);
    auto robots = exact("line", ids);
    std::swap(robot(robots, 2).x_m, robot(robots, 3).x_m);
    std::swap(robot(robots, 2).y_m, robot(robots, 3).y_m);
    const auto r = judge("line", robots, ids);
    EXPECT_FALSE(r.dispersion.passed);
    EXPECT_NEAR(r.dispersion.max_distance_m, 2.0 * kD, 1e-9);
  }
  // The wedge's wing tips swap sides: the V's point set is unchanged, its wings are not.
  {
    const auto ids = ids_1_to(3);
    auto robots = exact("wedge", ids);
    std::swap(robot(robots, 1).x_m, robot(robots, 3).x_m);
    std::swap(robot(robots, 1).y_m, robot(robots, 3).y_m);
    EXPECT_FALSE(judge("wedge", robots, ids).in_formation);
  }
  // A circle run the wrong way round (mirrored about the heading).
  {
    const auto ids = ids_1_to(6);
    auto robots = exact("circle", ids, 0.0);
    for (auto& r : robots) r.y_m = 2.0 * kOrigin.y() - r.y_m;
    const auto r = judge("circle", robots, ids, 0.0);
    EXPECT_FALSE(r.shape.passed);
    EXPECT_NE(r.failed.find("gap from robot"), std::string::npos) << r.failed;
  }
}

TEST(Definition1, ALineOfRobotsIsTheSameLineEitherWayRound) {
  // Orientation of a one-run shape is taken modulo pi; a wedge turned round is not a wedge.
  for (int n = 3; n <= 8; ++n) {
    const auto ids = ids_1_to(n);
    EXPECT_TRUE(judge("line", turned(exact("line", ids), kPi), ids).in_formation) << n;
    EXPECT_FALSE(judge("wedge", turned(exact("wedge", ids), kPi), ids).orientation.passed) << n;
  }
}

// --- the global measure -------------------------------------------------------------------------

// N robots in chain order along an arc: each chord d long, turning `turn_rad` per joint, the
// arc's middle chord along the line's desired direction (so it is symmetric about the heading).
std::vector<RobotPosition> arc(int n, double turn_rad) {
  const double along = kHeading - kPi / 2;  // line, ids ascending: left to right of the heading
  double dir = along - 0.5 * (n - 2) * turn_rad;
  Vec2 p = kOrigin;
  std::vector<RobotPosition> out{{1, p.x(), p.y()}};
  for (int id = 2; id <= n; ++id) {
    p += kD * Vec2(std::cos(dir), std::sin(dir));
    out.push_back({id, p.x(), p.y()});
    dir += turn_rad;
  }
  return out;
}

TEST(Definition1, AnArcIsALineOnlyWhenShort) {
  const double turn = deg_to_rad(2.5);
  ASSERT_LT(turn, kTol.eps_a_rad);
  for (int n : {4, 8}) {
    const auto robots = arc(n, turn);
    // Locally every joint is within eps_a of straight.
    for (int id = 2; id < n; ++id) {
      const Vec2 a(robots[static_cast<std::size_t>(id - 2)].x_m,
                   robots[static_cast<std::size_t>(id - 2)].y_m);
      const Vec2 b(robots[static_cast<std::size_t>(id - 1)].x_m,
                   robots[static_cast<std::size_t>(id - 1)].y_m);
      const Vec2 c(robots[static_cast<std::size_t>(id)].x_m,
                   robots[static_cast<std::size_t>(id)].y_m);
      const double joint = wrap_angle_rad(std::atan2((c - b).y(), (c - b).x()) -
                                          std::atan2((b - a).y(), (b - a).x()));
      EXPECT_LT(std::abs(joint), kTol.eps_a_rad);
    }
  }
  const auto ids4 = ids_1_to(4), ids8 = ids_1_to(8);
  const auto four = judge("line", arc(4, turn), ids4);
  EXPECT_TRUE(four.in_formation) << four.failed;
  EXPECT_LT(four.shape.distance_margin_m, kTol.eps_d2_m);  // bent, within eps_d2
  const auto eight = judge("line", arc(8, turn), ids8);
  EXPECT_FALSE(eight.in_formation);
  EXPECT_TRUE(eight.dispersion.passed) << eight.failed;
  EXPECT_FALSE(eight.shape.passed);
  EXPECT_TRUE(eight.orientation.passed) << eight.failed;
  EXPECT_EQ(eight.failed.rfind("shape: robot ", 0), 0u) << eight.failed;
}

// --- circle specifics ---------------------------------------------------------------------------

TEST(Definition1, CircleGapsAreChecked) {
  // Three robots always lie on a circle; sliding a rear one 9 deg along it keeps the spacing
  // within eps_d1 but leaves gaps of 129 and 111 deg (limit 2 eps_a = 7.2 deg).
  const auto ids = ids_1_to(3);
  auto robots = exact("circle", ids);
  const auto r0 = judge("circle", robots, ids);
  const Vec2 centre = r0.shape.circle_centre_W;
  RobotPosition& rear = robot(robots, 1);
  const Vec2 p = centre + rotate(Vec2(rear.x_m, rear.y_m) - centre, deg_to_rad(9.0));
  rear.x_m = p.x();
  rear.y_m = p.y();
  const auto r = judge("circle", robots, ids);
  EXPECT_TRUE(r.dispersion.passed) << r.failed;
  EXPECT_FALSE(r.shape.passed);
  EXPECT_NEAR(r.shape.distance_margin_m, kTol.eps_d2_m, 1e-9);
  EXPECT_NEAR(r.shape.angle_margin_rad, deg_to_rad(7.2 - 9.0), 1e-9);
  EXPECT_TRUE(r.orientation.passed) << r.failed;  // the mean bearing turns 3 deg
  EXPECT_NEAR(r.orientation.error_rad, deg_to_rad(3.0), 1e-9);
  EXPECT_EQ(r.failed.rfind("shape: the gap from robot ", 0), 0u) << r.failed;
}

TEST(Definition1, CircleRadialErrorIsChecked) {
  const auto ids = ids_1_to(8);
  auto robots = exact("circle", ids);
  const Vec2 centre = judge("circle", robots, ids).shape.circle_centre_W;
  // Every other robot pushed out by 16 cm: the best circle grows 8 cm and misses all by 8 cm.
  for (int id = 1; id <= 8; id += 2) {
    RobotPosition& rb = robot(robots, id);
    const Vec2 out = (Vec2(rb.x_m, rb.y_m) - centre).normalized();
    rb.x_m += 0.16 * out.x();
    rb.y_m += 0.16 * out.y();
  }
  const auto r = judge("circle", robots, ids);
  EXPECT_FALSE(r.shape.passed);
  EXPECT_NEAR(r.shape.distance_margin_m, kTol.eps_d2_m - 0.08, 1e-6);
  EXPECT_NE(r.failed.find("from the fitted circle (eps_d2 0.070)"), std::string::npos) << r.failed;
}

// --- the failure report -------------------------------------------------------------------------

TEST(Definition1, FailureReportNamesCriterionAndMargin) {
  const auto ids = ids_1_to(5);
  auto robots = exact("line", ids);
  move(robots, 3, rotate({0.12, 0.0}, kHeading));  // conductor 12 cm ahead of the line
  const auto r = judge("line", robots, ids);
  ASSERT_FALSE(r.in_formation);
  // TLS line through (0, 0.12, 0, 0 ...) offsets by 0.12 / 5: the conductor is 0.096 m off.
  EXPECT_NEAR(r.shape.distance_margin_m, kTol.eps_d2_m - 0.12 * 4.0 / 5.0, 1e-9);
  EXPECT_EQ(r.failed, "shape: robot 3 is 0.096 m from its fitted run (eps_d2 0.070)");

  const auto scaled = judge("line", exact("line", ids, kHeading, 1.3), ids);
  EXPECT_NE(scaled.failed.find("dispersion: "), std::string::npos);
  EXPECT_NE(scaled.failed.find("0.910 m"), std::string::npos) << scaled.failed;
  EXPECT_NE(scaled.failed.find("over by 0.035 m"), std::string::npos) << scaled.failed;

  const auto rotated = judge("wedge", turned(exact("wedge", ids), deg_to_rad(-5.0)), ids);
  EXPECT_EQ(rotated.failed,
            "orientation: the fitted shape is turned -5.00 deg from the heading (eps_a 3.60, "
            "over by 1.40 deg)");

  // Several failures are all named, in criterion order.
  auto both = exact("line", ids, kHeading, 1.3);
  move(both, 3, rotate({0.12, 0.0}, kHeading));
  const auto rb = judge("line", both, ids);
  const auto d = rb.failed.find("dispersion: "), s = rb.failed.find("; shape: ");
  EXPECT_NE(d, std::string::npos) << rb.failed;
  EXPECT_NE(s, std::string::npos) << rb.failed;
  EXPECT_LT(d, s);
}

TEST(Definition1, BadInputIsReported) {
  const auto ids = ids_1_to(4);
  auto robots = exact("line", ids);
  robots.pop_back();
  const auto missing = judge("line", robots, ids);
  EXPECT_FALSE(missing.in_formation);
  ASSERT_TRUE(missing.input_problem.has_value());
  EXPECT_EQ(missing.failed.rfind("input: live robot ", 0), 0u) << missing.failed;
  auto dup = exact("line", ids);
  dup.push_back(dup.front());
  EXPECT_TRUE(judge("line", dup, ids).input_problem.has_value());
  EXPECT_TRUE(judge("line", exact("line", ids), {1, 2, 2, 3}).input_problem.has_value());
}

TEST(Definition1, SmallFormations) {
  // A lone conductor and a pair are trivially in formation when placed right.
  for (const char* name : kShapes) {
    for (int n = 1; n <= 2; ++n) {
      const auto ids = ids_1_to(n);
      const auto r = judge(name, exact(name, ids), ids);
      EXPECT_TRUE(r.in_formation) << where(name, n) << ": " << r.failed;
    }
  }
}

}  // namespace
}  // namespace formsim::scoring
