#include "eval/radio.h"

#include <algorithm>

namespace formsim::eval {

RadioChannel::RadioChannel(const model::RadioSpec& spec, std::uint64_t seed)
    : spec_(spec), seed_(seed) {}

void RadioChannel::send(int from_id, const Vec2& p_W, const control::Outbox& out, double t_s) {
  if (out.heartbeat) {
    queue_.push_back({t_s, from_id, p_W, Kind::heartbeat, {}});
    ++stats_.sent;
  }
  if (out.conductor) {
    queue_.push_back({t_s, from_id, p_W, Kind::conductor, out.conductor->formation});
    ++stats_.sent;
  }
  if (out.obstacle && spec_.obstacle_broadcast) {
    queue_.push_back({t_s, from_id, p_W, Kind::obstacle, {}, out.obstacle->turn_sign});
    ++stats_.sent;
  }
}

void RadioChannel::deliver(double t_s, const std::vector<Receiver>& receivers,
                           std::map<int, control::Inbox>& inboxes) {
  constexpr double kEps = 1e-9;
  auto due = [&](const Message& m) { return m.sent_s + spec_.latency_s <= t_s + kEps; };
  for (const Message& m : queue_) {
    if (!due(m)) continue;
    for (const Receiver& r : receivers) {
      if (r.id == m.from_id) continue;
      if (spec_.range_m > 0.0 && (r.p_W - m.from_W).norm() > spec_.range_m) {
        ++stats_.out_of_range;
        continue;
      }
      // A blocked reception draws nothing from the loss stream.
      if (faults_ && faults_->radio_blocked(m.from_id, r.id)) {
        ++stats_.blocked;
        continue;
      }
      if (spec_.loss > 0.0) {
        auto it = loss_rng_.find(r.id);
        if (it == loss_rng_.end())
          it = loss_rng_.emplace(r.id, RngStream::for_purpose(seed_, 0, r.id, "radio_loss")).first;
        if (it->second.bernoulli(spec_.loss)) {
          ++stats_.lost;
          continue;
        }
      }
      control::Inbox& in = inboxes[r.id];
      switch (m.kind) {
        case Kind::heartbeat:
          in.heartbeats.push_back({m.from_id});
          break;
        case Kind::conductor:
          in.conductor.push_back({m.from_id, m.formation});
          break;
        case Kind::obstacle:
          in.obstacles.push_back({m.from_id, m.turn_sign});
          break;
      }
      ++stats_.delivered;
    }
  }
  std::erase_if(queue_, due);
  for (auto& [id, in] : inboxes) {
    std::stable_sort(in.heartbeats.begin(), in.heartbeats.end(),
                     [](const auto& a, const auto& b) { return a.from_id < b.from_id; });
    std::stable_sort(in.conductor.begin(), in.conductor.end(),
                     [](const auto& a, const auto& b) { return a.from_id < b.from_id; });
    std::stable_sort(in.obstacles.begin(), in.obstacles.end(),
                     [](const auto& a, const auto& b) { return a.from_id < b.from_id; });
  }
}

}  // namespace formsim::eval
