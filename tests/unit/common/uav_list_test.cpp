#include "common/uav_list.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace hfc {
namespace {

std::string refusal(const std::string& text, int n = 6) {
  try {
    parse_uav_list(text, n);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(UavList, ReadsIdsRangesAndMixes) {
  EXPECT_EQ(parse_uav_list("3", 6), (std::vector<int>{3}));
  EXPECT_EQ(parse_uav_list("1-6", 6), (std::vector<int>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(parse_uav_list("5,1-2,4", 6), (std::vector<int>{1, 2, 4, 5}));
  EXPECT_EQ(parse_uav_list("2-2", 6), (std::vector<int>{2}));
  EXPECT_EQ(parse_uav_list("1-100", 100).size(), 100u);
}

TEST(UavList, RefusesWithTheReason) {
  EXPECT_EQ(refusal(""), "an empty list of UAVs");
  EXPECT_EQ(refusal("1,,2"), "'1,,2': an empty item");
  EXPECT_EQ(refusal("1,"), "'1,': an empty item");
  EXPECT_EQ(refusal("a"), "'a': 'a' is not a UAV id (a positive integer)");
  EXPECT_EQ(refusal("-3"), "'-3': '' is not a UAV id (a positive integer)");
  EXPECT_EQ(refusal("1-"), "'1-': '' is not a UAV id (a positive integer)");
  EXPECT_EQ(refusal("0"), "'0': UAV 0 is not in the scenario's 1..6");
  EXPECT_EQ(refusal("2-7"), "'2-7': UAV 7 is not in the scenario's 1..6");
  EXPECT_EQ(refusal("99999999999"), "'99999999999': '99999999999' is not a UAV id (a positive integer)");
  EXPECT_EQ(refusal("4-2"), "'4-2': a range must go up");
  EXPECT_EQ(refusal("1-3,2"), "'1-3,2': UAV 2 is given twice");
  EXPECT_EQ(refusal("1-2-3"), "'1-2-3': '2-3' is not a UAV id (a positive integer)");
}

TEST(UavList, TextReadsBackToTheSameIds) {
  EXPECT_EQ(uav_list_text({1, 2, 3, 5}), "1-3,5");
  EXPECT_EQ(uav_list_text({4}), "4");
  EXPECT_EQ(uav_list_text({1, 3, 5, 6}), "1,3,5-6");
  for (const std::vector<int>& ids : {std::vector<int>{1, 2, 3, 5}, {2, 4, 6}, {1, 2, 3, 4, 5, 6}})
    EXPECT_EQ(parse_uav_list(uav_list_text(ids), 6), ids);
}

TEST(UavList, GroupsConsecutively) {
  const std::vector<int> six{1, 2, 3, 4, 5, 6};
  EXPECT_EQ(group_uavs(six, 1).size(), 6u);
  EXPECT_EQ(group_uavs(six, 4), (std::vector<std::vector<int>>{{1, 2, 3, 4}, {5, 6}}));
  EXPECT_EQ(group_uavs(six, 6), (std::vector<std::vector<int>>{six}));
  EXPECT_EQ(group_uavs(six, 10), (std::vector<std::vector<int>>{six}));
  EXPECT_EQ(group_uavs({2, 5}, 1), (std::vector<std::vector<int>>{{2}, {5}}));
  EXPECT_THROW(group_uavs(six, 0), std::invalid_argument);
}

}  // namespace
}  // namespace hfc
