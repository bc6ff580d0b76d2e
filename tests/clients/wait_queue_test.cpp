// Inputs waiting for their transform: used when it comes, given up with the last reason after the deadline.
#include <gtest/gtest.h>

#include "followahead/bridge/wait_queue.hpp"

namespace {

using followahead::bridge::WaitQueue;
using Try = WaitQueue<int>::Try;

TEST(WaitQueue, UsesAnEntryOnceItsTransformComesAndGivesUpLateOnes) {
  WaitQueue<int> q(8);
  std::vector<std::pair<int, std::string>> given_up;
  auto give_up = [&](int& v, const std::string& reason, const std::string& detail) {
    given_up.emplace_back(v, reason + ": " + detail);
  };
  q.push(1, 0.2, "transform stale", "waiting", give_up);
  q.push(2, 0.3, "transform stale", "waiting", give_up);
  double tf_until = 0.0;  // the transform is known up to this stamp
  std::vector<int> used;
  auto attempt = [&](int& v, std::string& reason, std::string& detail) {
    if (v <= tf_until) {
      used.push_back(v);
      return Try::Done;
    }
    reason = "transform stale";
    detail = "newest transform at " + std::to_string(tf_until);
    return Try::Wait;
  };
  q.retry(0.1, attempt, give_up);
  EXPECT_TRUE(used.empty());
  tf_until = 1.0;
  q.retry(0.15, attempt, give_up);
  EXPECT_EQ(used, (std::vector<int>{1}));
  tf_until = 1.5;
  q.retry(0.31, attempt, give_up);  // 2 is past its deadline and still waiting
  ASSERT_EQ(given_up.size(), 1u);
  EXPECT_EQ(given_up[0].first, 2);
  EXPECT_EQ(given_up[0].second, "transform stale: newest transform at 1.500000");
  EXPECT_EQ(q.size(), 0u);
}

TEST(WaitQueue, AFullQueueGivesUpItsOldest) {
  WaitQueue<int> q(2);
  std::vector<int> given_up;
  auto give_up = [&](int& v, const std::string&, const std::string& detail) {
    given_up.push_back(v);
    EXPECT_NE(detail.find("queue full"), std::string::npos);
  };
  for (int i = 1; i <= 4; ++i) q.push(i, 10.0, "r", "d", give_up);
  EXPECT_EQ(given_up, (std::vector<int>{1, 2}));
  EXPECT_EQ(q.size(), 2u);
}

}  // namespace
