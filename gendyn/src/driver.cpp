#include "gendyn/driver.hpp"

#include <fmt/format.h>

#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "gendyn/passes/count_ops.hpp"
#include "gendyn/passes/fold_constants.hpp"
#include "gendyn/passes/hoist_params.hpp"

#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/ik.hpp"
#include "gendyn/sym/lower.hpp"
#include "gendyn/sym/regressor.hpp"

namespace gendyn {
namespace {

// Counts an expression as the tree it prints as (no sharing), with each distinct sin/cos
// evaluated once: the source report's "raw" form.
struct TreeCounter {
  passes::OpCount c;
  std::set<GiNaC::ex, GiNaC::ex_is_less> trig;

  void count(const GiNaC::ex& e) {
    using namespace GiNaC;
    if (is_a<add>(e)) {
      c.add += static_cast<long>(e.nops()) - 1;
    } else if (is_a<mul>(e)) {
      long factors = 0;
      for (std::size_t i = 0; i < e.nops(); ++i) {
        const ex& f = e.op(i);
        if (is_a<numeric>(f) && (f.is_equal(-1) || f.is_equal(1))) continue;
        ++factors;
      }
      c.mul += std::max(0L, factors - 1);
    } else if (is_a<power>(e)) {
      ex k = e.op(1);
      if (is_a<numeric>(k) && ex_to<numeric>(k).is_integer()) {
        long n = ex_to<numeric>(k).to_long();
        c.mul += std::labs(n) - 1;
        if (n < 0) c.div += 1;
      } else {
        c.sqrt += 1;
      }
    } else if (is_ex_the_function(e, sin) || is_ex_the_function(e, cos)) {
      if (trig.insert(e).second) (is_ex_the_function(e, sin) ? c.sin : c.cos) += 1;
      return;
    }
    for (std::size_t i = 0; i < e.nops(); ++i) count(e.op(i));
  }
};

// The raw stage of `kernel`: its outputs expanded and counted as trees. The piecewise friction
// law has no expanded form; where the kernel adds it (τ and F), it is counted as the kernels
// compute it, plus the addition that joins it to the rest.
passes::OpCount raw_count(const std::vector<GiNaC::ex>& outputs, const sym::Derivation& d, const std::string& kernel) {
  TreeCounter t;
  for (const auto& e : outputs) t.count(e.expand());
  if (kernel != "inverse_dynamics" && kernel != "dynamics") return t.c;
  ir::Kernel friction;
  for (int i = 0; i < d.dof; ++i)
    if (d.friction[static_cast<std::size_t>(i)].present) {
      friction.outputs.push_back({"f", i, sym::lower_friction(d, i, friction.graph)});
      t.c.add += 1;
    }
  const passes::OpCount f = passes::count_ops(friction);
  t.c.add += f.add;
  t.c.mul += f.mul;
  t.c.div += f.div;
  t.c.sqrt += f.sqrt;
  t.c.other += f.other;
  return t.c;
}

constexpr int kMaxRawDof = 6;  // full expansion grows exponentially (UR3: ~2e5 multiplications, 3 s)

}  // namespace

namespace {

std::vector<GiNaC::ex> raw_outputs(const sym::Derivation& d, const std::string& kernel) {
  const unsigned n = static_cast<unsigned>(d.dof);
  std::vector<GiNaC::ex> outs;
  if (kernel == "transforms")
    for (const auto& T : d.transforms)
      for (unsigned i = 0; i < 12; ++i) outs.push_back(T(i / 4, i % 4));
  if (kernel == "dynamics" || kernel == "mass_matrix")
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j <= i; ++j) outs.push_back(d.M(i, j));
  if (kernel == "dynamics") {
    outs.insert(outs.end(), d.V.begin(), d.V.end());
    for (unsigned i = 0; i < n; ++i) outs.push_back(d.F_wrench[i] + d.F_base[i]);  // F, but for friction
  }
  if (kernel == "dynamics" || kernel == "gravity") outs.insert(outs.end(), d.G.begin(), d.G.end());
  if (kernel == "inverse_dynamics") outs.insert(outs.end(), d.tau.begin(), d.tau.end());
  if (kernel == "jacobian" || kernel == "jacobian_tool")
    for (unsigned i = 0; i < 6 * n; ++i) outs.push_back((kernel == "jacobian" ? d.J : d.J_tool)(i / n, i % n));
  return outs;
}

// Runs `k` through the pipeline pass by pass and returns its counts after lowering and after each
// pass (repeats numbered: fold.2).
std::vector<std::pair<std::string, passes::OpCount>> run_stages(ir::Kernel& k, const std::vector<const passes::PassInfo*>& pipeline,
                                                                const passes::PipelineHooks& hooks) {
  std::vector<std::pair<std::string, passes::OpCount>> st{{"lowered", passes::count_ops(k)}};
  const std::vector<std::string> names = passes::stage_names(pipeline);
  for (std::size_t i = 0; i < pipeline.size(); ++i) {
    k = passes::run_pipeline(k, {pipeline[i]}, hooks);
    st.push_back({names[i], passes::count_ops(k)});
  }
  return st;
}

// One derivation lowered and run through the pipeline pass by pass, so the report shows what
// each stage bought (repeats numbered: fold.2).
struct Candidate {
  sym::KernelSet ks;
  std::vector<std::vector<std::pair<std::string, passes::OpCount>>> stages;  // per kernel
  std::vector<passes::OpCount> final_counts;                                // after hoisting
};

Candidate optimise(const sym::Derivation& d, const GenerateOptions& opt, const passes::PipelineHooks& hooks) {
  sym::LowerOptions lo;
  lo.expand = opt.expand || opt.trig_reduce;
  lo.trig_reduce = opt.trig_reduce;
  lo.kernels = opt.kernels;
  Candidate c{sym::lower(d, lo), {}, {}};
  auto pipeline = passes::parse_pipeline(opt.passes);
  for (ir::Kernel* k : c.ks.all()) c.stages.push_back(run_stages(*k, pipeline, hooks));
  sym::KernelSet hoisted = c.ks;
  passes::hoist_params(hoisted.all());
  for (ir::Kernel* k : hoisted.all()) c.final_counts.push_back(passes::count_ops(*k));
  return c;
}

}  // namespace

GenerateResult generate(const model::RobotModel& m, const GenerateOptions& opt) {
  // The model as written, and (by default) with its inertial parameters regrouped into base
  // parameters: the same dynamics, usually far fewer operations, but not always (a regrouped
  // mass can land on a link whose own terms were cheap). Each kernel keeps the cheaper form.
  sym::DeriveOptions dopt;
  dopt.symbolic_inertial = opt.symbolic_inertial;
  dopt.friction = opt.friction;
  dopt.regroup = false;
  sym::Derivation d = sym::derive(m, dopt);
  Candidate plain = optimise(d, opt, opt.hooks);
  std::optional<Candidate> grouped;
  if (opt.regroup) {
    dopt.regroup = true;
    passes::PipelineHooks hooks = opt.hooks;
    if (opt.hooks.after_pass)
      hooks.after_pass = [&](const std::string& pass, const ir::Kernel& k) {
        ir::Kernel named = k;
        named.name += " (regrouped)";
        opt.hooks.after_pass(pass, named);
      };
    grouped = optimise(sym::derive(m, dopt), opt, hooks);
  }
  GenerateResult r;
  sym::KernelSet ks = plain.ks;
  std::vector<ir::Kernel*> chosen = ks.all();
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    KernelReport rep;
    rep.kernel = chosen[i]->name;
    std::vector<GiNaC::ex> raw = d.dof <= kMaxRawDof ? raw_outputs(d, rep.kernel) : std::vector<GiNaC::ex>{};
    if (!raw.empty()) rep.stages.push_back({"raw", raw_count(raw, d, rep.kernel)});
    const Candidate* c = &plain;
    // The transform list has no inertia in it: only a different GiNaC term order could make its
    // "regrouped" twin cheaper. Nor have the Jacobians: for them the cheaper twin is kept, but it
    // is the same kernel in another term order, so it carries no regrouping note.
    static const std::set<std::string> kKinematic = {"jacobian", "jacobian_tool", "frame_jacobians", "frame_jacobians_local",
                                                      "jacobian_dot"};
    if (grouped && rep.kernel != "transforms" && grouped->final_counts[i].total() < plain.final_counts[i].total()) {
      c = &*grouped;
      *chosen[i] = *grouped->ks.all()[i];
      rep.regrouped = !kKinematic.count(rep.kernel);
    }
    rep.stages.insert(rep.stages.end(), c->stages[i].begin(), c->stages[i].end());
    r.report.push_back(rep);
  }
  if (opt.kernels.count("regressor")) {
    // Its own derivation, last: every link's inertial parameters symbolic, the model as written.
    sym::DeriveOptions ro;
    ro.symbolic_inertial = true;
    ro.friction = opt.friction;
    ro.regroup = false;
    sym::Regressor rg = sym::build_regressor(m, sym::derive(m, ro), opt.friction);
    {
      KernelReport rep;
      rep.kernel = rg.kernel.name;
      rep.stages = run_stages(rg.kernel, passes::parse_pipeline(opt.passes), opt.hooks);
      r.report.push_back(rep);
    }
    {
      // Slotine–Li's regressor two ways (three Newton–Euler passes, or the Christoffel symbols):
      // the cheaper after the passes is the kernel.
      KernelReport polar, christoffel;
      polar.kernel = christoffel.kernel = rg.passivity.name;
      polar.stages = run_stages(rg.passivity, passes::parse_pipeline(opt.passes), opt.hooks);
      christoffel.stages = run_stages(rg.passivity_christoffel, passes::parse_pipeline(opt.passes), opt.hooks);
      if (christoffel.stages.back().second.weighted() < polar.stages.back().second.weighted()) {
        rg.passivity = std::move(rg.passivity_christoffel);
        polar = std::move(christoffel);
      }
      r.report.push_back(polar);
    }
    ks.regressor = std::move(rg.kernel);
    ks.regressor_passivity = std::move(rg.passivity);
    ks.base = std::move(rg.base);
  }
  if (opt.kernels.count("inverse_kinematics")) {
    // Last of all: it makes GiNaC symbols of its own, which must not reorder the terms above.
    sym::IkPlan plan;
    try {
      plan = sym::derive_ik(m, d);
    } catch (const std::exception& e) {  // a bug in the search must not cost the user the other kernels
      plan.solved = false;
      plan.reason = std::string("the derivation failed (") + e.what() + ")";
    }
    if (plan.solved) {
      ks.inverse_kinematics = sym::lower_ik(d, plan);
      ks.ik_solutions = plan.solutions;
      ks.ik_position_only = plan.position_only;
      ks.ik_steps = sym::describe(m, plan);
      KernelReport rep;
      rep.kernel = "inverse_kinematics";
      rep.stages = run_stages(ks.inverse_kinematics, passes::parse_pipeline(opt.passes), opt.hooks);
      r.report.push_back(rep);
    } else {
      r.notes.push_back(fmt::format("{}: no closed-form inverse kinematics: {}; use the numerical solver "
                                    "(runtime/control/ik.hpp) on the generated Jacobian", m.name, plan.reason));
    }
  }
  // Parameter-only work moves to update_params(); "final" is what runs every cycle.
  ks.update_params = passes::hoist_params(ks.all());
  ks.update_params = passes::fold_constants(ks.update_params);
  for (std::size_t i = 0; i < r.report.size(); ++i) r.report[i].stages.push_back({"final", passes::count_ops(*ks.all()[i])});
  // Forward dynamics two ways (M factored in the kernel, or the articulated-body algorithm): the
  // cheaper per model is the kernel; both stay in the report.
  std::optional<bool> fd_regrouped;  // set when the emitted forward_dynamics is the ABA one
  if (!ks.forward_dynamics_aba.name.empty()) {
    auto final_of = [&](const std::string& name) {
      for (const KernelReport& k : r.report)
        if (k.kernel == name) return k.stages.back().second.weighted();
      return 0L;
    };
    const bool aba = final_of("forward_dynamics_aba") < final_of("forward_dynamics");
    for (KernelReport& k : r.report)
      if (k.kernel == "forward_dynamics") k.formulation = aba ? "aba" : "crba_ldlt";
    if (aba) {
      for (const KernelReport& k : r.report)
        if (k.kernel == "forward_dynamics_aba") fd_regrouped = k.regrouped;
      ks.forward_dynamics = ks.forward_dynamics_aba;
      ks.forward_dynamics.name = "forward_dynamics";
    }
    ks.forward_dynamics_aba = ir::Kernel{};
  }
  if (!ks.update_params.outputs.empty()) r.report.push_back({"update_params", {{"final", passes::count_ops(ks.update_params)}}, false, ""});
  std::map<std::string, double> defaults(d.params.begin(), d.params.end());
  std::vector<double> derived = ir::evaluate(ks.update_params, [&](const ir::Input& in) { return defaults.at(in.name); });
  emit::EmitOptions eo;
  eo.cpp_namespace = opt.cpp_namespace;
  eo.passes = opt.passes.empty() ? "none" : opt.passes;  // "" and "none" both mean no pass
  if (opt.expand || opt.trig_reduce) eo.passes = (opt.trig_reduce ? "expand,trig_reduce," : "expand,") + eo.passes;
  eo.tree = opt.tree;
  eo.std_trig = opt.std_trig;
  if (opt.std_trig) eo.passes += " (std trig)";
  for (const KernelReport& k : r.report)
    if (k.kernel == "forward_dynamics" && fd_regrouped ? *fd_regrouped : k.regrouped) eo.regrouped.push_back(k.kernel);
  if (opt.tree) eo.passes += " (tree form)";
  eo.tool_version = kVersion;
  r.files = emit::emit_cpp(m, d.params, derived, ks, eo);
  return r;
}

std::string report_text(const model::RobotModel& m, const std::vector<KernelReport>& r) {
  std::string s = fmt::format("model {} ({} DOF): operation counts per kernel\n", m.name, m.dof());
  s += fmt::format("{:<18} {:<8} {:>7} {:>7} {:>5} {:>5} {:>5} {:>5} {:>6}\n", "kernel", "stage", "add", "mul", "div", "sin", "cos", "sqrt", "other");
  for (const auto& k : r)
    for (const auto& [stage, c] : k.stages)
      s += fmt::format("{:<18} {:<8} {:>7} {:>7} {:>5} {:>5} {:>5} {:>5} {:>6}\n", k.kernel, stage, c.add, c.mul, c.div, c.sin, c.cos, c.sqrt, c.other);
  std::string grouped;
  for (const auto& k : r)
    if (k.regrouped) grouped += (grouped.empty() ? "" : ", ") + k.kernel;
  if (!grouped.empty()) s += "from regrouped (base) inertial parameters: " + grouped + "\n";
  for (const auto& k : r)
    if (!k.formulation.empty())
      s += "forward_dynamics: " + std::string(k.formulation == "aba" ? "articulated-body algorithm (cheaper than M factored in the kernel)"
                                                                    : "M and the bias, LDL^T in the kernel (cheaper than the articulated-body algorithm)") + "\n";
  return s;
}

std::string report_json(const model::RobotModel& m, const std::vector<KernelReport>& r) {
  std::string s = fmt::format("{{\"model\": \"{}\", \"kernels\": {{", m.name);
  for (std::size_t i = 0; i < r.size(); ++i) {
    s += fmt::format("{}\"{}\": {{", i ? ", " : "", r[i].kernel);
    for (std::size_t j = 0; j < r[i].stages.size(); ++j) {
      const auto& [stage, c] = r[i].stages[j];
      s += fmt::format("{}\"{}\": {{\"add\": {}, \"mul\": {}, \"div\": {}, \"sin\": {}, \"cos\": {}, \"sqrt\": {}, \"other\": {}}}",
                       j ? ", " : "", stage, c.add, c.mul, c.div, c.sin, c.cos, c.sqrt, c.other);
    }
    s += "}";
  }
  s += "}, \"forward_dynamics\": \"";
  for (const auto& k : r)
    if (!k.formulation.empty()) s += k.formulation;
  s += "\", \"regrouped\": [";
  bool first = true;
  for (const auto& k : r)
    if (k.regrouped) s += fmt::format("{}\"{}\"", std::exchange(first, false) ? "" : ", ", k.kernel);
  return s + "]}\n";
}

}  // namespace gendyn
