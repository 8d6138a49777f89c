#pragma once
// Saturation and smooth projection of Fei, Sun & Shi, "Robust Hierarchical Formation Control of
// UAVs via Neural-Based Observers":
//   Eq (11)  S(u, U_M): hard saturation, element-wise.
//   Eq (16)  S_bar(e, tau, psi): bounded smooth projection, element-wise; identity on |e| <= tau and
//            saturating exponentially towards +-(tau + psi) outside.
//   Eq (17)  S_bar_d(e, tau, psi): the element-wise slope dS_bar/de, used in the virtual agent's law.
// All functions are pure and element-wise; they take any fixed-size Eigen column vector.
#include <cmath>

#include "common/eigen_types.hpp"

namespace hfc {

/// Eq (11): S(u, U_M) = u if |u| <= U_M, else sign(u) U_M.  Requires U_M > 0.
inline double saturate(double u, double u_max) {
  if (u > u_max) return u_max;
  if (u < -u_max) return -u_max;
  return u;
}

/// Eq (16): S_bar(e, tau, psi).  Continuous with a continuous first derivative at |e| = tau,
/// bounded by tau + psi.  Requires tau > 0, psi > 0.
inline double smooth_projection(double e, double tau, double psi) {
  if (e > tau) return tau + psi * (1.0 - std::exp((tau - e) / psi));
  if (e < -tau) return psi * (std::exp((tau + e) / psi) - 1.0) - tau;
  return e;
}

/// Eq (17): S_bar_d(e, tau, psi) = d S_bar / d e, in (0, 1].
inline double smooth_projection_slope(double e, double tau, double psi) {
  if (e > tau) return std::exp((tau - e) / psi);
  if (e < -tau) return std::exp((tau + e) / psi);
  return 1.0;
}

template <typename Derived>
typename Derived::PlainObject saturate(const Eigen::MatrixBase<Derived>& u, double u_max) {
  return u.unaryExpr([u_max](double x) { return saturate(x, u_max); });
}

template <typename Derived>
typename Derived::PlainObject smooth_projection(const Eigen::MatrixBase<Derived>& e, double tau, double psi) {
  return e.unaryExpr([tau, psi](double x) { return smooth_projection(x, tau, psi); });
}

template <typename Derived>
typename Derived::PlainObject smooth_projection_slope(const Eigen::MatrixBase<Derived>& e, double tau, double psi) {
  return e.unaryExpr([tau, psi](double x) { return smooth_projection_slope(x, tau, psi); });
}

}  // namespace hfc
