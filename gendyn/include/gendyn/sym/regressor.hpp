#pragma once
// The dynamics as a linear function of the parameters, τ = Y(q, q̇, q̈) β, for identification and
// adaptive control. Built from a derivation with every link's ten inertial parameters symbolic
// (DeriveOptions::symbolic_inertial): the full regressor is ∂τ/∂π, taken on the IR by
// forward-mode differentiation, plus columns for reflected rotor inertia and friction. It is then
// reduced to base (identifiable) parameters numerically: a column that is, at many random states,
// a combination of columns kept before it is folded into them (β_b = π_b + Σ_d K_bd π_d), so Y
// keeps only independent columns. Geometry is taken at its nominal values.

#include <string>
#include <vector>

#include "gendyn/ir/graph.hpp"
#include "gendyn/model/robot_model.hpp"
#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/lower.hpp"

namespace gendyn::sym {

// base.full_names: π = Ixx_1, ..., my_1, ... (kept order), then Iyy, mz, m per link, rotor inertias
// and friction coefficients; base.base_columns: the full parameter each base parameter is named
// after; base.K: β = K π with K[b][base_columns[b]] = 1.
struct Regressor {
  ir::Kernel kernel;     // "regressor": Y[n * base] row-major, τ(q, q̇, q̈) = Y β
  // "regressor_passivity": Y[n * base] with M(q) q̈_r + C(q, q̇) q̇_r + G(q) + F(q̇) = Y β (Slotine–Li),
  // C from the Christoffel symbols; built from three Newton–Euler passes (C q̇_r as the polarisation
  // of V), and once more from the Christoffel symbols directly. Same values; the driver keeps the
  // cheaper after the passes.
  ir::Kernel passivity;
  ir::Kernel passivity_christoffel;
  kernels::BaseParameters base;
};

// `inertial`: sym::derive(m, {symbolic_inertial = true, friction, regroup = false}).
Regressor build_regressor(const model::RobotModel& m, const Derivation& inertial, bool friction);

}  // namespace gendyn::sym
