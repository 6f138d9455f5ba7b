#pragma once
// A uniform handle on one generated model's kernels, so model-generic tests (numeric reference,
// physics checks) can loop over every shipped model. One table per model is produced by CMake
// (tests/support/model_tables.cpp.in); models with symbolic parameters are bound to their
// nominal Params.

#include <string>
#include <vector>

namespace gendyn_test {

struct KernelTable {
  std::string name;       // the model's `name`
  std::string yaml_path;  // absolute path of models/<name>.yaml
  int dof = 0;
  int frames = 0;  // dof + 1
  void (*transforms)(const double* q, double* T) = nullptr;
  void (*dynamics)(const double* q, const double* qd, const double* base_acc, const double* f_ext,
                   const double* m_ext, double* M, double* V, double* G, double* F) = nullptr;
  void (*inverse_dynamics)(const double* q, const double* qd, const double* qdd,
                           double* tau) = nullptr;
  void (*mass_matrix)(const double* q, double* M) = nullptr;
  void (*gravity)(const double* q, double* G) = nullptr;
  // Optional kernels (generated for every shipped model by default).
  void (*jacobian)(const double* q, double* J) = nullptr;
  void (*jacobian_tool)(const double* q, double* J) = nullptr;
  void (*frame_jacobians)(const double* q, double* J) = nullptr;
  void (*frame_jacobians_local)(const double* q, double* J) = nullptr;
  void (*jacobian_dot)(const double* q, const double* qd, double* Jd, double* Jdqd) = nullptr;
  void (*coriolis)(const double* q, const double* qd, double* C) = nullptr;
  void (*forward_dynamics)(const double* q, const double* qd, const double* tau, double* qdd) = nullptr;
  void (*inverse_dynamics_derivatives)(const double* q, const double* qd, const double* qdd, double* dtau_dq,
                                       double* dtau_dqd) = nullptr;
  void (*forward_dynamics_derivatives)(const double* q, const double* qd, const double* tau, double* qdd,
                                       double* dqdd_dq, double* dqdd_dqd, double* Minv) = nullptr;
  void (*regressor)(const double* q, const double* qd, const double* qdd, double* Y) = nullptr;
  void (*regressor_passivity)(const double* q, const double* qd, const double* qd_r, const double* qdd_r, double* Y) = nullptr;
  void (*base_parameters)(const double* pi, double* beta) = nullptr;
  // Closed-form inverse kinematics (null when the generator found none).
  void (*inverse_kinematics)(const double* target, double* q_sol, double* reach) = nullptr;
  int ik_solutions = 0;
  bool ik_position_only = false;
  const bool* prismatic = nullptr;
  int num_full_params = 0, num_base_params = 0;
  const char* const* full_param_names = nullptr;
  const double* full_param_defaults = nullptr;
  const double* base_param_defaults = nullptr;
};

// Every shipped model, in models/ order.
const std::vector<KernelTable>& all_models();
const KernelTable& model_table(const std::string& name);

}  // namespace gendyn_test
