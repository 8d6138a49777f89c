#pragma once
// Stacked error norms of Section 4 (Fei, Sun & Shi), e.g. ||x_tilde|| = sqrt(sum_i ||x_tilde_i||^2),
// and the formation error ||x_p - x_p^d||.  One place computes them for every runner.
#include <array>
#include <span>

#include "monitor/uav_record.hpp"

namespace hfc::monitor {

struct StackedNorms {
  static constexpr int kCount = 10;
  /// Column and summary key names, in the order of values().
  static constexpr std::array<const char*, kCount> kNames = {
      "delta_x_bar", "s_bar", "x_tilde", "s_tilde", "w_tilde", "delta_x_a", "delta_x_p", "s_a", "s_p",
      "formation_error"};

  double delta_x_bar = 0.0;      ///< Fig 3
  double s_bar = 0.0;            ///< Fig 4
  double x_tilde = 0.0;          ///< Fig 5
  double s_tilde = 0.0;          ///< Fig 5
  double w_tilde = 0.0;          ///< Fig 5
  double delta_x_a = 0.0;        ///< Fig 6
  double delta_x_p = 0.0;        ///< Fig 6
  double s_a = 0.0;              ///< Fig 6
  double s_p = 0.0;              ///< Fig 6
  double formation_error = 0.0;  ///< Fig 9: ||x_p - x_p^d||

  std::array<double, kCount> values() const {
    return {delta_x_bar, s_bar, x_tilde, s_tilde, w_tilde, delta_x_a, delta_x_p, s_a, s_p, formation_error};
  }
};

StackedNorms stacked_norms(std::span<const UavRecord> uavs);

/// ||x_i - x_i^d|| of one UAV [m].
inline double position_error(const UavRecord& r) { return (r.state.position() - r.reference).norm(); }

}  // namespace hfc::monitor
