#pragma once
// Copies between Eigen vectors and the std::array fields of the generated IDL types.
#include <array>
#include <cstddef>

#include <Eigen/Core>

namespace hfc::dds {

template <int N>
void put(std::array<double, N>& out, const Eigen::Matrix<double, N, 1>& v) {
  for (int i = 0; i < N; ++i) out[static_cast<size_t>(i)] = v(i);
}

template <int N>
Eigen::Matrix<double, N, 1> get(const std::array<double, N>& a) {
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = a[static_cast<size_t>(i)];
  return v;
}

template <size_t N>
bool all_finite(const std::array<double, N>& a) {
  for (double x : a)
    if (!std::isfinite(x)) return false;
  return true;
}

}  // namespace hfc::dds
