#pragma once
// What the laser and the sonar show around the body, as the controller's rules ask it: the
// nearest range in a cone, the nearest hit in the corridor the body drives into, whether an arc
// of motion keeps clear of the hits, an echo in a direction, and the free heading nearest a
// wanted one. All in the body frame B.
#include <optional>

#include "control/controller.h"

namespace formsim::control {

// Minimum laser range over the beams within [a - half_width, a + half_width] (rad in B);
// infinity without a laser.
double laser_min_in(const Observation& obs, double a, double half_width);

// The nearest laser hit ahead of the laser within the chassis' width plus margin_m on each side,
// as its distance ahead of the laser along B's x: what driving straight on runs into, the
// corners' share included, which a cone about straight ahead misses close in (a neighbour
// crossing 0.3 m ahead of a front corner is 45 deg off the heading). The laser's range when
// nothing is there; infinity without a laser.
double laser_min_in_corridor(const ControllerParams& p, const Observation& obs, double margin_m);

// Whether the chassis, driving the arc of tspeed and rspeed for duration_s, stays clear of every
// laser hit it closes on by margin_m (its laser-height outline against the hits of this scan,
// taken as fixed): what a corner swings into, which neither the cone nor the corridor sees (two
// robots turning in place corner to corner). A hit the motion moves away from or along does not
// count, so a robot beside a wall may drive along it and turn away from it. True without a laser.
bool laser_arc_clear(const ControllerParams& p, const Observation& obs, double tspeed_m_s,
                     double rspeed_rad_s, double duration_s, double margin_m);

// Whether a sonar transducer within sonar_stop_half_angle of `yaw_rad` (B frame) has an echo
// closer than sonar_stop_m.
bool sonar_echo_within(const ControllerParams& p, const Observation& obs, double yaw_rad);

// The heading (rad in B, within the laser's field of view) nearest to want_rad along which the
// robot's width is free of laser points (other than those of the robot at ignore_B) for reach_m;
// nullopt when none is. A want_rad outside the field of view is returned as it is (turn toward
// it first). With prefer_rad, of the free headings within tie_rad as near to want_rad as the
// nearest, the one nearest prefer_rad.
std::optional<double> free_direction_toward(const ControllerParams& p, const Observation& obs,
                                            double want_rad, double reach_m,
                                            const std::optional<Vec2>& ignore_B = std::nullopt,
                                            std::optional<double> prefer_rad = std::nullopt,
                                            double tie_rad = 0.0);

}  // namespace formsim::control
