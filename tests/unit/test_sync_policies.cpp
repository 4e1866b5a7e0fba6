// The sync policy classes on their own: what they consume, and when they wait.
#include <gtest/gtest.h>

#include "percept/messages.hpp"
#include "percept/runtime/sync_policy.hpp"

namespace percept {
namespace {

InputQueue queue_of(std::initializer_list<Timestamp> times, Timestamp complete_before) {
  InputQueue q;
  for (Timestamp t : times) q.queue.push_back(Packet::make(t, Flag{true}));
  q.complete_before = complete_before;
  return q;
}

TEST(SyncPolicy, ExactWaitsUntilEveryInputIsCompletePastTheTimestamp) {
  auto policy = make_sync_policy(SyncSpec{"exact", 0, 0});
  std::vector<InputQueue> in{queue_of({10}, 11), queue_of({}, 10)};
  EXPECT_FALSE(policy->next(in).has_value()) << "input 1 may still deliver a packet at 10";
  in[1].complete_before = 11;
  auto set = policy->next(in);
  ASSERT_TRUE(set.has_value());
  EXPECT_EQ(set->timestamp, 10);
  EXPECT_FALSE(set->packets[0].empty());
  EXPECT_TRUE(set->packets[1].empty());
  EXPECT_TRUE(in[0].queue.empty());
}

TEST(SyncPolicy, NearestWaitsForTheToleranceWindowToClose) {
  auto policy = make_sync_policy(SyncSpec{"nearest", 5, 0});
  std::vector<InputQueue> in{queue_of({100}, 101), queue_of({97}, 105)};
  EXPECT_FALSE(policy->next(in).has_value()) << "a packet at 105 would be as near as the one at 97";
  in[1].queue.push_back(Packet::make(104, Flag{false}));
  in[1].complete_before = 106;
  auto set = policy->next(in);
  ASSERT_TRUE(set.has_value());
  EXPECT_EQ(set->packets[1].timestamp(), 97) << "97 is 3 away, 104 is 4 away";
}

TEST(SyncPolicy, LatestHoldsAValueAcrossSets) {
  auto policy = make_sync_policy(SyncSpec{"latest", 0, 1});
  std::vector<InputQueue> in{queue_of({5}, 100), queue_of({10, 20}, 21)};
  auto first = policy->next(in);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->timestamp, 10);
  EXPECT_EQ(first->packets[0].timestamp(), 5);
  auto second = policy->next(in);
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->packets[0].timestamp(), 5) << "held from before";
}

TEST(SyncPolicy, ExhaustedOnlyWhenTheDrivingInputsHaveEnded) {
  auto exact = make_sync_policy(SyncSpec{"exact", 0, 0});
  std::vector<InputQueue> in{queue_of({}, kTimestampMax), queue_of({}, 50)};
  EXPECT_FALSE(exact->exhausted(in));
  in[1].complete_before = kTimestampMax;
  EXPECT_TRUE(exact->exhausted(in));
  auto latest = make_sync_policy(SyncSpec{"latest", 0, 0});
  std::vector<InputQueue> driven{queue_of({}, kTimestampMax), queue_of({3}, 4)};
  EXPECT_TRUE(latest->exhausted(driven)) << "the primary has ended; the other input cannot start a set";
}

TEST(SyncPolicy, UnknownPolicyNameIsRefused) { EXPECT_THROW(make_sync_policy(SyncSpec{"fuzzy", 0, 0}), std::invalid_argument); }

}  // namespace
}  // namespace percept
