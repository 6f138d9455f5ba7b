#pragma once
// The IR kernels of one model, one slot per registry entry (kernels/registry.hpp), with what the
// emitter needs beside them: the base parameters of the regressor, how inverse kinematics was
// derived, and the parameter-only work hoisted into update_params(). No GiNaC: the emitter
// depends on ir/, model/ and this.

#include <string>
#include <string_view>
#include <vector>

#include "gendyn/ir/graph.hpp"

namespace gendyn::kernels {

// The base (identifiable) parameters behind the regressor kernel: β = K π over the full
// parameter vector π (see sym/regressor.hpp). Empty when no regressor was generated.
struct BaseParameters {
  std::vector<std::string> full_names, full_about;
  std::vector<double> full_defaults;
  std::vector<int> base_columns;
  std::vector<std::vector<double>> K;  // base x full
};

// Closed-form inverse kinematics as derived (sym/ik.hpp): q_sol holds `solutions` candidates.
struct IkInfo {
  int solutions = 0;
  bool position_only = false;
  std::vector<std::string> steps;  // how each joint is found, for the generated comment
};

struct KernelSet {
  KernelSet();
  // kernel_registry() order; a kernel that was not generated has an empty name.
  std::vector<ir::Kernel> kernels;
  BaseParameters base;
  IkInfo ik;
  ir::Kernel update_params;  // p.d[k]: parameter-only work hoisted out of the others (may be empty)

  // The slot of kernel `name` (generated or not); throws std::logic_error for an unknown name.
  ir::Kernel& operator[](std::string_view name);
  const ir::Kernel& operator[](std::string_view name) const;
  // The kernel if it was generated, else null.
  const ir::Kernel* find(std::string_view name) const;
  // Every generated kernel (not update_params), in registry order.
  std::vector<ir::Kernel*> all();
};

}  // namespace gendyn::kernels
