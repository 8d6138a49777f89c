#pragma once
// The live console of hfc_monitor.
//   CursesView: on a TTY, a full-screen view redrawn in place (ncurses: no flicker, no scrolling),
//               fitting 80x24 and using the extra room of larger terminals.
//   LineView:   elsewhere (CI, pipes), one plain line per call.
#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "monitor/console_snapshot.hpp"

namespace hfc::monitor {

class ConsoleView {
 public:
  virtual ~ConsoleView() = default;
  virtual void draw(const ConsoleSnapshot& s) = 0;
};

/// Owns the terminal between construction and destruction (endwin on destruction).
class CursesView : public ConsoleView {
 public:
  CursesView();
  ~CursesView() override;
  void draw(const ConsoleSnapshot& s) override;

 private:
  bool colors_ = false;
  bool unicode_ = false;
};

class LineView : public ConsoleView {
 public:
  explicit LineView(std::FILE* out) : out_(out) {}
  void draw(const ConsoleSnapshot& s) override;

 private:
  std::FILE* out_;
};

/// Which rows of a table of `badness.size()` items fit in `room` rows, worst first when not all do: all
/// of them in their order if they fit; else the room - 1 worst (largest badness, ties to the lower index)
/// in order of badness, the last row being left for an aggregate of the rest.  Pure, for tests; the
/// console's UAV and edge tables of a large swarm (100 UAVs in 80x24).
std::vector<size_t> worst_rows(const std::vector<double>& badness, int room);

/// The rows of 0..n-1 that `shown` (worst_rows') leaves out, in index order: what an aggregate row sums up.
std::vector<size_t> rows_not_shown(size_t n, const std::vector<size_t>& shown);

/// A UAV's badness for worst_rows: any status other than flying first, then the position error.
double uav_badness(const ConsoleSnapshot::Uav& u);
/// An edge's: LOST, then STALE, then the age of its newest sample.
double edge_badness(const ConsoleSnapshot::Edge& e);

/// log10-scale sparkline of `values` into `width` columns and `height` rows (row 0 at the top), each
/// cell ' ' or the character for a filled cell; `lo`, `hi` are the axis limits.  Pure, for tests.
std::vector<std::string> log_chart(const std::vector<double>& values, int width, int height, double lo, double hi);

}  // namespace hfc::monitor
