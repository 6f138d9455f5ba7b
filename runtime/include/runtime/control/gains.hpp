#pragma once
// Servo gains. A critically damped second-order loop m θ̈ + b θ̇ + k θ has b² = 4mk; with the
// computed-torque inner loop the arm behaves like a unit inertia, so Kv = 2√Kp.

#include <array>
#include <cmath>

namespace runtime::control {

template <int N>
struct Gains {
  std::array<double, N> kp{}, kv{};
};

// Critically damped gains for natural frequency wn (rad/s) per joint of a unit-inertia loop.
template <int N>
Gains<N> critically_damped(double wn) noexcept {
  Gains<N> g;
  for (auto& k : g.kp) k = wn * wn;
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) g.kv[i] = 2.0 * std::sqrt(g.kp[i]);
  return g;
}

// b = 2√(m k) for an inertia m: critically damped PD on a joint whose inertia is m.
inline double critical_damping(double inertia, double kp) noexcept { return 2.0 * std::sqrt(inertia * kp); }

}  // namespace runtime::control
