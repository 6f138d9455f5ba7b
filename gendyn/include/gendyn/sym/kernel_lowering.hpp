#pragma once
// Each kernel family's derivation: how its outputs are built from a Derivation (the `lower` of its
// registry entry, kernels/registry.hpp), and the GiNaC outputs the report's raw stage expands (its
// `raw`). Kinematics in lower_kinematics.cpp, the dynamics' parts in lower_dynamics.cpp, forward
// dynamics and the derivative kernels in lower_forward_dynamics.cpp.

#include <functional>
#include <vector>

#include <ginac/ginac.h>

#include "gendyn/ir/graph.hpp"
#include "gendyn/ir/linear_solve.hpp"
#include "gendyn/sym/lower.hpp"

namespace gendyn::sym {

// Kinematics: T (4x4 per frame), the tool Jacobian in base and tool axes, every frame's Jacobian
// in base axes and in its own, the tool's J̇ and J̇q̇, every frame's J̇q̇.
void lower_transforms(KernelBuilder& b);
void lower_jacobian(KernelBuilder& b);
void lower_jacobian_tool(KernelBuilder& b);
void lower_frame_jacobians(KernelBuilder& b);
void lower_frame_jacobians_local(KernelBuilder& b);
void lower_jacobian_dot(KernelBuilder& b);
void lower_frame_jacobians_dot(KernelBuilder& b);
std::vector<GiNaC::ex> raw_transforms(const Derivation& d);
// d/dt of f along the configuration's rate (Derivation::q_rate), q̇ held: Σ_k ∂f/∂q_k q̇_k in
// one forward-mode pass. J̇ and Ȧ_G q̇ are this.
std::vector<ir::NodeId> rate_derivative(KernelBuilder& b, const std::vector<ir::NodeId>& f);
// The seed of ∂/∂q along velocity coordinate j (ir::derivative): a joint's own q; on a floating
// base, for j < 6, the tangent q ⊕ ε e_j (the base moved along, or turned about, its own axis j),
// whose dq/dε is the configuration's rate at the unit twist e_j. Columns of the derivative kernels.
std::function<ir::NodeId(const ir::Input&)> tangent_seed(KernelBuilder& b, int j);
std::vector<GiNaC::ex> raw_jacobian(const Derivation& d);
std::vector<GiNaC::ex> raw_jacobian_tool(const Derivation& d);

// The dynamics: M, V, G, F; τ with friction; M; G; the Christoffel-symbol Coriolis matrix.
void lower_dynamics(KernelBuilder& b);
void lower_inverse_dynamics(KernelBuilder& b);
void lower_bias(KernelBuilder& b);  // τ at q̈ = 0
// The nodes `tau` with q̈ = 0: the bias, for lower_bias and the forward dynamics.
std::vector<ir::NodeId> at_zero_acceleration(ir::Graph& g, const std::vector<ir::NodeId>& tau);
void lower_mass_matrix(KernelBuilder& b);
void lower_gravity(KernelBuilder& b);
void lower_coriolis(KernelBuilder& b);
std::vector<GiNaC::ex> raw_dynamics(const Derivation& d);
std::vector<GiNaC::ex> raw_inverse_dynamics(const Derivation& d);
std::vector<GiNaC::ex> raw_bias(const Derivation& d);
std::vector<GiNaC::ex> raw_mass_matrix(const Derivation& d);
std::vector<GiNaC::ex> raw_gravity(const Derivation& d);

// The Coriolis matrix from the Christoffel symbols of M (row-major node ids, n×n) and joint
// velocities qd: C_kj = Σ_i ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) q̇_i, a C with C q̇ = V for
// which Ṁ − 2C is skew-symmetric. Used by the coriolis kernel and the passivity regressor.
std::vector<ir::NodeId> christoffel_coriolis(ir::Graph& g, const std::vector<ir::NodeId>& M, const std::vector<ir::NodeId>& qd);
// A(μ) (6×6 row-major) for a floating base's twist ν = (v; ω) in base axes: A(μ) x = ad*_x μ, i.e.
// (A(μ) x)_i = ⟨μ, [x, e_i]⟩ with se(3)'s bracket [(v₁; ω₁), (v₂; ω₂)] = (ω₁×v₂ − ω₂×v₁; ω₁×ω₂):
// A = [0, [μ_v×]; [μ_v×], [μ_ω×]], skew-symmetric. Hamel's equations add −A(M ν) ν to V.
std::vector<ir::NodeId> base_coadjoint(ir::Graph& g, const std::vector<ir::NodeId>& mu);

// The centroidal kernels: the centre of mass and its Jacobian; A_G and Ȧ_G q̇.
void lower_center_of_mass(KernelBuilder& b);
void lower_centroidal_momentum(KernelBuilder& b);
std::vector<GiNaC::ex> raw_center_of_mass(const Derivation& d);

// Forward dynamics (M and the bias, LDLᵀ in the kernel; or the articulated-body algorithm) and
// the derivatives of inverse and forward dynamics.
void lower_forward_dynamics(KernelBuilder& b);
void lower_forward_dynamics_aba(KernelBuilder& b);
void lower_inverse_dynamics_derivatives(KernelBuilder& b);
void lower_forward_dynamics_derivatives(KernelBuilder& b);

}  // namespace gendyn::sym
