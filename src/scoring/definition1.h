#pragma once
// The paper's formation evaluation criteria (Definition 1, section 4): whether N robot positions
// are in a formation at spacing d_desired and heading h, judged by (1) uniform dispersion,
// (2) shape and (3) orientation. Pure geometry on ground-truth positions; no simulation.
//
// The shape G is what formation::desired_spots gives for the live robots (so incomplete formations
// are judged against their own spots). Its line segments are the "runs": maximal collinear
// chains of immediate-neighbour edges (formation::shape_neighbours). The stretching f(G) is a
// total-least-squares line per run; its angles are the angles between runs that share a robot.
// The circle has no line segments; it is judged against a fitted circle instead.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/math.h"
#include "formation/chain.h"
#include "formation/formation_def.h"

namespace formsim::scoring {

// One robot's ground-truth position in the world frame.
struct RobotPosition {
  int id = 0;
  double x_m = 0.0;
  double y_m = 0.0;
};

struct Definition1Tolerances {
  double eps_d1_m = 0.1 * 0.7;  // dispersion (paper: 10% of d_desired = 70 cm)
  double eps_d2_m = 0.1 * 0.7;  // distance of a robot to the stretched shape
  double eps_a_rad = deg_to_rad(3.6);
};

// The paper's section 4.1 tolerances for spacing d_desired_m: 10% of it and 3.6 deg.
Definition1Tolerances paper_tolerances(double d_desired_m);

// Individual gaps between consecutive robots around a circle may be off 2 pi / N by
// kCircleGapFactor * eps_a: each robot's bearing from the centre is one of the circle's defining
// angles, allowed eps_a of stretch, and a gap is the difference of two such bearings.
inline constexpr double kCircleGapFactor = 2.0;

// A straight line segment of the desired shape.
struct ShapeRun {
  std::vector<int> ids;                // robots on it, in order along the run
  double desired_direction_rad = 0.0;  // from ids.front() to ids.back(), conductor frame
  int edges() const { return static_cast<int>(ids.size()) - 1; }
};

// The runs of the desired shape for `slots` at spacing d_m: maximal chains of immediate-
// neighbour edges that share a robot and point the same way (a line of N robots is one run, a
// wedge two meeting at the conductor, the 4-diamond four two-robot runs forming a square).
// Sorted by their first id, then last.
std::vector<ShapeRun> shape_runs(const std::vector<formation::ChainSlot>& slots, double d_m);

// Whether a criterion's margin passes: positive by more than 1e-9 (the paper's inequalities are
// strict; a margin on the boundary must not pass by round-off).
inline constexpr double kMarginBoundaryTol = 1e-9;
inline bool margin_passes(double margin) { return margin > kMarginBoundaryTol; }

struct DispersionCheck {
  bool passed = false;
  // eps_d1 minus the largest |d - x| over the neighbour distances x and d_desired at the best d.
  // Every margin here passes iff it is positive by more than 1e-9 (the paper's inequalities
  // are strict; a margin on the boundary must not pass by round-off).
  double margin_m = 0.0;
  double d_m = 0.0;  // the best common d: midway between the extremes of {distances, d_desired}
  double min_distance_m = 0.0, max_distance_m = 0.0;  // over immediate neighbours
  std::pair<int, int> closest{-1, -1}, farthest{-1, -1};
};

// A run of the shape as laid over the positions.
struct FittedRun {
  ShapeRun run;
  double direction_W_rad = 0.0;  // fitted line, pointing from ids.front() towards ids.back()
  double max_residual_m = 0.0;   // largest distance of one of its robots to the line
};

struct ShapeCheck {
  bool passed = false;
  // eps_d2 minus the largest distance of a robot to a fitted run it belongs to (circle: to the
  // fitted circle).
  double distance_margin_m = 0.0;
  // eps_a minus the largest stretch of an angle between two runs that meet at a robot (circle:
  // kCircleGapFactor * eps_a minus the largest error of a gap against 2 pi / N).
  double angle_margin_rad = 0.0;
  int farthest_robot = -1;       // the robot behind distance_margin_m
  int worst_joint_robot = -1;    // the robot behind angle_margin_rad (circle: gap start)
  int worst_joint_other = -1;    // circle only: the robot at the gap's end
  std::vector<FittedRun> runs;   // empty for the circle
  double circle_radius_m = 0.0;  // circle only
  Vec2 circle_centre_W = Vec2::Zero();
};

struct OrientationCheck {
  bool passed = false;
  double margin_rad = 0.0;  // eps_a - |error_rad|
  // How far the fitted shape is turned from the desired one at heading h (CCW positive): the
  // weighted mean signed angle of fitted minus desired run directions (runs weighted by edge count;
  // modulo pi for a one-run shape, a line of robots being the same line either way round); for
  // the circle the mean of the robots' bearings from the fitted centre minus their desired
  // bearings, i.e. where the fitted polygon puts the conductor's slot against h.
  double error_rad = 0.0;
};

struct Definition1Result {
  bool in_formation = false;
  // Why the input cannot be judged (unknown or duplicate id, bad tolerance, ...); when set, every
  // check is failed and `failed` repeats it.
  std::optional<std::string> input_problem;
  DispersionCheck dispersion;
  ShapeCheck shape;
  OrientationCheck orientation;
  // Empty iff in_formation; otherwise one line naming each failed criterion and by how much,
  // e.g. "shape: robot 3 is 0.091 m from its fitted run (eps_d2 0.070)".
  std::string failed;
};

// Judges the robots with ids `live_ids` (any order; the chain is assign_chain of them sorted)
// against `formation` at spacing d_desired_m and desired heading heading_W_rad (the conductor's
// yaw). `robots_W` may be in any order and may hold robots that are not live; each live id must
// appear exactly once.
Definition1Result evaluate_definition1(const std::vector<RobotPosition>& robots_W,
                                       const formation::FormationDef& formation,
                                       const std::vector<int>& live_ids, double d_desired_m,
                                       double heading_W_rad,
                                       const Definition1Tolerances& tolerances = {});

}  // namespace formsim::scoring
