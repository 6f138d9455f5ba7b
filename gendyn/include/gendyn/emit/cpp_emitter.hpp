#pragma once
// C++ emission: flat, allocation-free, noexcept kernels on plain arrays, one header and source per
// kernel family, an Eigen-friendly overload header and an umbrella header `NAME.hpp`.
// Shared subexpressions become `const double t<N>` in emission order; sin/cos of a joint angle
// become `s_<joint>`/`c_<joint>`; constants that came from the model are named locals with a
// comment giving their symbolic origin, printed with 17 significant digits, each declared once
// per kernel with the sign of its origin (its negation is written -k). Every kernel carries a doc
// comment (equation, layout, units), every output a comment with its (row, col), joint or frame,
// every p.d[k] what it holds (where it is declared, computed and read); every line of every file
// fits in 120 characters (emit/wrap.hpp).
// Sums and products of three or more operands are associated by when their operands are ready
// (the two ready first combined first), so that long sums are not chains; runs of zero outputs
// are short loops.

#include <string>
#include <vector>

#include "gendyn/emit/precision.hpp"
#include "gendyn/ir/graph.hpp"
#include "gendyn/kernels/kernel_set.hpp"
#include "gendyn/model/robot_model.hpp"

namespace gendyn::emit {

struct EmitOptions {
  std::string cpp_namespace;  // default: the model name
  std::string passes;         // for the banner
  std::string tool_version;
  // Tree form: every output written out in full, no temporaries and no precomputed sin/cos, as a
  // computer-algebra system prints it (the source report's unsimplified kernels). Only for
  // measuring what sharing buys; the default DAG form is what users should compile.
  bool tree = false;
  // std::sin/std::cos for the joint angles instead of the model header's inline sin_cos().
  bool std_trig = false;
  // NAME_batch.{hpp,cpp}: every kernel over n states (structure of arrays, SIMD lanes).
  bool batch = false;
  // float kernels (--precision float): every array, Params member, temporary and constant a float,
  // the model header's sin_cos() in float arithmetic; no Kernels binding (the runtime is double).
  Precision precision;
  std::vector<std::string> regrouped;  // kernels derived from regrouped (base) inertial parameters
  bool forward_dynamics_aba = false;   // forward_dynamics is the articulated-body algorithm's
};

struct GeneratedFile {
  std::string name;  // file name relative to the output directory
  std::string content;
};

// The statements of one kernel body (without braces), indented by two spaces.
std::string emit_body(const ir::Kernel& k, bool tree = false, bool std_trig = false);

// `derived` holds the default values of the hoisted parameter expressions p.d[k].
std::vector<GeneratedFile> emit_cpp(const model::RobotModel& m,
                                    const std::vector<std::pair<std::string, double>>& params,
                                    const std::vector<double>& derived, const kernels::KernelSet& kernels,
                                    const EmitOptions& opt);

}  // namespace gendyn::emit
