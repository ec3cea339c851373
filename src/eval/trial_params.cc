#include "eval/trial_params.h"

#include <algorithm>

#include "core/diagnostics.h"
#include "formation/library.h"

namespace formsim::eval {

control::ControllerParams controller_params_for(const model::World& w) {
  control::ControllerParams p;
  p.def = w.controller;
  p.d_desired_m = w.formation.d_desired_m;
  p.speed_max_m_s = std::min(w.controller.follower_speed_max_m_s, w.robot.max_speed_m_s);
  p.rspeed_max_rad_s = std::min(w.controller.rspeed_max_rad_s, w.robot.max_rspeed_rad_s);
  p.ptz = w.camera.ptz;
  p.body = model::body_geometry(w.robot);
  p.radio = w.radio;
  p.formations.custom = w.formation.custom;
  return p;
}

formation::FormationDef formation_for(const model::World& w, const std::string& name, int n) {
  formation::FormationLibrary lib{w.formation.custom};
  if (auto f = lib.lookup(name, n)) return *f;
  throw Error("unknown formation '" + name + "'");
}

}  // namespace formsim::eval
