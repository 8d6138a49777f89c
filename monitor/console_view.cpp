#include "monitor/console_view.hpp"

#include <langinfo.h>
#include <ncurses.h>

#include <algorithm>
#include <numeric>
#include <clocale>
#include <cmath>
#include <cstring>
#include <string>

namespace hfc::monitor {

const char* to_string(UavStatus s) {
  switch (s) {
    case UavStatus::kFlying: return "flying";
    case UavStatus::kHeld: return "held";
    case UavStatus::kFailsafe: return "failsafe";
  }
  return "?";
}

const char* to_string(EdgeState s) {
  switch (s) {
    case EdgeState::kAlive: return "ALIVE";
    case EdgeState::kStale: return "STALE";
    case EdgeState::kLost: return "LOST";
    case EdgeState::kUnknown: return "-";
  }
  return "?";
}

std::vector<size_t> worst_rows(const std::vector<double>& badness, int room) {
  std::vector<size_t> rows(badness.size());
  std::iota(rows.begin(), rows.end(), size_t{0});
  if (room <= 0) return {};
  if (badness.size() <= static_cast<size_t>(room)) return rows;
  std::stable_sort(rows.begin(), rows.end(), [&](size_t a, size_t b) { return badness[a] > badness[b]; });
  rows.resize(static_cast<size_t>(room - 1));
  return rows;
}

std::vector<size_t> rows_not_shown(size_t n, const std::vector<size_t>& shown) {
  std::vector<bool> is_shown(n, false);
  for (size_t i : shown)
    if (i < n) is_shown[i] = true;
  std::vector<size_t> rest;
  for (size_t i = 0; i < n; ++i)
    if (!is_shown[i]) rest.push_back(i);
  return rest;
}

double uav_badness(const ConsoleSnapshot::Uav& u) {
  // A held or failsafe UAV outranks any position error (errors stay far below 1e9 m).
  return (u.status == UavStatus::kFlying ? 0.0 : 1e9 * static_cast<double>(u.status)) + u.pos_err;
}

double edge_badness(const ConsoleSnapshot::Edge& e) {
  const double state = e.state == EdgeState::kLost ? 2.0 : (e.state == EdgeState::kStale ? 1.0 : 0.0);
  return 1e9 * state + e.age_s;
}

std::vector<std::string> log_chart(const std::vector<double>& values, int width, int height, double lo, double hi) {
  std::vector<std::string> rows(static_cast<size_t>(std::max(height, 0)), std::string(static_cast<size_t>(std::max(width, 0)), ' '));
  if (values.empty() || width <= 0 || height <= 0) return rows;
  const double llo = std::log10(lo), lhi = std::log10(hi);
  const size_t n = values.size();
  for (int col = 0; col < width; ++col) {
    // The newest sample is the right edge; each column takes the worst (largest) value of its bucket.
    const double per = std::max(1.0, static_cast<double>(n) / width);
    const long end = static_cast<long>(n) - static_cast<long>((width - 1 - col) * per);
    const long begin = end - static_cast<long>(per);
    if (end <= 0) continue;
    double v = 0.0;
    for (long k = std::max(0L, begin); k < end; ++k) v = std::max(v, values[static_cast<size_t>(k)]);
    if (!(v > 0.0)) continue;
    const double frac = std::clamp((std::log10(v) - llo) / (lhi - llo), 0.0, 1.0);
    const int filled = std::max(1, static_cast<int>(std::lround(frac * height)));
    for (int r = 0; r < filled; ++r) rows[static_cast<size_t>(height - 1 - r)][static_cast<size_t>(col)] = '#';
  }
  return rows;
}

namespace {

enum Pair : short { kGreen = 1, kYellow, kRed, kCyan };

void put(int y, int x, const std::string& text, int width_left) {
  if (width_left <= 0) return;
  mvaddnstr(y, x, text.c_str(), width_left);
}

std::string fmt(const char* f, double v) {
  char b[160];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

CursesView::CursesView() {
  std::setlocale(LC_ALL, "");
  unicode_ = std::strcmp(nl_langinfo(CODESET), "UTF-8") == 0;
  initscr();
  cbreak();
  noecho();
  nodelay(stdscr, TRUE);
  keypad(stdscr, TRUE);
  curs_set(0);
  if (has_colors()) {
    start_color();
    use_default_colors();
    init_pair(kGreen, COLOR_GREEN, -1);
    init_pair(kYellow, COLOR_YELLOW, -1);
    init_pair(kRed, COLOR_RED, -1);
    init_pair(kCyan, COLOR_CYAN, -1);
    colors_ = true;
  }
}

CursesView::~CursesView() { endwin(); }

void CursesView::draw(const ConsoleSnapshot& s) {
  while (getch() != ERR) {  // consume input, including KEY_RESIZE (ncurses then knows the new size)
  }
  int H = 0, W = 0;
  getmaxyx(stdscr, H, W);
  erase();
  auto color = [this](short pair, bool on) {
    if (!colors_) return;
    if (on)
      attron(COLOR_PAIR(pair));
    else
      attroff(COLOR_PAIR(pair));
  };

  // Header: scenario, mode, progress, rates.
  attron(A_BOLD);
  put(0, 0, "hfc monitor | " + s.scenario + " | " + s.mode + " | plant " + s.plant_phase, W);
  attroff(A_BOLD);
  const double frac = s.duration > 0 ? std::clamp(s.t / s.duration, 0.0, 1.0) : 0.0;
  const std::string head = fmt("t %7.2f", s.t) + fmt(" / %.0f s [", s.duration);
  const int bar = std::max(10, W - static_cast<int>(head.size()) - 10);
  const int done = static_cast<int>(frac * bar);
  put(1, 0, head + std::string(static_cast<size_t>(done), '#') + std::string(static_cast<size_t>(bar - done), '.') +
                fmt("] %5.1f%%", 100 * frac),
      W);
  put(2, 0,
      fmt("%.0f steps/s  ", s.step_rate) + fmt("%.2fx real time  ", s.realtime_factor) +
          "late " + std::to_string(s.deadline_misses) + "  held " + std::to_string(s.held_commands) +
          "  rej " + std::to_string(s.rejected) + "  inj " + std::to_string(s.injected) +
          fmt("  |x_p-x_p^d| %.2e m", s.formation_error) + fmt("  |w~| %.1e", s.w_tilde),
      W);

  // Per-UAV table: every UAV if they fit beside the edges and the trend, else the worst first and one
  // row for the rest.
  int y = 4;
  attron(A_UNDERLINE);
  put(y++, 0, "UAV   pos err m   |dxbar| m     |w~|   roll deg  pitch deg  thrust N  status", W);
  attroff(A_UNDERLINE);
  constexpr int kEdgeRowsKept = 4, kTrendRowsKept = 4;  // header + 3 edge rows; label + 3 chart rows
  const int uav_room = std::max(3, H - y - 1 - kEdgeRowsKept - kTrendRowsKept);
  std::vector<double> uav_bad;
  for (const auto& u : s.uavs) uav_bad.push_back(uav_badness(u));
  const std::vector<size_t> shown_uavs = worst_rows(uav_bad, uav_room);
  for (size_t i : shown_uavs) {
    const auto& u = s.uavs[i];
    if (y >= H) break;
    char b[128];
    std::snprintf(b, sizeof b, "%3d   %9.2e   %9.2e  %9.2e  %8.2f  %9.2f  %8.3f  ", u.id, u.pos_err, u.delta_x_bar,
                  u.w_tilde, u.roll_deg, u.pitch_deg, u.thrust);
    put(y, 0, b, W);
    const short pair = u.status == UavStatus::kFlying ? kGreen : (u.status == UavStatus::kHeld ? kYellow : kRed);
    color(pair, true);
    put(y, static_cast<int>(std::strlen(b)), to_string(u.status), W - static_cast<int>(std::strlen(b)));
    color(pair, false);
    ++y;
  }
  if (shown_uavs.size() < s.uavs.size() && y < H) {
    // The rest: how many, how they fly, and their largest position error.
    const std::vector<size_t> others = rows_not_shown(s.uavs.size(), shown_uavs);
    const size_t rest = others.size();
    size_t flying = 0;
    double max_err = 0.0;
    for (size_t i : others) {
      flying += s.uavs[i].status == UavStatus::kFlying;
      max_err = std::max(max_err, s.uavs[i].pos_err);
    }
    char b[128];
    std::snprintf(b, sizeof b, "+%zu more UAVs (%zu flying), pos err <= %.2e m; the worst are shown", rest, flying,
                  max_err);
    put(y++, 0, b, W);
  }

  // Per-edge graph health, in as many columns as fit, the worst first when not all do.
  ++y;
  const int col_w = 38;
  const int cols = std::max(1, W / col_w);
  const int edge_rows = static_cast<int>((s.edges.size() + static_cast<size_t>(cols) - 1) / static_cast<size_t>(cols));
  const int trend_min = 3;
  const int room = std::max(0, H - y - 1 - 2 - trend_min);  // header row, trend label + chart
  const int shown_rows = std::min(edge_rows, room);
  attron(A_UNDERLINE);
  for (int c = 0; c < cols && c * col_w < W; ++c) put(y, c * col_w, "edge    rate Hz   age s  drops  state", W - c * col_w);
  attroff(A_UNDERLINE);
  ++y;
  std::vector<double> edge_bad;
  for (const auto& e : s.edges) edge_bad.push_back(edge_badness(e));
  // Every edge, or the worst in all but the last slot of the shown rows, which says how many are left.
  const int slots = shown_rows * cols;
  const std::vector<size_t> shown_edges = worst_rows(edge_bad, slots);
  for (size_t k = 0; k < shown_edges.size(); ++k) {
    const int r = static_cast<int>(k) % std::max(1, shown_rows), c = static_cast<int>(k) / std::max(1, shown_rows);
    if (r >= shown_rows || c >= cols) continue;
    const auto& e = s.edges[shown_edges[k]];
    char b[96];
    std::snprintf(b, sizeof b, "%2d->%-2d %8.0f %7.2f %6llu  ", e.from, e.to, e.rate_hz, e.age_s,
                  static_cast<unsigned long long>(e.drops));
    put(y + r, c * col_w, b, W - c * col_w);
    const short pair = e.state == EdgeState::kAlive ? kGreen : (e.state == EdgeState::kStale ? kYellow : kRed);
    color(pair, true);
    put(y + r, c * col_w + static_cast<int>(std::strlen(b)), to_string(e.state), W - c * col_w - static_cast<int>(std::strlen(b)));
    color(pair, false);
  }
  if (shown_edges.size() < s.edges.size() && shown_rows > 0) {
    std::size_t alive = 0;
    for (size_t k : rows_not_shown(s.edges.size(), shown_edges)) alive += s.edges[k].state == EdgeState::kAlive;
    const int slot = slots - 1;
    char b[64];
    std::snprintf(b, sizeof b, "+%zu more edges (%zu alive)", s.edges.size() - shown_edges.size(), alive);
    put(y + slot % shown_rows, (slot / shown_rows) * col_w, b, col_w);
  }
  y += shown_rows + 1;

  // Trend: the formation error on a log scale, with thresholds marked.
  if (y < H) {
    const int chart_h = std::max(1, H - y - 1);
    const int label_w = 14;
    const int chart_w = std::max(10, W - label_w - 1);
    put(y++, 0,
        fmt("|x_p - x_p^d| [m] (log), last %.0f s; --- 0.1 m, 0.01 m, 7e-4 (paper)",
            s.trend_period * static_cast<double>(s.trend.size())),
        W);
    const double lo = 1e-5, hi = 10.0;
    const auto rows = log_chart(s.trend, chart_w, chart_h, lo, hi);
    auto row_of = [&](double v) {
      const double f = (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
      return chart_h - 1 - std::clamp(static_cast<int>(std::lround(f * chart_h)) - 1, 0, chart_h - 1);
    };
    for (int r = 0; r < chart_h && y + r < H; ++r) {
      std::string line = rows[static_cast<size_t>(r)];
      std::string label;
      for (const auto& [v, name] : {std::pair<double, const char*>{0.1, " 0.1 m"}, {0.01, " 0.01 m"}, {7e-4, " 7e-4 paper"}}) {
        if (row_of(v) != r) continue;
        for (auto& ch : line)
          if (ch == ' ') ch = '-';
        label += name;
      }
      if (r == 0) label = " 1e+1" + label;
      if (r == chart_h - 1) label = " 1e-5" + label;
      color(kCyan, true);
      put(y + r, 0, line, W);
      color(kCyan, false);
      put(y + r, chart_w, label, W - chart_w);
    }
  }
  refresh();
}

void LineView::draw(const ConsoleSnapshot& s) {
  int worst = 0;
  double worst_err = -1.0;
  for (const auto& u : s.uavs)
    if (u.pos_err > worst_err) worst_err = u.pos_err, worst = u.id;
  int stale = 0, lost = 0;
  for (const auto& e : s.edges) {
    stale += e.state == EdgeState::kStale;
    lost += e.state == EdgeState::kLost;
  }
  std::fprintf(out_,
               "t %7.2f / %.0f s | %6.0f steps/s | %5.2fx real time | formation error %.3e m | worst UAV %d (%.2e m) | "
               "|w~| %.2e | held %llu, deadline misses %llu, rejected %llu, injected %llu | edges: %d stale, %d lost\n",
               s.t, s.duration, s.step_rate, s.realtime_factor, s.formation_error, worst, worst_err, s.w_tilde,
               static_cast<unsigned long long>(s.held_commands), static_cast<unsigned long long>(s.deadline_misses),
               static_cast<unsigned long long>(s.rejected), static_cast<unsigned long long>(s.injected), stale, lost);
  std::fflush(out_);
}

}  // namespace hfc::monitor
