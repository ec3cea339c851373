#include "formation/shape.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include "core/math.h"
#include "formation/builtin.h"

namespace formsim::formation {
namespace {

constexpr double kD = 0.7;  // the paper's inter-robot distance

std::vector<int> ids_1_to(int n) {
  std::vector<int> ids(static_cast<std::size_t>(n));
  std::iota(ids.begin(), ids.end(), 1);
  return ids;
}

double dist(const Spot& a, const Spot& b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

std::map<int, int> friends_of(const std::vector<ChainSlot>& slots) {
  std::map<int, int> out;
  for (const auto& s : slots) out[s.id] = s.friend_id;
  return out;
}

int conductor_of(const std::vector<ChainSlot>& slots) {
  for (const auto& s : slots)
    if (s.conductor) return s.id;
  return -1;
}

TEST(Formation, BuiltinsExist) {
  for (const char* name : {"line", "column", "diamond", "wedge", "circle"})
    EXPECT_TRUE(builtin_formation(name, 4).has_value()) << name;
  EXPECT_FALSE(builtin_formation("blob", 4).has_value());
}

TEST(Formation, CentredConductorIsMiddleId) {
  // Ids need not be consecutive: lessThanMe counts live ids.
  const auto f = *builtin_formation("line", 4);
  const auto slots = assign_chain(f, {2, 5, 7, 9});
  ASSERT_EQ(slots.size(), 4u);
  EXPECT_FALSE(slots[0].conductor);
  EXPECT_FALSE(slots[1].conductor);
  EXPECT_TRUE(slots[2].conductor);  // lessThanMe = floor(4/2) = 2 -> id 7
  EXPECT_EQ(slots[0].friend_id, 5);
  EXPECT_EQ(slots[1].friend_id, 7);
  EXPECT_EQ(slots[2].friend_id, -1);
  EXPECT_EQ(slots[3].friend_id, 7);
  EXPECT_NEAR(slots[0].camangle_rad, -kPi / 2, 1e-12);  // left cadre sees its friend to the right
  EXPECT_NEAR(slots[3].camangle_rad, kPi / 2, 1e-12);
}

TEST(Formation, ColumnConductorIsLowestId) {
  const auto slots = assign_chain(*builtin_formation("column", 3), {1, 2, 3});
  EXPECT_TRUE(slots[0].conductor);
  EXPECT_EQ(slots[1].friend_id, 1);
  EXPECT_EQ(slots[2].friend_id, 2);
  EXPECT_NEAR(slots[2].camangle_rad, 0.0, 1e-12);
}

TEST(Formation, DiamondSpotsForFour) {
  const double d = 0.7, s = d / std::sqrt(2.0);
  const auto slots = assign_chain(*builtin_formation("diamond", 4), {1, 2, 3, 4});
  const auto spots = desired_spots(slots, d);
  // Conductor 3 in front, 2 back-left, 4 back-right, 1 straight behind the conductor.
  EXPECT_NEAR(spots[2].x_m, 0.0, 1e-9);
  EXPECT_NEAR(spots[1].x_m, -s, 1e-9);
  EXPECT_NEAR(spots[1].y_m, s, 1e-9);
  EXPECT_NEAR(spots[3].x_m, -s, 1e-9);
  EXPECT_NEAR(spots[3].y_m, -s, 1e-9);
  EXPECT_NEAR(spots[0].x_m, -2 * s, 1e-9);
  EXPECT_NEAR(spots[0].y_m, 0.0, 1e-9);
}

TEST(Formation, CircleOfSixIsAHexagon) {
  const double d = 0.7;
  const auto slots = assign_chain(*builtin_formation("circle", 6), {1, 2, 3, 4, 5, 6});
  const auto spots = desired_spots(slots, d);
  // All robots on a circle of radius d (hexagon side = radius), centred behind the conductor.
  const double cx = -d, cy = 0.0;
  for (const auto& p : spots) EXPECT_NEAR(std::hypot(p.x_m - cx, p.y_m - cy), d, 1e-9);
}

// ---- Camangles of every robot (ids 1..N, in id order; the conductor's entry is 0), worked out
// by hand from the rules in formation.cc, for N = 2..10.

struct Expected {
  int conductor_id;
  std::vector<double> camangle_deg;
};

void expect_camangles(const std::string& name, const std::map<int, Expected>& table) {
  for (const auto& [n, want] : table) {
    SCOPED_TRACE(name + " N=" + std::to_string(n));
    const auto slots = assign_chain(*builtin_formation(name, n), ids_1_to(n));
    ASSERT_EQ(slots.size(), want.camangle_deg.size());
    EXPECT_EQ(conductor_of(slots), want.conductor_id);
    for (std::size_t i = 0; i < slots.size(); ++i)
      EXPECT_NEAR(rad_to_deg(slots[i].camangle_rad), want.camangle_deg[i], 1e-9) << "id " << i + 1;
  }
}

TEST(FormationCamangles, Line) {
  expect_camangles("line", {
                               {2, {2, {-90, 0}}},
                               {3, {2, {-90, 0, 90}}},
                               {4, {3, {-90, -90, 0, 90}}},
                               {5, {3, {-90, -90, 0, 90, 90}}},
                               {6, {4, {-90, -90, -90, 0, 90, 90}}},
                               {7, {4, {-90, -90, -90, 0, 90, 90, 90}}},
                               {8, {5, {-90, -90, -90, -90, 0, 90, 90, 90}}},
                               {9, {5, {-90, -90, -90, -90, 0, 90, 90, 90, 90}}},
                               {10, {6, {-90, -90, -90, -90, -90, 0, 90, 90, 90, 90}}},
                           });
}

TEST(FormationCamangles, Column) {
  expect_camangles("column", {
                                 {2, {1, {0, 0}}},
                                 {3, {1, {0, 0, 0}}},
                                 {4, {1, {0, 0, 0, 0}}},
                                 {5, {1, {0, 0, 0, 0, 0}}},
                                 {6, {1, {0, 0, 0, 0, 0, 0}}},
                                 {7, {1, {0, 0, 0, 0, 0, 0, 0}}},
                                 {8, {1, {0, 0, 0, 0, 0, 0, 0, 0}}},
                                 {9, {1, {0, 0, 0, 0, 0, 0, 0, 0, 0}}},
                                 {10, {1, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0}}},
                             });
}

TEST(FormationCamangles, Wedge) {
  expect_camangles("wedge", {
                                {2, {2, {-45, 0}}},
                                {3, {2, {-45, 0, 45}}},
                                {4, {3, {-45, -45, 0, 45}}},
                                {5, {3, {-45, -45, 0, 45, 45}}},
                                {6, {4, {-45, -45, -45, 0, 45, 45}}},
                                {7, {4, {-45, -45, -45, 0, 45, 45, 45}}},
                                {8, {5, {-45, -45, -45, -45, 0, 45, 45, 45}}},
                                {9, {5, {-45, -45, -45, -45, 0, 45, 45, 45, 45}}},
                                {10, {6, {-45, -45, -45, -45, -45, 0, 45, 45, 45, 45}}},
                            });
}

TEST(FormationCamangles, Diamond) {
  // Outline of an A x B rotated lattice rectangle (see formation.cc): left cadre A-1 x (-45)
  // then +45, right cadre B-1 x (+45) then -45.
  expect_camangles("diamond",
                   {
                       {2, {2, {-45, 0}}},                                       // A+B=3: 2 x 1
                       {3, {2, {-45, 0, 45}}},                                   // 2 x 2 minus back
                       {4, {3, {45, -45, 0, 45}}},                               // 2 x 2
                       {5, {3, {-45, -45, 0, 45, -45}}},                         // 3 x 2 minus back
                       {6, {4, {45, -45, -45, 0, 45, -45}}},                     // 3 x 2
                       {7, {4, {45, -45, -45, 0, 45, 45, -45}}},                 // 3 x 3 minus back
                       {8, {5, {45, 45, -45, -45, 0, 45, 45, -45}}},             // 3 x 3
                       {9, {5, {45, -45, -45, -45, 0, 45, 45, -45, -45}}},       // 4 x 3 - back
                       {10, {6, {45, 45, -45, -45, -45, 0, 45, 45, -45, -45}}},  // 4 x 3
                   });
}

TEST(FormationCamangles, Circle) {
  // Left cadre j: -90 + (j - 1/2) * 360/N, right cadre j: 90 - (j - 1/2) * 360/N.
  expect_camangles(
      "circle",
      {
          {2, {2, {0, 0}}},  // column-like pair
          {3, {2, {-30, 0, 30}}},
          {4, {3, {45, -45, 0, 45}}},
          {5, {3, {18, -54, 0, 54, -18}}},
          {6, {4, {60, 0, -60, 0, 60, 0}}},
          {7, {4, {270.0 / 7, -90.0 / 7, -450.0 / 7, 0, 450.0 / 7, 90.0 / 7, -270.0 / 7}}},
          {8, {5, {67.5, 22.5, -22.5, -67.5, 0, 67.5, 22.5, -22.5}}},
          {9, {5, {50, 10, -30, -70, 0, 70, 30, -10, -50}}},
          {10, {6, {72, 36, 0, -36, -72, 0, 72, 36, 0, -36}}},
      });
}

// ---- Conductor and friends.

TEST(FormationChain, OddNonConsecutiveIds) {
  const auto slots = assign_chain(*builtin_formation("wedge", 5), {3, 8, 10, 21, 40});
  EXPECT_EQ(conductor_of(slots), 10);  // lessThanMe = floor(5/2) = 2
  const std::map<int, int> want{{3, 8}, {8, 10}, {10, -1}, {21, 10}, {40, 21}};
  EXPECT_EQ(friends_of(slots), want);
  const std::vector<int> positions{-2, -1, 0, 1, 2};
  for (std::size_t i = 0; i < slots.size(); ++i) EXPECT_EQ(slots[i].position, positions[i]);
}

TEST(FormationChain, EvenNonConsecutiveIds) {
  const auto slots = assign_chain(*builtin_formation("diamond", 6), {2, 4, 5, 9, 11, 30});
  EXPECT_EQ(conductor_of(slots), 9);  // lessThanMe = 3
  const std::map<int, int> want{{2, 4}, {4, 5}, {5, 9}, {9, -1}, {11, 9}, {30, 11}};
  EXPECT_EQ(friends_of(slots), want);
  const std::vector<int> positions{-3, -2, -1, 0, 1, 2};
  for (std::size_t i = 0; i < slots.size(); ++i) EXPECT_EQ(slots[i].position, positions[i]);
}

TEST(FormationChain, ColumnNonConsecutiveIds) {
  const auto slots = assign_chain(*builtin_formation("column", 4), {4, 6, 7, 12});
  EXPECT_EQ(conductor_of(slots), 4);
  const std::map<int, int> want{{4, -1}, {6, 4}, {7, 6}, {12, 7}};
  EXPECT_EQ(friends_of(slots), want);
}

TEST(FormationChain, LoneConductor) {
  for (const char* name : {"line", "column", "diamond", "wedge", "circle"}) {
    const auto f = builtin_formation(name, 1);
    ASSERT_TRUE(f.has_value()) << name;
    const auto slots = assign_chain(*f, {7});
    ASSERT_EQ(slots.size(), 1u);
    EXPECT_TRUE(slots[0].conductor) << name;
    EXPECT_EQ(slots[0].friend_id, -1);
    EXPECT_FALSE(formation_problem(*f, 1, kD).has_value()) << name;
  }
}

TEST(FormationChain, SwitchLineToColumnReassignsFriends) {
  const std::vector<int> ids{1, 2, 3, 4};
  const auto line = assign_chain(*builtin_formation("line", 4), ids);
  EXPECT_EQ(conductor_of(line), 3);
  EXPECT_EQ(friends_of(line), (std::map<int, int>{{1, 2}, {2, 3}, {3, -1}, {4, 3}}));
  // The conductor moves from the middle to the leftmost robot; 2 and 3 now follow a friend on
  // the other side of them in the chain.
  const auto column = assign_chain(*builtin_formation("column", 4), ids);
  EXPECT_EQ(conductor_of(column), 1);
  EXPECT_EQ(friends_of(column), (std::map<int, int>{{1, -1}, {2, 1}, {3, 2}, {4, 3}}));
  // And back.
  const auto again = assign_chain(*builtin_formation("line", 4), ids);
  EXPECT_EQ(friends_of(again), friends_of(line));
}

// ---- Desired spots.

TEST(FormationSpots, LineIsCollinearAtSpacingD) {
  for (int n : {2, 3, 5, 8}) {
    SCOPED_TRACE(n);
    const auto spots = desired_spots(assign_chain(*builtin_formation("line", n), ids_1_to(n)), kD);
    // Abreast: id 1 leftmost (largest y), consecutive ids d apart, all at x = 0.
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(spots[i].x_m, 0.0, 1e-9);
      EXPECT_NEAR(spots[i].y_m, (n / 2 - i) * kD, 1e-9);
    }
  }
}

TEST(FormationSpots, ColumnIsStraightBehindTheConductor) {
  for (int n : {2, 4, 7}) {
    const auto spots =
        desired_spots(assign_chain(*builtin_formation("column", n), ids_1_to(n)), kD);
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(spots[i].x_m, -i * kD, 1e-9);
      EXPECT_NEAR(spots[i].y_m, 0.0, 1e-9);
    }
  }
}

TEST(FormationSpots, WedgeOpensBackward) {
  const double s = kD / std::sqrt(2.0);
  // N = 5: symmetric V; N = 6: the left side one robot longer (incomplete wedge).
  const std::map<int, std::vector<Spot>> want{
      {5, {{-2 * s, 2 * s}, {-s, s}, {0, 0}, {-s, -s}, {-2 * s, -2 * s}}},
      {6, {{-3 * s, 3 * s}, {-2 * s, 2 * s}, {-s, s}, {0, 0}, {-s, -s}, {-2 * s, -2 * s}}},
  };
  for (const auto& [n, spots_want] : want) {
    const auto spots = desired_spots(assign_chain(*builtin_formation("wedge", n), ids_1_to(n)), kD);
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(spots[i].x_m, spots_want[i].x_m, 1e-9) << n << " " << i;
      EXPECT_NEAR(spots[i].y_m, spots_want[i].y_m, 1e-9) << n << " " << i;
    }
  }
}

// Lattice coordinates (a, b) of a spot: p = a * BL + b * BR with BL = d (-1, 1)/sqrt 2 and
// BR = d (-1, -1)/sqrt 2. Fails the test if p is not on the lattice.
std::pair<int, int> lattice(const Spot& p) {
  const double s = kD / std::sqrt(2.0);
  const double a = (-p.x_m + p.y_m) / (2 * s), b = (-p.x_m - p.y_m) / (2 * s);
  EXPECT_NEAR(a, std::round(a), 1e-9);
  EXPECT_NEAR(b, std::round(b), 1e-9);
  return {static_cast<int>(std::lround(a)), static_cast<int>(std::lround(b))};
}

TEST(FormationSpots, DiamondOnTheLattice) {
  for (int n = 2; n <= 16; ++n) {
    SCOPED_TRACE(n);
    const auto slots = assign_chain(*builtin_formation("diamond", n), ids_1_to(n));
    const auto spots = desired_spots(slots, kD);
    std::map<int, std::pair<int, int>> ab;
    std::set<std::pair<int, int>> seen;
    int a_max = 0, b_max = 0;
    for (int i = 0; i < n; ++i) {
      ab[slots[i].id] = lattice(spots[i]);
      EXPECT_TRUE(seen.insert(ab[slots[i].id]).second) << "two robots on one spot";
      EXPECT_GE(ab[slots[i].id].first, 0);
      EXPECT_GE(ab[slots[i].id].second, 0);
      a_max = std::max(a_max, ab[slots[i].id].first);
      b_max = std::max(b_max, ab[slots[i].id].second);
      if (!slots[i].conductor) {
        EXPECT_NEAR(std::abs(rad_to_deg(slots[i].camangle_rad)), 45.0, 1e-9);
      }
      for (int j = 0; j < i; ++j) EXPECT_GE(dist(spots[i], spots[j]), 0.99 * kD);
    }
    EXPECT_EQ(ab[conductor_of(slots)], (std::pair<int, int>{0, 0}));  // front vertex
    // Every friend is an immediate lattice neighbour (one row ahead).
    for (const auto& s : slots) {
      if (s.conductor) continue;
      const auto [a, b] = ab[s.id];
      const auto [fa, fb] = ab[s.friend_id];
      EXPECT_EQ(std::abs(a - fa) + std::abs(b - fb), 1);
      EXPECT_EQ(a + b, fa + fb + 1);
    }
    // All on the outline of the bounding lattice rectangle, which is as square as possible.
    for (const auto& [id, p] : ab)
      EXPECT_TRUE(p.first == 0 || p.second == 0 || p.first == a_max || p.second == b_max) << id;
    EXPECT_LE(std::abs(a_max - b_max), 1);
  }
}

TEST(FormationSpots, DiamondShapesByHand) {
  // Lattice (a, b) per id, worked out by hand.
  using AB = std::pair<int, int>;
  const std::map<int, std::vector<AB>> want{
      // The perfect diamond: conductor 3 in front, 2 and 4 beside-behind, 1 at the back.
      {4, {{1, 1}, {1, 0}, {0, 0}, {0, 1}}},
      // 2 x 2 diamond with a fifth robot back-left.
      {5, {{2, 0}, {1, 0}, {0, 0}, {0, 1}, {1, 1}}},
      // The full 3 x 2 rotated rectangle.
      {6, {{2, 1}, {2, 0}, {1, 0}, {0, 0}, {0, 1}, {1, 1}}},
      // Outline of the 3 x 3 square (all but its centre (1, 1)).
      {8, {{2, 2}, {2, 1}, {2, 0}, {1, 0}, {0, 0}, {0, 1}, {0, 2}, {1, 2}}},
      // The full 3 x 3 grid cannot be reached (row a + b = 2 would need three robots): the
      // outline of 4 x 3 minus its back vertex (3, 2).
      {9, {{3, 1}, {3, 0}, {2, 0}, {1, 0}, {0, 0}, {0, 1}, {0, 2}, {1, 2}, {2, 2}}},
      // Outline of the 4 x 4 square.
      {12,
       {{3, 3},
        {3, 2},
        {3, 1},
        {3, 0},
        {2, 0},
        {1, 0},
        {0, 0},
        {0, 1},
        {0, 2},
        {0, 3},
        {1, 3},
        {2, 3}}},
  };
  for (const auto& [n, ab_want] : want) {
    SCOPED_TRACE(n);
    const auto spots =
        desired_spots(assign_chain(*builtin_formation("diamond", n), ids_1_to(n)), kD);
    for (int i = 0; i < n; ++i) EXPECT_EQ(lattice(spots[i]), ab_want[i]) << "id " << i + 1;
  }
}

TEST(FormationSpots, CircleIsARegularPolygon) {
  for (int n = 3; n <= 12; ++n) {
    SCOPED_TRACE(n);
    const auto spots =
        desired_spots(assign_chain(*builtin_formation("circle", n), ids_1_to(n)), kD);
    // Circumradius of a regular n-gon with side d; the centre straight behind the conductor.
    const double r = kD / (2 * std::sin(kPi / n));
    std::vector<double> angles;
    for (const auto& p : spots) {
      EXPECT_NEAR(std::hypot(p.x_m + r, p.y_m), r, 1e-9);
      angles.push_back(std::atan2(p.y_m, p.x_m + r));
    }
    // Equal edges: the vertices are spaced 360/n deg around the centre, one of them the
    // conductor at angle 0.
    std::sort(angles.begin(), angles.end());
    for (int i = 0; i + 1 < n; ++i) EXPECT_NEAR(angles[i + 1] - angles[i], 2 * kPi / n, 1e-9);
    EXPECT_NEAR(spots[n / 2].x_m, 0.0, 1e-12);
    EXPECT_NEAR(spots[n / 2].y_m, 0.0, 1e-12);
    // The chain's two ends close the polygon.
    EXPECT_NEAR(dist(spots[0], spots[n - 1]), kD, 1e-9);
  }
}

TEST(FormationSpots, CircleOfTwoIsAColumnPair) {
  const auto spots = desired_spots(assign_chain(*builtin_formation("circle", 2), {1, 2}), kD);
  EXPECT_NEAR(spots[1].x_m, 0.0, 1e-12);  // conductor 2
  EXPECT_NEAR(spots[0].x_m, -kD, 1e-9);
  EXPECT_NEAR(spots[0].y_m, 0.0, 1e-9);
}

// ---- formation_problem.

TEST(FormationProblem, EveryBuiltinIsValidForTwoToSixteen) {
  for (const char* name : {"line", "column", "diamond", "wedge", "circle"}) {
    for (int n = 2; n <= 16; ++n) {
      const auto f = builtin_formation(name, n);
      ASSERT_TRUE(f.has_value());
      const auto problem = formation_problem(*f, n, kD);
      EXPECT_FALSE(problem.has_value()) << name << " N=" << n << ": " << problem.value_or("");
    }
  }
}

TEST(FormationProblem, RejectsLookingBehind) {
  const FormationDef f{"bad", true, {-deg_to_rad(45.0)}, {deg_to_rad(120.0)}};
  const auto p = formation_problem(f, 4, kD);
  ASSERT_TRUE(p.has_value());
  EXPECT_NE(p->find("looks behind"), std::string::npos) << *p;
}

TEST(FormationProblem, RejectsCollidingSpots) {
  const double d45 = deg_to_rad(45.0);
  // Both cadres' first robots back-left of the conductor: same spot.
  const FormationDef same{"same", true, {-d45}, {-d45}};
  EXPECT_TRUE(formation_problem(same, 3, kD).has_value());
  EXPECT_FALSE(formation_problem(same, 2, kD).has_value());  // no right cadre yet
  // A closed diamond's lists: fine for 4 robots, but with 5 the second robots of both cadres
  // meet behind the conductor.
  const FormationDef closed{"closed", true, {-d45, d45}, {d45, -d45}};
  EXPECT_FALSE(formation_problem(closed, 4, kD).has_value());
  const auto p = formation_problem(closed, 5, kD);
  ASSERT_TRUE(p.has_value());
  EXPECT_NE(p->find("apart"), std::string::npos) << *p;
}

// ---- shape_neighbours.

TEST(ShapeNeighbours, FourDiamond) {
  const auto pairs = shape_neighbours(*builtin_formation("diamond", 4), {1, 2, 3, 4}, kD);
  const std::vector<std::pair<int, int>> want{{1, 2}, {1, 4}, {2, 3}, {3, 4}};
  EXPECT_EQ(pairs, want);  // not (2, 4) nor (1, 3): those are d * sqrt 2 apart
}

TEST(ShapeNeighbours, LineWithNonConsecutiveIds) {
  const auto pairs = shape_neighbours(*builtin_formation("line", 4), {2, 5, 7, 9}, kD);
  const std::vector<std::pair<int, int>> want{{2, 5}, {5, 7}, {7, 9}};
  EXPECT_EQ(pairs, want);
}

TEST(ShapeNeighbours, HexagonAndWedge) {
  // The hexagon's six edges (the chain's five plus the closing one, ids 1 and 6).
  const std::vector<std::pair<int, int>> hex{{1, 2}, {1, 6}, {2, 3}, {3, 4}, {4, 5}, {5, 6}};
  EXPECT_EQ(shape_neighbours(*builtin_formation("circle", 6), ids_1_to(6), kD), hex);
  // A wedge of 3: only the chain edges (the ends are d * sqrt 2 apart).
  EXPECT_EQ(shape_neighbours(*builtin_formation("wedge", 3), ids_1_to(3), kD),
            (std::vector<std::pair<int, int>>{{1, 2}, {2, 3}}));
}

TEST(ShapeNeighbours, ToleranceIsOnePercent) {
  // Three robots, the ends at camangles -+alpha: they stand 2 d sin(alpha) apart.
  auto ends_at = [](double ratio) {
    const double alpha = std::asin(ratio / 2);
    return FormationDef{"v", true, {-alpha}, {alpha}};
  };
  EXPECT_EQ(shape_neighbours(ends_at(1.005), {1, 2, 3}, kD).size(), 3u);  // 0.5 % off: counts
  EXPECT_EQ(shape_neighbours(ends_at(0.995), {1, 2, 3}, kD).size(), 3u);
  EXPECT_EQ(shape_neighbours(ends_at(1.02), {1, 2, 3}, kD).size(), 2u);  // 2 % off: does not
  EXPECT_EQ(shape_neighbours(ends_at(1.005), {1, 2, 3}, kD, 0.001).size(), 2u);
  // Same through the slots overload.
  EXPECT_EQ(shape_neighbours(assign_chain(ends_at(1.005), {1, 2, 3}), kD),
            (std::vector<std::pair<int, int>>{{1, 2}, {1, 3}, {2, 3}}));
}

}  // namespace
}  // namespace formsim::formation
