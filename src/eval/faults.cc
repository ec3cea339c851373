#include "eval/faults.h"

#include <algorithm>

namespace formsim::eval {
namespace {

bool names(const model::FaultSpec& f, int id) {
  return f.robots.empty() || std::find(f.robots.begin(), f.robots.end(), id) != f.robots.end();
}

// The partition group of `id`: its index in groups, or groups.size() for the unnamed rest.
std::size_t group_of(const model::FaultSpec& f, int id) {
  for (std::size_t g = 0; g < f.groups.size(); ++g)
    if (std::find(f.groups[g].begin(), f.groups[g].end(), id) != f.groups[g].end()) return g;
  return f.groups.size();
}

}  // namespace

void Faults::start(int event_index, const model::FaultSpec& spec, double t_s) {
  ActiveFault a{event_index, spec, std::nullopt};
  if (spec.duration_s) a.end_s = t_s + *spec.duration_s;
  active_.push_back(std::move(a));
}

std::vector<ActiveFault> Faults::take_ended(double t_s) {
  constexpr double kEps = 1e-9;  // as the events' triggers: times are whole physics steps
  std::vector<ActiveFault> ended;
  std::erase_if(active_, [&](ActiveFault& a) {
    if (!a.end_s || t_s < *a.end_s - kEps) return false;
    ended.push_back(std::move(a));
    return true;
  });
  return ended;
}

bool Faults::affects(model::FaultKind kind, int id) const {
  return std::any_of(active_.begin(), active_.end(), [&](const ActiveFault& a) {
    return a.spec.kind == kind && names(a.spec, id);
  });
}

bool Faults::motor_failed(int id, model::Wheel wheel) const {
  return std::any_of(active_.begin(), active_.end(), [&](const ActiveFault& a) {
    return a.spec.kind == model::FaultKind::motor_failure && a.spec.wheel == wheel &&
           names(a.spec, id);
  });
}

bool Faults::radio_blocked(int from_id, int to_id) const {
  for (const ActiveFault& a : active_) {
    if (a.spec.kind == model::FaultKind::radio_jamming && names(a.spec, to_id)) return true;
    if (a.spec.kind == model::FaultKind::radio_partition &&
        group_of(a.spec, from_id) != group_of(a.spec, to_id))
      return true;
  }
  return false;
}

}  // namespace formsim::eval
