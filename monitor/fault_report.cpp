#include "monitor/fault_report.hpp"

#include <sstream>

namespace hfc::monitor {
namespace {

void link(std::ostringstream& os, const FaultReport::Link& l) {
  os << "\"dropped_iid\": " << l.dropped_iid << ", \"dropped_burst\": " << l.dropped_burst
     << ", \"dropped_blackout\": " << l.dropped_blackout;
}

}  // namespace

std::string FaultReport::to_json() const {
  std::ostringstream os;
  os << "{\"seed\": " << seed << ", \"edges\": {";
  bool first = true;
  for (const auto& [e, v] : edges) {
    os << (first ? "" : ", ") << "\"" << e.first << "->" << e.second << "\": {";
    link(os, v);
    os << ", \"stale_steps\": " << v.stale_steps << "}";
    first = false;
  }
  os << "}, \"command\": {";
  first = true;
  for (const auto& [id, v] : command) {
    os << (first ? "" : ", ") << "\"" << id << "\": {";
    link(os, v);
    os << ", \"held\": " << v.held << ", \"failsafe\": " << v.failsafe << "}";
    first = false;
  }
  os << "}, \"state\": {";
  first = true;
  for (const auto& [id, v] : state) {
    os << (first ? "" : ", ") << "\"" << id << "\": {";
    link(os, v);
    os << ", \"predicted_steps\": " << v.predicted_steps << ", \"resyncs\": " << v.resyncs << "}";
    first = false;
  }
  os << "}, \"rejected\": {";
  first = true;
  for (const auto& [r, v] : rejected) {
    os << (first ? "" : ", ") << "\"" << r << "\": " << v;
    first = false;
  }
  os << "}}";
  return os.str();
}

}  // namespace hfc::monitor
