// The runner's radio channel: who hears what, in which order, and the opt-in obstacle messages.
#include "eval/radio.h"

#include <gtest/gtest.h>

#include <map>
#include <vector>

namespace formsim::eval {
namespace {

control::Outbox all_three(int id, int turn_sign) {
  control::Outbox out;
  out.heartbeat = true;
  out.conductor = control::ConductorMessage{id, "line"};
  out.obstacle = control::ObstacleMessage{id, turn_sign};
  return out;
}

const std::vector<RadioChannel::Receiver> kThree = {
    {1, Vec2(0.0, 0.0)}, {2, Vec2(1.0, 0.0)}, {3, Vec2(2.0, 0.0)}};

// Every message reaches every robot but its sender, sorted by sender; obstacle messages are on
// the air only with obstacle_broadcast (without it the robot has no such channel).
TEST(RadioChannel, ObstacleMessagesGoOutOnlyWithTheBroadcastOn) {
  for (const bool on : {false, true}) {
    model::RadioSpec spec;
    spec.obstacle_broadcast = on;
    RadioChannel radio(spec, 1);
    radio.send(3, kThree[2].p_W, all_three(3, -1), 0.0);
    radio.send(1, kThree[0].p_W, all_three(1, 1), 0.0);
    std::map<int, control::Inbox> in;
    radio.deliver(0.0, kThree, in);
    ASSERT_EQ(in[2].heartbeats.size(), 2u);
    EXPECT_EQ(in[2].heartbeats[0].from_id, 1);  // sorted by sender, not by send order
    EXPECT_EQ(in[2].conductor.size(), 2u);
    EXPECT_EQ(in[1].heartbeats.size(), 1u);  // never to the sender
    if (!on) {
      EXPECT_TRUE(in[2].obstacles.empty());
      EXPECT_EQ(radio.stats().sent, 4);
      continue;
    }
    ASSERT_EQ(in[2].obstacles.size(), 2u);
    EXPECT_EQ(in[2].obstacles[0].from_id, 1);
    EXPECT_EQ(in[2].obstacles[0].turn_sign, 1);
    EXPECT_EQ(in[2].obstacles[1].from_id, 3);
    EXPECT_EQ(in[2].obstacles[1].turn_sign, -1);
    ASSERT_EQ(in[3].obstacles.size(), 1u);
    EXPECT_EQ(in[3].obstacles[0].from_id, 1);
    EXPECT_EQ(radio.stats().sent, 6);
    EXPECT_EQ(radio.stats().delivered, 12);
  }
}

// Latency and range hold for obstacle messages as for the others.
TEST(RadioChannel, ObstacleMessagesHaveTheLatencyAndRangeOfTheOthers) {
  model::RadioSpec spec;
  spec.obstacle_broadcast = true;
  spec.latency_s = 0.2;
  spec.range_m = 1.5;
  RadioChannel radio(spec, 1);
  control::Outbox out;
  out.obstacle = control::ObstacleMessage{1, 1};
  radio.send(1, kThree[0].p_W, out, 0.0);
  std::map<int, control::Inbox> early, late;
  radio.deliver(0.1, kThree, early);
  EXPECT_TRUE(early[2].obstacles.empty());
  radio.deliver(0.2, kThree, late);
  EXPECT_EQ(late[2].obstacles.size(), 1u);
  EXPECT_TRUE(late[3].obstacles.empty());  // 2 m away, beyond the range
  EXPECT_EQ(radio.stats().out_of_range, 1);
}

// A lossy channel drops obstacle messages like the others, from the receiver's seeded stream:
// the same seed gives the same receptions.
TEST(RadioChannel, LossIsSeededPerReceiver) {
  auto received = [](std::uint64_t seed) {
    model::RadioSpec spec;
    spec.obstacle_broadcast = true;
    spec.loss = 0.5;
    RadioChannel radio(spec, seed);
    std::vector<int> got;
    for (int tick = 0; tick < 40; ++tick) {
      control::Outbox out;
      out.obstacle = control::ObstacleMessage{1, 1};
      radio.send(1, kThree[0].p_W, out, 0.1 * tick);
      std::map<int, control::Inbox> in;
      radio.deliver(0.1 * tick, kThree, in);
      got.push_back(static_cast<int>(in[2].obstacles.size()));
    }
    return got;
  };
  const std::vector<int> a = received(7);
  EXPECT_EQ(a, received(7));
  int n = 0;
  for (int v : a) n += v;
  EXPECT_GT(n, 5);
  EXPECT_LT(n, 35);
}

}  // namespace
}  // namespace formsim::eval
