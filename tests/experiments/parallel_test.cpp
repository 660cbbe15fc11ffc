// Grouping executions into batches: every index once, in order within a group, groups of one key
// only, none wider than the key allows.

#include <gtest/gtest.h>

#include "repmon/experiments/parallel.hpp"

namespace repmon::experiments {
namespace {

TEST(GroupByKey, GroupsIndicesOfOneKeyUpToItsWidthInOrder) {
  // Keys 0, 1, 2 repeating (as repmon simulate cycles its tasks); key 2 may not be batched.
  const auto key = [](long i) { return static_cast<std::size_t>(i % 3); };
  const auto width = [](std::size_t k) { return k == 2 ? 1 : 4; };
  const std::vector<std::vector<long>> groups = GroupByKey(14, key, width);
  const std::vector<std::vector<long>> expected = {{0, 3, 6, 9}, {1, 4, 7, 10}, {2},  {5},
                                                   {8},          {11},          {12}, {13}};
  EXPECT_EQ(groups, expected);
}

TEST(GroupByKey, NoIndicesNoGroupsAndAWidthBelowOneIsOne) {
  EXPECT_TRUE(GroupByKey(
                  0, [](long) { return std::size_t{0}; }, [](std::size_t) { return 4; })
                  .empty());
  const auto groups = GroupByKey(
      2, [](long) { return std::size_t{0}; }, [](std::size_t) { return 0; });
  EXPECT_EQ(groups, (std::vector<std::vector<long>>{{0}, {1}}));
}

}  // namespace
}  // namespace repmon::experiments
