#pragma once
// A set of UAV ids as a user types it: "3", "1-25", "1,3,5-9" (1-based, of a swarm of n).  For
// `hfc_agent --uavs` (several agents in one process) and `hfc_launch --agents-per-process`.
#include <string>
#include <vector>

namespace hfc {

/// The ids of `text`, ascending.  Throws std::invalid_argument with the reason: an empty list or item,
/// a part that is not a positive integer, a reversed range, an id outside 1..n, or an id given twice.
std::vector<int> parse_uav_list(const std::string& text, int n);

/// The shortest text parse_uav_list reads back as `ids` (ascending, distinct): {1,2,3,5} -> "1-3,5".
std::string uav_list_text(const std::vector<int>& ids);

/// `ids` in consecutive groups of at most `per_group` (the last may be smaller); per_group >= 1.
std::vector<std::vector<int>> group_uavs(const std::vector<int>& ids, int per_group);

}  // namespace hfc
