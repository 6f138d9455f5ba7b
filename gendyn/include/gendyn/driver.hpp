#pragma once
// The whole generator as one call: model -> derivation -> IR -> passes -> C++ files + counts.

#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "gendyn/emit/cpp_emitter.hpp"
#include "gendyn/model/robot_model.hpp"
#include "gendyn/passes/count_ops.hpp"
#include "gendyn/passes/pipeline.hpp"
#include "gendyn/sym/ik.hpp"
#include "gendyn/sym/lower.hpp"

namespace gendyn {

inline constexpr const char* kVersion = "0.1.0";

struct GenerateOptions {
  std::string passes = passes::kDefaultPipeline;
  std::string cpp_namespace;
  bool expand = false;  // emit the raw expanded form (see sym::LowerOptions)
  bool trig_reduce = false;  // and trig-reduce it (implies expand; see sym/trig_reduce.hpp)
  bool tree = false;    // emit without sharing (see emit::EmitOptions::tree)
  bool std_trig = false;  // see emit::EmitOptions::std_trig
  bool batch = false;     // see emit::EmitOptions::batch
  bool single = false;    // float kernels (emit::EmitOptions::precision)
  bool symbolic_inertial = false;  // see sym::DeriveOptions
  bool friction = true;
  bool regroup = true;  // also try base-parameter regrouping, keep it per kernel where cheaper
  // Optional kernels to generate (kernels::optional_kernels()); all of them by default.
  std::set<std::string> kernels{kernels::optional_kernels().begin(), kernels::optional_kernels().end()};
  passes::PipelineHooks hooks;
  // The report's "raw" stage (every output fully expanded, only to be counted): exponential in the
  // joints, so only worth it when the counts are read (the CLI asks for it with --report only).
  bool raw_stage = true;
  // Work budget of the raw stage, per kernel: the terms its expansion multiplies out, each weighted
  // by its factors (bounded before each product is formed, and counted on the expressions alone,
  // not on GiNaC's term order, so deterministic; about 0.2 µs and 30 bytes each). Past it the
  // kernel's raw stage is left out, with a note; the stage as a whole stops at twice the budget.
  // The shipped ur3 needs 2.2e6 (dynamics); general
  // geometry of five joints, more than the budget for three kernels.
  static constexpr long kDefaultRawBudget = 8'000'000;
  long raw_budget = kDefaultRawBudget;
  // Forward dynamics factors M in the kernel, densely (LDLᵀ unrolled, about n³/6 multiplications,
  // and its derivatives n times that): above this many coordinates the two kernels are left out,
  // with a note, so that generation stays bounded (a 101-joint dual-arm robot with hands ran out of
  // minutes and gigabytes). A factorisation that follows a tree's sparsity is issue 16's next step.
  static constexpr int kDefaultMaxDenseFactorDof = 64;
  int max_dense_factor_dof = kDefaultMaxDenseFactorDof;
  // The regressor has a column per inertial parameter (ten per link) and is found by one derivative
  // pass per parameter: above this many coordinates it is left out, with a note (as above).
  static constexpr int kDefaultMaxRegressorDof = 64;
  int max_regressor_dof = kDefaultMaxRegressorDof;
  // Work budget of the closed-form inverse-kinematics search (sym::IkOptions::budget); 0: no search.
  long ik_budget = sym::IkOptions::kDefaultBudget;
  // Called with each stage's own wall time (derive, lower, count, raw, ik search, emit, ...; the
  // passes' time goes to hooks.timing instead), for --time-passes.
  std::function<void(const std::string& stage, double seconds)> stage_timing;
};

struct KernelReport {
  std::string kernel;
  std::vector<std::pair<std::string, passes::OpCount>> stages;  // stage name -> counts
  bool regrouped = false;  // derived from base parameters (cheaper than the model as written)
  std::string formulation;  // forward_dynamics only: "crba_ldlt" or "aba", whichever was cheaper
  long raw_work = 0;  // work units the raw stage spent (GenerateOptions::raw_budget; past it: all of it)
};

struct GenerateResult {
  std::vector<emit::GeneratedFile> files;
  std::vector<KernelReport> report;
  std::vector<std::string> notes;  // for the user, e.g. a kernel that could not be generated and why
};

GenerateResult generate(const model::RobotModel& m, const GenerateOptions& opt);

// `batch`: also the batched kernels' cost per state (gendyn --batch); `single`: float kernels, whose
// vectors hold twice the states.
std::string report_text(const model::RobotModel& m, const std::vector<KernelReport>& r, bool batch = false, bool single = false);
std::string report_json(const model::RobotModel& m, const std::vector<KernelReport>& r, bool batch = false, bool single = false);

}  // namespace gendyn
