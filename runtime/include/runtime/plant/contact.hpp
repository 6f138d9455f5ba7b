#pragma once
// A stiff planar obstacle for the simulated arm (penalty contact): the environment of the
// interaction-control experiments. The tool origin is the contact point; the wall pushes along
// its normal only (frictionless), never pulls.
//
//   δ = (p_w − x)·n  (penetration),   f = n max(0, k δ − b ẋ·n)  when δ > 0,  else 0
//
// step_in_contact() integrates the plant with τ + Jᵀ f(x, ẋ) re-evaluated on each of `substeps`
// sub-intervals, so the wall is felt continuously while the servo holds τ over its period.

#include <algorithm>
#include <array>
#include <cstddef>

#include "runtime/math/tool_kinematics.hpp"
#include "runtime/plant/sim_plant.hpp"

namespace runtime::plant {

struct PlaneWall {
  math::Vec3 point{};               // a point on the surface
  math::Vec3 normal{0, 0, 1};       // unit, pointing out of the obstacle (toward free space)
  double stiffness = 1e4;           // N/m
  double damping = 50;              // N·s/m

  double penetration(const math::Vec3& x) const noexcept {
    double d = 0;
    for (std::size_t i = 0; i < 3; ++i) d += (point[i] - x[i]) * normal[i];
    return d;
  }
  // Force the wall exerts on the tool.
  math::Vec3 force(const math::Vec3& x, const math::Vec3& xd) const noexcept {
    const double pen = penetration(x);
    if (!(pen > 0)) return {0, 0, 0};
    double vn = 0;
    for (std::size_t i = 0; i < 3; ++i) vn += xd[i] * normal[i];
    const double f = std::max(0.0, stiffness * pen - damping * vn);
    return {f * normal[0], f * normal[1], f * normal[2]};
  }
};

// Tool position, velocity and the wall force at the plant's current state.
struct ContactState {
  math::Vec3 x{}, xd{}, f{};
};

template <class Model>
ContactState contact_state(const SimulatedPlant<Model>& plant, const PlaneWall& wall,
                           math::ToolKinematics<Model>& kin) noexcept {
  constexpr std::size_t n = static_cast<std::size_t>(Model::kDof);
  ContactState s;
  s.x = kin.position(plant.q().data(), plant.params());
  const auto& J = kin.jacobian(plant.q().data(), plant.params());
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < n; ++j) s.xd[i] += J[i * n + j] * plant.qd()[j];
  s.f = wall.force(s.x, s.xd);
  return s;
}

template <class Model>
bool step_in_contact(SimulatedPlant<Model>& plant, const std::array<double, static_cast<std::size_t>(Model::kDof)>& tau,
                     const PlaneWall& wall, double dt, int substeps, math::ToolKinematics<Model>& kin) noexcept {
  constexpr std::size_t n = static_cast<std::size_t>(Model::kDof);
  const double h = dt / substeps;
  for (int k = 0; k < substeps; ++k) {
    const auto s = contact_state(plant, wall, kin);
    const auto& J = kin.jacobian(plant.q().data(), plant.params());
    auto t = tau;
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < 3; ++i) t[j] += J[i * n + j] * s.f[i];
    if (!plant.step(t, h)) return false;
  }
  return true;
}

}  // namespace runtime::plant
