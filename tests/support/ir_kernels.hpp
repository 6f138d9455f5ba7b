#pragma once
// A model's kernels through the default pass pipeline, evaluated on the IR in-process (no
// generated code to compile): for tests that load models made on the fly (URDF variants,
// couplings). Inputs: q, qd, qdd (or tau for forward dynamics) by joint index; the rest 0;
// symbolic parameters at their defaults.

#include <Eigen/Dense>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "gendyn/ir/graph.hpp"
#include "gendyn/model/robot_model.hpp"
#include "gendyn/passes/pipeline.hpp"
#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/lower.hpp"

namespace gendyn_test {

struct IrKernels {
  explicit IrKernels(const gendyn::model::RobotModel& m, const std::set<std::string>& optional = {"frame_jacobians", "forward_dynamics"},
                     const gendyn::sym::DeriveOptions& opt = {})
      : d(gendyn::sym::derive(m, opt)) {
    using namespace gendyn;
    const auto pipeline = passes::parse_pipeline(passes::kDefaultPipeline);
    sym::LowerOptions lo;
    lo.kernels = optional;
    kernels::KernelSet ks = sym::lower(d, lo);
    tau = passes::run_pipeline(ks["inverse_dynamics"], pipeline);
    M = passes::run_pipeline(ks["mass_matrix"], pipeline);
    G = passes::run_pipeline(ks["gravity"], pipeline);
    T = passes::run_pipeline(ks["transforms"], pipeline);
    if (!ks["frame_jacobians"].name.empty()) J = passes::run_pipeline(ks["frame_jacobians"], pipeline);
    if (!ks["frame_jacobians_local"].name.empty()) J_local = passes::run_pipeline(ks["frame_jacobians_local"], pipeline);
    if (!ks["forward_dynamics"].name.empty()) fd = passes::run_pipeline(ks["forward_dynamics"], pipeline);
    if (!ks["center_of_mass"].name.empty()) com = passes::run_pipeline(ks["center_of_mass"], pipeline);
    if (!ks["centroidal_momentum"].name.empty()) centroidal = passes::run_pipeline(ks["centroidal_momentum"], pipeline);
    aba_generated = !ks["forward_dynamics_aba"].name.empty();
  }
  // `x` is qdd for the dynamics, tau for forward dynamics.
  std::vector<double> eval(const gendyn::ir::Kernel& k, const Eigen::VectorXd& q, const Eigen::VectorXd& qd = {},
                           const Eigen::VectorXd& x = {}) const {
    using gendyn::ir::InputKind;
    std::map<std::string, double> params(d.params.begin(), d.params.end());
    return gendyn::ir::evaluate(k, [&](const gendyn::ir::Input& in) {
      const auto i = static_cast<Eigen::Index>(in.index);
      switch (in.kind) {
        case InputKind::kQ: return q(i);
        case InputKind::kQd: return qd.size() ? qd(i) : 0.0;
        case InputKind::kQdd:
        case InputKind::kTau: return x.size() ? x(i) : 0.0;
        case InputKind::kParam: return params.at(in.name);
        default: return 0.0;
      }
    });
  }
  Eigen::VectorXd tau_at(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const {
    const auto v = eval(tau, q, qd, qdd);
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  Eigen::MatrixXd M_at(const Eigen::VectorXd& q) const {
    const auto v = eval(M, q);
    const auto n = static_cast<Eigen::Index>(std::lround(std::sqrt(static_cast<double>(v.size()))));
    return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(v.data(), n, n);
  }
  gendyn::sym::Derivation d;
  gendyn::ir::Kernel tau, M, G, T, J, J_local, fd, com, centroidal;
  bool aba_generated = false;
};

}  // namespace gendyn_test
