#pragma once
// Lowering of a Derivation into IR kernels: one ir::Kernel per generated function, each with
// its own hash-consed graph so that all outputs of a kernel share work.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "gendyn/ir/graph.hpp"
#include "gendyn/model/robot_model.hpp"
#include "gendyn/sym/derive.hpp"

namespace gendyn::sym {

// The base (identifiable) parameters behind the regressor kernel: β = K π over the full
// parameter vector π (see sym/regressor.hpp). Empty when no regressor was generated.
struct BaseParameters {
  std::vector<std::string> full_names, full_about;
  std::vector<double> full_defaults;
  std::vector<int> base_columns;
  std::vector<std::vector<double>> K;  // base x full
};

struct KernelSet {
  ir::Kernel transforms;        // T[16*kFrames]
  ir::Kernel dynamics;          // M, V, G, F
  ir::Kernel inverse_dynamics;  // tau
  ir::Kernel mass_matrix;       // M
  ir::Kernel gravity;           // G
  // Optional kernels (name empty when not generated; see kOptionalKernels).
  ir::Kernel jacobian;          // J[6n]: tool-origin geometric Jacobian, base axes, row-major (v; ω)
  ir::Kernel jacobian_tool;     // J[6n]: the same in tool-frame axes
  ir::Kernel frame_jacobians;   // J[n*6n]: frame k's origin (k = 1..n), base axes, block k-1
  ir::Kernel frame_jacobians_local;  // J[n*6n]: the same in frame k's own axes
  ir::Kernel jacobian_dot;      // Jd[6n], Jdqd[6]: J̇ (base axes) and J̇ q̇
  ir::Kernel coriolis;          // C[n*n]: Christoffel-symbol Coriolis matrix, V = C q̇
  ir::Kernel forward_dynamics;  // qdd[n] from q, qd, tau: M and the bias, then an unrolled LDLᵀ
  ir::Kernel inverse_dynamics_derivatives;  // dtau_dq[n*n], dtau_dqd[n*n] (row i: ∂τ_i/∂·)
  ir::Kernel forward_dynamics_derivatives;  // qdd[n], dqdd_dq[n*n], dqdd_dqd[n*n], Minv[n*n]
  ir::Kernel forward_dynamics_aba;  // the same q̈ by the articulated-body algorithm (the driver keeps the cheaper)
  ir::Kernel regressor;         // Y[n*nb]: τ = Y β over the base parameters (built by the driver)
  ir::Kernel regressor_passivity;  // Y[n*nb] for M q̈_r + C q̇_r + G + F (built with the regressor)
  BaseParameters base;
  // q_sol[ik_solutions*n]: closed-form inverse kinematics candidates (built by the driver from
  // sym/ik.hpp's plan; empty when the model has no closed form).
  ir::Kernel inverse_kinematics;
  int ik_solutions = 0;
  bool ik_position_only = false;
  std::vector<std::string> ik_steps;  // how each joint is found, for the generated comment
  ir::Kernel update_params;     // p.d[k]: parameter-only work hoisted out of the others (may be empty)
  // Every generated kernel (not update_params), in a fixed order.
  std::vector<ir::Kernel*> all() {
    std::vector<ir::Kernel*> r{&transforms, &dynamics, &inverse_dynamics, &mass_matrix, &gravity};
    for (ir::Kernel* k : {&jacobian, &jacobian_tool, &frame_jacobians, &frame_jacobians_local, &jacobian_dot, &coriolis, &forward_dynamics,
                          &inverse_dynamics_derivatives, &forward_dynamics_derivatives, &forward_dynamics_aba, &regressor,
                          &regressor_passivity, &inverse_kinematics})
      if (!k->name.empty()) r.push_back(k);
    return r;
  }
  const ir::Kernel* find(const std::string& name) const;
};

// The kernels beyond the always-generated five, by name (model::kOptionalKernels).
inline const std::vector<std::string>& kOptionalKernels = model::kOptionalKernels;

struct LowerOptions {
  // Lower the fully expanded sum-of-products form of every output (the source report's raw,
  // unsimplified kernels) instead of the shared DAG. Exponential in the number of joints.
  bool expand = false;
  // Then trig-reduce every expanded output (see trig_reduce.hpp): the report's Mathematica stage.
  // Requires expand.
  bool trig_reduce = false;
  // Optional kernels to build (names from kOptionalKernels); the five core kernels always are.
  std::set<std::string> kernels{kOptionalKernels.begin(), kOptionalKernels.end()};
};

KernelSet lower(const Derivation& d, const LowerOptions& opt = {});

// The Coriolis matrix from the Christoffel symbols of M (row-major node ids, n×n) and joint
// velocities qd: C_kj = Σ_i ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) q̇_i, the one C for which
// Ṁ − 2C is skew-symmetric. Used by the coriolis kernel and the passivity regressor.
std::vector<ir::NodeId> christoffel_coriolis(ir::Graph& g, const std::vector<ir::NodeId>& M, const std::vector<ir::NodeId>& qd);

// The friction law's branch conditions for joint velocity x, as select() conditions (> 0): above
// (q̇ > v_b) and below (q̇ < −v_b); between them is the band (v_b = 0 without one). The kernels'
// friction and the regressor's friction columns both branch on these.
struct FrictionEdges {
  ir::NodeId above, below;
};
FrictionEdges friction_edges(ir::Graph& g, ir::NodeId x, std::optional<ir::NodeId> band_velocity);

// Joint `joint`'s friction torque as the kernels compute it (a constant 0 when it has none); the
// report counts it into the raw stage, where the piecewise law has no expanded form.
ir::NodeId lower_friction(const Derivation& d, int joint, ir::Graph& g);

// Lowers one GiNaC expression into `g` (exposed for tests).
ir::NodeId lower_expr(const Derivation& d, const GiNaC::ex& e, ir::Graph& g);
// The same, with some symbols standing for nodes already in `g` (inverse kinematics: a joint's
// cosine once an earlier step has solved it).
using ExNodeMap = std::map<GiNaC::ex, ir::NodeId, GiNaC::ex_is_less>;
ir::NodeId lower_expr(const Derivation& d, const GiNaC::ex& e, ir::Graph& g, const ExNodeMap& bound);

}  // namespace gendyn::sym
