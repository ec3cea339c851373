#include "eval/formation_scoring.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "eval/trial_params.h"
#include "scoring/definition1.h"

namespace formsim::eval {

namespace {

// Whether the segment a-b (in the footprint's frame) meets the rectangle [lo, hi] (slab test).
bool segment_meets_rect(const Vec2& a, const Vec2& b, const Vec2& lo, const Vec2& hi) {
  double t0 = 0.0, t1 = 1.0;
  const Vec2 d = b - a;
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double s0 = (lo[k] - a[k]) / d[k], s1 = (hi[k] - a[k]) / d[k];
    if (s0 > s1) std::swap(s0, s1);
    t0 = std::max(t0, s0);
    t1 = std::min(t1, s1);
    if (t0 > t1) return false;
  }
  return true;
}

// Whether the segment a-b meets the disc of radius r about the origin.
bool segment_meets_disc(const Vec2& a, const Vec2& b, double r) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp(-a.dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + t * d).norm() <= r;
}

}  // namespace

FormationScoring::FormationScoring(const model::World& world)
    : world_(world), phase_ft2_{std::nullopt} {
  for (const model::Obstacle& o : world.obstacles) {
    Footprint f;
    switch (o.shape) {
      case model::ObstacleShape::box:
        f.hi = 0.5 * o.box_size_m.head<2>();
        f.lo = -f.hi;
        break;
      case model::ObstacleShape::cylinder:
        f.round = true;
        f.radius_m = o.cylinder_radius_m;
        break;
      case model::ObstacleShape::mesh: {
        f.lo = Vec2::Constant(std::numeric_limits<double>::infinity());
        f.hi = -f.lo;
        for (const model::MeshPart& part : o.mesh.parts)
          for (const Vec3f& p : part.positions_m) {
            f.lo = f.lo.cwiseMin(p.head<2>().cast<double>());
            f.hi = f.hi.cwiseMax(p.head<2>().cast<double>());
          }
        if (!(f.lo.x() <= f.hi.x())) f.lo = f.hi = Vec2::Zero();  // no vertices
        break;
      }
    }
    footprints_.push_back(f);
  }
}

void FormationScoring::start_event_phase() {
  phase_ft2_.push_back(std::nullopt);
  phase_waits_for_break_ = false;
}

void FormationScoring::start_obstacle_phase(double travel_m) {
  if (obstacle_phase_started_) return;
  obstacle_phase_started_ = true;
  phase_ft2_.push_back(std::nullopt);
  phase_waits_for_break_ = true;
  phase_start_travel_m_ = travel_m;
}

void FormationScoring::score(const TruthTick& truth, io::TrialRecord& record) {
  const double t = truth.t_s;
  const double d = world_.formation.d_desired_m;
  const double conductor_travel_m = truth.conductor_travel_m;
  const auto& chain = truth.chain;
  // Simple in-formation test: every follower of the true chain within eps_d1 of the desired
  // distance to its friend, and the friend's bearing within eps_a of camangle. Like Definition 1
  // it judges positions against the formation's heading (the conductor's), not each robot's own
  // heading.
  bool in_formation = true;
  double max_de = 0.0, max_be = 0.0;
  const double heading = truth.heading_W_rad;
  for (const auto& slot : chain) {
    if (slot.conductor) continue;
    const Pose2 me = truth.pose_W(slot.id);
    const Pose2 shape_frame{me.x_m, me.y_m, heading};
    const Vec2 rel = shape_frame.to_local(truth.pose_W(slot.friend_id).position());
    const double de_signed = rel.norm() - d;
    const double be_signed = wrap_angle_rad(std::atan2(rel.y(), rel.x()) - slot.camangle_rad);
    record.links.push_back({t, slot.id, slot.friend_id, de_signed, be_signed});
    const double de = std::abs(de_signed);
    const double be = std::abs(be_signed);
    max_de = std::max(max_de, de);
    max_be = std::max(max_be, be);
    if (record.summary.time_to_form_s) {  // holding the formation, not forming it
      ErrorSums& e = error_sums_[slot.id];
      ++e.ticks;
      e.de2 += de * de;
      e.be2 += be * be;
    }
    if (de >= world_.evaluation.eps_d1_frac * d || be >= world_.evaluation.eps_a_rad)
      in_formation = false;
  }
  // Definition 1 decides (the per-link test above is kept as a diagnostic column).
  std::vector<scoring::RobotPosition> positions;
  std::vector<int> ids;
  for (const auto& slot : chain) {
    const Pose2 p = truth.pose_W(slot.id);
    positions.push_back({slot.id, p.x_m, p.y_m});
    ids.push_back(slot.id);
  }
  scoring::Definition1Tolerances tol;
  tol.eps_d1_m = world_.evaluation.eps_d1_frac * d;
  tol.eps_d2_m = world_.evaluation.eps_d2_frac * d;
  tol.eps_a_rad = world_.evaluation.eps_a_rad;
  const scoring::Definition1Result def1 = scoring::evaluate_definition1(
      positions, formation_for(world_, truth.formation, static_cast<int>(ids.size())), ids, d,
      heading, tol);
  const bool links_in_place = in_formation;
  in_formation = def1.in_formation;
  record.formation.push_back({t, conductor_travel_m, truth.formation,
                              static_cast<int>(chain.size()), in_formation, links_in_place, max_de,
                              max_be, def1.dispersion.margin_m, def1.shape.distance_margin_m,
                              def1.shape.angle_margin_rad, def1.orientation.margin_rad});
  // An obstacle between a follower and its friend has met the formation, whether or not the
  // conductor had it ahead.
  if (!obstacle_phase_started_) {
    for (const auto& slot : chain) {
      if (slot.conductor || obstacle_phase_started_) continue;
      const Vec2 a_W = truth.pose_W(slot.id).position();
      const Vec2 b_W = truth.pose_W(slot.friend_id).position();
      for (std::size_t i = 0; i < footprints_.size() && !obstacle_phase_started_; ++i) {
        const Pose2& pose = world_.obstacles[i].pose_W;
        const Footprint& f = footprints_[i];
        const Vec2 a = pose.to_local(a_W), b = pose.to_local(b_W);
        if (f.round ? segment_meets_disc(a, b, f.radius_m) : segment_meets_rect(a, b, f.lo, f.hi)) {
          record.summary.events.push_back({-1, t, conductor_travel_m,
                                           "an obstacle cuts the link " + std::to_string(slot.id) +
                                               " -> " + std::to_string(slot.friend_id)});
          start_obstacle_phase(conductor_travel_m);
        }
      }
    }
  }
  if (phase_waits_for_break_ && !in_formation) phase_waits_for_break_ = false;
  if (!phase_ft2_.back() && in_formation && !phase_waits_for_break_)
    phase_ft2_.back() = conductor_travel_m;
  if (phase_ft2_.front()) {
    ++ticks_after_ft2_;
    if (in_formation) ++in_formation_after_ft2_;
  }
  auto& sum = record.summary;
  if (in_formation && !sum.time_to_form_s) sum.time_to_form_s = t;
  if (sum.time_to_form_s) {
    if (was_in_formation_ && !in_formation) {
      ++sum.times_lost;
      out_since_s_ = t;
    }
    if (!in_formation)
      sum.longest_out_spell_s = std::max(sum.longest_out_spell_s, t - out_since_s_);
  }
  was_in_formation_ = in_formation;
  track_spins(truth, sum);
}

void FormationScoring::track_spins(const TruthTick& truth, io::TrialSummary& sum) {
  for (const auto& slot : truth.chain) {
    const Pose2 p = truth.pose_W(slot.id);
    const auto [it, first] = spins_.try_emplace(slot.id, SpinTrack{p, truth.t_s, std::nullopt});
    if (first) continue;
    SpinTrack& track = it->second;
    const double dt = truth.t_s - track.last_t_s;  // > 0: one control tick
    const double moved_m = (p.position() - track.last.position()).norm();
    const double turned_rad = std::abs(wrap_angle_rad(p.yaw_rad - track.last.yaw_rad));
    if (moved_m < kSpinMaxSpeed_m_s * dt && turned_rad > kSpinMinRate_rad_s * dt) {
      if (!track.since_s) track.since_s = track.last_t_s;
      const double spell = truth.t_s - *track.since_s;
      if (!sum.longest_spin || spell > sum.longest_spin->duration_s)
        sum.longest_spin = io::TrialSummary::Spin{spell, slot.id, *track.since_s};
    } else {
      track.since_s.reset();
    }
    track.last = p;
    track.last_t_s = truth.t_s;
  }
}

bool FormationScoring::finish(io::TrialSummary& s) {
  if (phase_waits_for_break_) phase_ft2_.back() = phase_start_travel_m_;  // never broke
  s.ft2_m = phase_ft2_;
  if (phase_ft2_.front() && ticks_after_ft2_ > 0)
    s.pct_in_formation_after_ft2 = 100.0 * in_formation_after_ft2_ / ticks_after_ft2_;
  s.robot_errors.clear();
  for (const auto& [id, e] : error_sums_)
    s.robot_errors.push_back({id, e.ticks, std::sqrt(e.de2 / e.ticks), std::sqrt(e.be2 / e.ticks)});
  return std::all_of(phase_ft2_.begin(), phase_ft2_.end(),
                     [](const auto& f) { return f.has_value(); });
}

}  // namespace formsim::eval
