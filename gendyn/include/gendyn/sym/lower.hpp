#pragma once
// Lowering of a Derivation into IR kernels: one ir::Kernel per generated function, each with
// its own hash-consed graph so that all outputs of a kernel share work.

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "gendyn/ir/graph.hpp"
#include "gendyn/kernels/kernel_set.hpp"
#include "gendyn/kernels/registry.hpp"
#include "gendyn/model/robot_model.hpp"
#include "gendyn/sym/derive.hpp"

namespace gendyn::sym {

struct LowerOptions {
  // Lower the fully expanded sum-of-products form of every output (the source report's raw,
  // unsimplified kernels) instead of the shared DAG. Exponential in the number of joints.
  bool expand = false;
  // Then trig-reduce every expanded output (see trig_reduce.hpp): the report's Mathematica stage.
  // Requires expand.
  bool trig_reduce = false;
  // Optional kernels to build (kernels::optional_kernels()); the five core kernels always are.
  std::set<std::string> kernels{kernels::optional_kernels().begin(), kernels::optional_kernels().end()};
};

// Every kernel of the registry (kernels/registry.hpp) that the options ask for and the chain
// admits, each built by its entry's lowering.
kernels::KernelSet lower(const Derivation& d, const LowerOptions& opt = {});

namespace detail {
class Lowerer;
}

// What every kernel's lowering (sym/kernel_lowering.hpp) shares: the derivation, the kernel being
// built, and GiNaC expressions lowered into its graph (expanded first, or trig-reduced, when the
// options ask for the report's raw forms), one lowering per kernel so its outputs share work.
class KernelBuilder {
 public:
  KernelBuilder(const Derivation& d, const LowerOptions& opt, ir::Kernel& k);
  ~KernelBuilder();
  KernelBuilder(const KernelBuilder&) = delete;
  KernelBuilder& operator=(const KernelBuilder&) = delete;

  const Derivation& derivation() const { return d_; }
  ir::Graph& graph() { return k_.graph; }
  int dof() const;
  // e lowered into the kernel's graph.
  ir::NodeId operator()(const GiNaC::ex& e);
  // Joint `joint`'s friction torque (a constant 0 without friction) and τ_joint of inverse
  // dynamics with it (the rigid bodies, the rotors and the friction).
  ir::NodeId friction(int joint);
  ir::NodeId tau(int joint);
  // M, row-major n x n.
  std::vector<ir::NodeId> mass_matrix();
  // Joint `joint`'s q, q̇ or applied force τ (kQ, kQd, kTau).
  ir::NodeId input(ir::InputKind kind, int joint);
  void output(const std::string& array, int index, ir::NodeId node);

 private:
  const Derivation& d_;
  const LowerOptions& opt_;
  ir::Kernel& k_;
  std::unique_ptr<detail::Lowerer> low_;
};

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
