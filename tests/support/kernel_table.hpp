#pragma once
// A uniform handle on one generated model's kernels, so model-generic tests (numeric reference,
// physics checks) can loop over every shipped model. One table per model is produced by CMake
// (tests/support/model_tables.cpp.in); models with symbolic parameters are bound to their
// nominal Params.

#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace gendyn_test {

// One kernel through its model's kernel table, with the model's nominal Params: called with its
// arrays in signature order, inputs and outputs alike.
struct KernelFn {
  std::string name;
  std::vector<bool> output;   // per argument
  std::vector<int> entries;   // per argument: its single-state array's size
  std::function<void(const double* const* in, double* const* out)> call;
  // The batched kernel (NAME::batch::kKernelTable): n states, arrays in the batch layout (entry k
  // of state i at [k * padded(n) + i]).
  std::function<void(std::size_t n, const double* const* in, double* const* out)> batch;
  template <class... A>
  void operator()(A*... args) const {
    const double* all[] = {args...};
    static_assert(sizeof...(A) > 0);
    if (sizeof...(A) != output.size()) throw std::invalid_argument(name + ": wrong number of arguments");
    std::vector<const double*> in;
    std::vector<double*> out;
    for (std::size_t i = 0; i < output.size(); ++i) {
      if (output[i]) out.push_back(const_cast<double*>(all[i]));
      else in.push_back(all[i]);
    }
    call(in.data(), out.data());
  }
};

struct KernelTable {
  std::string name;       // the model's `name`
  std::string yaml_path;  // absolute path of models/<name>.yaml
  int dof = 0;     // velocity coordinates (kDof)
  int nq = 0;      // position coordinates (kNq: dof, or dof + 1 on a floating base)
  bool floating = false, tree = false;
  int frames = 0;  // kFrames: the link frames, the tool (at index dof on a serial chain), the named frames
  void (*transforms)(const double* q, double* T) = nullptr;
  void (*dynamics)(const double* q, const double* qd, const double* base_acc, const double* f_ext,
                   const double* m_ext, double* M, double* V, double* G, double* F) = nullptr;
  void (*inverse_dynamics)(const double* q, const double* qd, const double* qdd,
                           double* tau) = nullptr;
  void (*mass_matrix)(const double* q, double* M) = nullptr;
  void (*gravity)(const double* q, double* G) = nullptr;
  // Every generated kernel by name, from the model's kernel table (NAME::kKernelTable, written
  // from gendyn's registry): `t["jacobian"](q, J)`, arguments in signature order.
  const KernelFn& operator[](const std::string& kernel) const;
  bool has(const std::string& kernel) const { return kernels.count(kernel) > 0; }
  std::map<std::string, KernelFn> kernels;
  void (*base_parameters)(const double* pi, double* beta) = nullptr;
  // Closed-form inverse kinematics (has("inverse_kinematics") when the generator found one).
  int ik_solutions = 0;
  bool ik_position_only = false;
  const bool* prismatic = nullptr;
  std::size_t (*batch_padded)(std::size_t n) = nullptr;  // NAME::batch::padded
  std::size_t batch_lanes = 0;                           // NAME::batch::kLanes
  int num_full_params = 0, num_base_params = 0;
  const char* const* full_param_names = nullptr;
  const double* full_param_defaults = nullptr;
  const double* base_param_defaults = nullptr;
  // The same model generated with --precision float --batch (namespace NAME_f: the core kernels and
  // forward_dynamics), single-state and batched, by name, through its two kernel tables.
  struct FloatFn {
    std::vector<bool> output;  // per argument
    std::vector<int> entries;  // per argument
    std::function<void(const float* const* in, float* const* out)> call;
    std::function<void(std::size_t n, const float* const* in, float* const* out)> batch;
  };
  std::map<std::string, FloatFn> float_kernels;
  std::size_t (*float_batch_padded)(std::size_t n) = nullptr;
  std::size_t float_batch_lanes = 0;
};

// Every shipped serial chain on a fixed base, in models/ order: what the chain reference
// (reference/numeric_rnea.hpp), KDL's chain solvers and the exporters take. The trees and the
// floating bases have their own oracles (tests/oracles/test_floating_base.cpp, test_urdf_chains.cpp).
const std::vector<KernelTable>& all_models();
// Every shipped model.
const std::vector<KernelTable>& every_model();
const KernelTable& model_table(const std::string& name);

}  // namespace gendyn_test
