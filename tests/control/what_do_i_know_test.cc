#include "control/what_do_i_know.h"

#include <gtest/gtest.h>

namespace formsim::control {
namespace {

Inbox heartbeats(std::initializer_list<int> ids) {
  Inbox in;
  for (int id : ids) in.heartbeats.push_back({id});
  return in;
}

WhatDoIKnow robot(int id, const std::string& formation) {
  WhatDoIKnow k;
  k.my_id = id;
  k.formation = formation;
  return k;
}

const formation::FormationLibrary kLib{};

TEST(ChannelNListener, CountsLiveIdsAndLessThanMe) {
  WhatDoIKnow k = robot(5, "line");
  channel_n_listener(k, heartbeats({2, 9, 7}), 0.0, 1.0, kLib);
  EXPECT_EQ(k.n, 4);
  EXPECT_EQ(k.less_than_me, 1);  // only id 2 is lower: ids need not be consecutive
  EXPECT_FALSE(k.slot.conductor);
  EXPECT_EQ(k.slot.friend_id, 7);  // left cadre follows the next higher id
  EXPECT_NEAR(k.slot.camangle_rad, -kPi / 2, 1e-12);
}

TEST(ChannelNListener, PromotesWhenLessThanMeIsHalfN) {
  WhatDoIKnow k = robot(3, "diamond");
  channel_n_listener(k, heartbeats({1, 2, 4, 5}), 0.0, 1.0, kLib);
  EXPECT_EQ(k.n, 5);
  EXPECT_TRUE(k.slot.conductor);  // lessThanMe = 2 = floor(5/2)
  EXPECT_EQ(k.slot.friend_id, -1);
  // Robot 5 stops sending: after the timeout N = 4 and lessThanMe = 2 = floor(4/2) still leads.
  channel_n_listener(k, heartbeats({1, 2, 4}), 0.9, 1.0, kLib);
  EXPECT_EQ(k.n, 5);  // not yet timed out
  channel_n_listener(k, heartbeats({1, 2, 4}), 1.05, 1.0, kLib);
  EXPECT_EQ(k.n, 4);
  EXPECT_TRUE(k.slot.conductor);
  // Robot 1 goes too: among {2, 3, 4} robot 3 has lessThanMe 1 = floor(3/2) and still leads.
  channel_n_listener(k, heartbeats({2, 4}), 2.2, 1.0, kLib);
  EXPECT_EQ(k.n, 3);
  EXPECT_EQ(k.less_than_me, 1);
  EXPECT_TRUE(k.slot.conductor);
}

TEST(ChannelNListener, DemotionAndLateComer) {
  WhatDoIKnow k = robot(3, "line");
  channel_n_listener(k, heartbeats({1, 2, 4}), 0.0, 1.0, kLib);
  EXPECT_TRUE(k.slot.conductor);  // N = 4, lessThanMe = 2
  // A late-comer with id 0 joins: N = 5, lessThanMe = 3 != 2: robot 3 becomes a follower of
  // the new conductor (id 2, lessThanMe 2) on its right, seen to its left at +90 deg.
  channel_n_listener(k, heartbeats({0, 1, 2, 4}), 0.2, 1.0, kLib);
  EXPECT_EQ(k.n, 5);
  EXPECT_FALSE(k.slot.conductor);
  EXPECT_EQ(k.slot.friend_id, 2);
  EXPECT_NEAR(k.slot.camangle_rad, kPi / 2, 1e-12);
}

TEST(ChannelNListener, ConductorDeathPromotesNextMiddleId) {
  // Six robots in a circle, conductor 4 dies; among {1, 2, 3, 5, 6} the middle (lessThanMe 2)
  // is robot 3.
  WhatDoIKnow k = robot(3, "circle");
  channel_n_listener(k, heartbeats({1, 2, 4, 5, 6}), 0.0, 1.0, kLib);
  EXPECT_FALSE(k.slot.conductor);
  EXPECT_EQ(k.slot.friend_id, 4);
  channel_n_listener(k, heartbeats({1, 2, 5, 6}), 0.5, 1.0, kLib);
  channel_n_listener(k, heartbeats({1, 2, 5, 6}), 1.1, 1.0, kLib);
  EXPECT_EQ(k.n, 5);
  EXPECT_TRUE(k.slot.conductor);
}

TEST(ChannelCListener, AdoptsTheConductorsFormation) {
  WhatDoIKnow k = robot(2, "line");
  channel_n_listener(k, heartbeats({1, 3, 4}), 0.0, 1.0, kLib);
  EXPECT_EQ(k.slot.friend_id, 3);
  Inbox in;
  in.conductor.push_back({3, "column"});
  EXPECT_TRUE(channel_c_listener(k, in, kLib));
  EXPECT_EQ(k.formation, "column");
  // In the column the conductor is the lowest id and robot 2 takes the friend on its other side.
  EXPECT_EQ(k.slot.friend_id, 1);
  EXPECT_NEAR(k.slot.camangle_rad, 0.0, 1e-12);
  EXPECT_FALSE(channel_c_listener(k, in, kLib));  // no change the second time
}

TEST(ChannelCListener, BelievesTheRobotThatLeadsWhatItAnnounces) {
  WhatDoIKnow k = robot(4, "line");
  channel_n_listener(k, heartbeats({1, 2, 3}), 0.0, 1.0, kLib);
  // Two claims: robot 2 announces "line", which by my table of ids 1..4 robot 3 leads, not 2;
  // robot 3 announces "wedge", which it does lead. The lower id does not win by itself.
  Inbox in;
  in.conductor.push_back({2, "line"});
  in.conductor.push_back({3, "wedge"});
  EXPECT_TRUE(channel_c_listener(k, in, kLib));
  EXPECT_EQ(k.formation, "wedge");
  EXPECT_EQ(k.slot.friend_id, 3);
  EXPECT_NEAR(k.slot.camangle_rad, kPi / 4, 1e-12);
}

TEST(ChannelCListener, UnknownFormationIsIgnored) {
  WhatDoIKnow k = robot(2, "line");
  channel_n_listener(k, heartbeats({1, 3}), 0.0, 1.0, kLib);
  Inbox in;
  in.conductor.push_back({2, "blob"});
  EXPECT_FALSE(channel_c_listener(k, in, kLib));
  EXPECT_EQ(k.formation, "line");
}

}  // namespace
}  // namespace formsim::control
