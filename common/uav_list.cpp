#include "common/uav_list.hpp"

#include <algorithm>
#include <stdexcept>

namespace hfc {
namespace {

int id_of(const std::string& part, const std::string& item, int n) {
  if (part.empty() || part.size() > 9 || part.find_first_not_of("0123456789") != std::string::npos)
    throw std::invalid_argument("'" + item + "': '" + part + "' is not a UAV id (a positive integer)");
  const int id = std::stoi(part);
  if (id < 1 || id > n)
    throw std::invalid_argument("'" + item + "': UAV " + part + " is not in the scenario's 1.." + std::to_string(n));
  return id;
}

}  // namespace

std::vector<int> parse_uav_list(const std::string& text, int n) {
  if (text.empty()) throw std::invalid_argument("an empty list of UAVs");
  std::vector<int> ids;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) throw std::invalid_argument("'" + text + "': an empty item");
    const std::size_t dash = item.find('-');
    if (dash == std::string::npos) {
      ids.push_back(id_of(item, item, n));
    } else {
      const int lo = id_of(item.substr(0, dash), item, n), hi = id_of(item.substr(dash + 1), item, n);
      if (hi < lo) throw std::invalid_argument("'" + item + "': a range must go up");
      for (int i = lo; i <= hi; ++i) ids.push_back(i);
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  std::sort(ids.begin(), ids.end());
  if (const auto d = std::adjacent_find(ids.begin(), ids.end()); d != ids.end())
    throw std::invalid_argument("'" + text + "': UAV " + std::to_string(*d) + " is given twice");
  return ids;
}

std::string uav_list_text(const std::vector<int>& ids) {
  std::string out;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(ids[i]);
    if (j > i) {
      out += '-';
      out += std::to_string(ids[j]);
    }
    i = j + 1;
  }
  return out;
}

std::vector<std::vector<int>> group_uavs(const std::vector<int>& ids, int per_group) {
  if (per_group < 1) throw std::invalid_argument("agents per process must be at least 1");
  std::vector<std::vector<int>> groups;
  for (std::size_t i = 0; i < ids.size(); i += static_cast<std::size_t>(per_group))
    groups.emplace_back(ids.begin() + static_cast<std::ptrdiff_t>(i),
                        ids.begin() + static_cast<std::ptrdiff_t>(std::min(ids.size(), i + static_cast<std::size_t>(per_group))));
  return groups;
}

}  // namespace hfc
