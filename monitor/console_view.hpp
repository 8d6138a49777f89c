#pragma once
// The live console of hfc_monitor.
//   CursesView: on a TTY, a full-screen view redrawn in place (ncurses: no flicker, no scrolling),
//               fitting 80x24 and using the extra room of larger terminals.
//   LineView:   elsewhere (CI, pipes), one plain line per call.
#include <cstdio>
#include <memory>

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

/// log10-scale sparkline of `values` into `width` columns and `height` rows (row 0 at the top), each
/// cell ' ' or the character for a filled cell; `lo`, `hi` are the axis limits.  Pure, for tests.
std::vector<std::string> log_chart(const std::vector<double>& values, int width, int height, double lo, double hi);

}  // namespace hfc::monitor
