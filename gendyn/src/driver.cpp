#include "gendyn/driver.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

#include "gendyn/passes/count_ops.hpp"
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

// Wall time per stage, for --time-passes: the time since the last switch goes to the stage that
// was running, less what the passes took meanwhile (they report themselves through the pipeline
// hook), so that stages and passes add up to the run.
class StageClock {
 public:
  explicit StageClock(std::function<void(const std::string&, double)> report) : report_(std::move(report)) {}
  StageClock(const StageClock&) = delete;
  StageClock& operator=(const StageClock&) = delete;
  ~StageClock() { enter(""); }

  void enter(const std::string& stage) {
    if (!report_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!stage_.empty()) report_(stage_, std::chrono::duration<double>(now - since_).count() - in_passes_);
    stage_ = stage;
    since_ = now;
    in_passes_ = 0;
  }
  const std::string& current() const { return stage_; }

  // `h` with its timing also counted here (pass time is not stage time).
  passes::PipelineHooks wrap(passes::PipelineHooks h) {
    if (!report_) return h;
    h.timing = [this, user = h.timing](const std::string& pass, double seconds) {
      in_passes_ += seconds;
      if (user) user(pass, seconds);
    };
    return h;
  }

 private:
  std::function<void(const std::string&, double)> report_;
  std::string stage_;
  std::chrono::steady_clock::time_point since_;
  double in_passes_ = 0;
};

// The raw stage's expansion: bottom-up, each distinct subexpression once (the derivation's
// outputs share most of their subtrees, and GiNaC's expand() would multiply a shared one out at
// every occurrence), with a work budget. Before a product is multiplied out its cost is bounded
// from its factors' expanded forms (the number of terms it can have, times the factors each term
// carries) and charged: the expansion stops deterministically once a kernel has spent its budget,
// before the blow-up rather than after it. The result is GiNaC's expanded form, as e.expand().
// What is charged depends on the expressions alone, not on GiNaC's term order (memory addresses):
// subexpressions are told apart by structure, not by object; a sum and its negation, one of which
// GiNaC makes inside a product by the sign of the sum's hash-first term, are expanded once; and a
// product's numeric coefficient costs nothing (-x*y costs what x*y does, and is x*y expanded once).
class RawExpander {
 public:
  struct Exhausted {};

  void reset(long budget) { left_ = static_cast<double>(budget); }
  // At most the budget: the charge that passes it depends on the order the expansion met the
  // subexpressions in (GiNaC's term order), the total does not.
  long spent(long budget) const { return std::min(budget, budget - static_cast<long>(left_)); }

  GiNaC::ex expand(const GiNaC::ex& e) { return walk(e).e; }

 private:
  struct Expanded {
    GiNaC::ex e;
    double terms = 1, factors = 1;  // terms of the sum, factors of all its terms together
  };

  // Factors of one term, its numeric coefficient not counted.
  static double factors_of(const GiNaC::ex& t) {
    using namespace GiNaC;
    if (!is_a<mul>(t)) return 1;
    const std::size_t n = t.nops();
    return static_cast<double>(is_a<numeric>(t.op(n - 1)) ? n - 1 : n);
  }

  Expanded walk(const GiNaC::ex& e) {
    using namespace GiNaC;
    if (e.nops() == 0) return {e};  // symbols and numbers
    if (auto it = memo_.find(e); it != memo_.end()) return it->second;
    if (is_a<add>(e)) {
      if (auto it = memo_.find(-e); it != memo_.end()) {
        Expanded x = it->second;
        x.e = (-x.e).expand();
        memo_.emplace(e, x);
        return x;
      }
    }
    if (is_a<mul>(e) && is_a<numeric>(e.op(e.nops() - 1))) {  // c·P costs what P costs
      exvector f;
      for (std::size_t i = 0; i + 1 < e.nops(); ++i) f.push_back(e.op(i));
      Expanded x = walk(mul(f));
      x.e = (x.e * e.op(e.nops() - 1)).expand();
      memo_.emplace(e, x);
      return x;
    }
    std::vector<Expanded> ops;
    for (std::size_t i = 0; i < e.nops(); ++i) ops.push_back(walk(e.op(i)));
    exvector xs;
    for (const Expanded& o : ops) xs.push_back(o.e);
    ex r;
    if (is_a<add>(e)) {
      double cost = 0;
      for (const Expanded& o : ops) cost += o.factors;
      charge(cost);
      r = ex(add(xs)).expand();
    } else if (is_a<mul>(e)) {
      double terms = 1, width = 0;  // result terms, factors per result term
      for (const Expanded& o : ops) {  // (no numeric coefficient: split off above)
        terms *= o.terms;
        width += o.factors / o.terms;
      }
      charge(terms * width);
      r = terms < 256 ? ex(mul(xs)).expand() : sym::multiply_out({xs});  // GiNaC's own is quicker on short ones
    } else if (is_a<power>(e)) {
      const ex& k = e.op(1);
      double p = 1;
      if (is_a<numeric>(k) && ex_to<numeric>(k).is_integer()) p = std::max(1.0, std::abs(ex_to<numeric>(k).to_double()));
      charge(std::pow(ops[0].terms, p) * p * ops[0].factors / ops[0].terms);
      r = pow(xs[0], k).expand();
    } else {  // sin, cos: their arguments (q + offset) are small; GiNaC expands them
      r = e.expand();
    }
    Expanded x{r, 1, 1};
    if (is_a<add>(r)) {
      x.terms = static_cast<double>(r.nops());
      x.factors = 0;
      for (std::size_t i = 0; i < r.nops(); ++i) x.factors += factors_of(r.op(i));
    } else {
      x.factors = factors_of(r);
    }
    charge(x.factors);
    memo_.emplace(e, x);
    return x;
  }

  void charge(double units) {
    left_ -= units;
    if (left_ < 0) throw Exhausted{};
  }

  // By structure (GiNaC's hash only picks the bucket; equality is structural).
  std::unordered_map<GiNaC::ex, Expanded, std::hash<GiNaC::ex>, GiNaC::ex_is_equal> memo_;
  double left_ = 0;
};

// The raw stage of `kernel`: its outputs expanded and counted as trees. The piecewise friction
// law has no expanded form; where the kernel adds it (τ and F), it is counted as the kernels
// compute it, plus the addition that joins it to the rest. Nothing when the expansion exceeds the
// budget.
std::optional<passes::OpCount> raw_count(const std::vector<GiNaC::ex>& outputs, const sym::Derivation& d,
                                         const kernels::KernelSpec& spec, RawExpander& x, long budget) {
  TreeCounter t;
  x.reset(budget);
  try {
    for (const auto& e : outputs) t.count(x.expand(e));
  } catch (const RawExpander::Exhausted&) {
    return std::nullopt;
  }
  if (!spec.raw_friction) return t.c;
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

}  // namespace

namespace {

// Runs `k` through the pipeline pass by pass and returns its counts after lowering and after each
// pass (repeats numbered: fold.2).
std::vector<std::pair<std::string, passes::OpCount>> run_stages(ir::Kernel& k, const std::vector<const passes::PassInfo*>& pipeline,
                                                                const passes::PipelineHooks& hooks, StageClock& clock) {
  const std::string back = clock.current();
  clock.enter("count");  // the passes time themselves
  // Ids from the structure alone before any pass sees them (the lowering makes nodes in GiNaC's
  // term order, which follows memory addresses).
  k = ir::canonicalize(k);
  std::vector<std::pair<std::string, passes::OpCount>> st{{"lowered", passes::count_ops(k)}};
  const std::vector<std::string> names = passes::stage_names(pipeline);
  for (std::size_t i = 0; i < pipeline.size(); ++i) {
    k = passes::run_pipeline(k, {pipeline[i]}, hooks);
    st.push_back({names[i], passes::count_ops(k)});
  }
  clock.enter(back);
  return st;
}

// One derivation lowered and run through the pipeline pass by pass, so the report shows what
// each stage bought (repeats numbered: fold.2).
struct Candidate {
  kernels::KernelSet ks;
  std::vector<std::vector<std::pair<std::string, passes::OpCount>>> stages;  // per kernel
  std::vector<passes::OpCount> final_counts;                                // after hoisting
};

Candidate optimise(const sym::Derivation& d, const GenerateOptions& opt, const passes::PipelineHooks& hooks, StageClock& clock,
                   const std::string& which) {
  sym::LowerOptions lo;
  lo.expand = opt.expand || opt.trig_reduce;
  lo.trig_reduce = opt.trig_reduce;
  lo.kernels = opt.kernels;
  clock.enter("lower" + which);
  Candidate c{sym::lower(d, lo), {}, {}};
  auto pipeline = passes::parse_pipeline(opt.passes);
  for (ir::Kernel* k : c.ks.all()) c.stages.push_back(run_stages(*k, pipeline, hooks, clock));
  clock.enter("hoist" + which);
  kernels::KernelSet hoisted = c.ks;
  passes::hoist_params(hoisted.all());
  for (ir::Kernel* k : hoisted.all()) c.final_counts.push_back(passes::count_ops(*k));
  return c;
}

}  // namespace

GenerateResult generate(const model::RobotModel& m, const GenerateOptions& requested) {
  GenerateOptions opt = requested;
  // The model as written, and (by default) with its inertial parameters regrouped into base
  // parameters: the same dynamics, usually far fewer operations, but not always (a regrouped
  // mass can land on a link whose own terms were cheap). Each kernel keeps the cheaper form.
  StageClock clock(opt.stage_timing);
  const passes::PipelineHooks plain_hooks = clock.wrap(opt.hooks);
  sym::DeriveOptions dopt;
  dopt.symbolic_inertial = opt.symbolic_inertial;
  dopt.friction = opt.friction;
  dopt.regroup = false;
  clock.enter("derive");
  sym::Derivation d = sym::derive(m, dopt);
  // A joint that moves no inertia (every link beyond it massless about its axis, as some public
  // URDFs write sensor and finger links) has a zero on M's diagonal: M is singular, and forward
  // dynamics does not exist. Everything else is generated.
  std::string massless;
  const int base_dof = d.floating ? 6 : 0;
  for (int i = base_dof; i < d.dof; ++i)
    if (d.M(static_cast<unsigned>(i), static_cast<unsigned>(i)).is_zero())
      massless += (massless.empty() ? "" : ", ") +
                  m.joints[static_cast<std::size_t>(m.independent_joints()[static_cast<std::size_t>(i - base_dof)])].name;
  // Forward dynamics and its derivatives leave the requested kernels; "a and b", those that were in.
  auto drop_forward_dynamics = [&] {
    std::string list;
    for (const char* k : {"forward_dynamics", "forward_dynamics_derivatives"})
      if (opt.kernels.erase(k)) list += (list.empty() ? "" : " and ") + std::string(k);
    return list;
  };
  GenerateResult r;
  if (!massless.empty())
    if (const std::string list = drop_forward_dynamics(); !list.empty()) {
      const bool one = massless.find(',') == std::string::npos;
      r.notes.push_back(fmt::format("{}: joint{} {} move{} no inertia (every link beyond massless about the axis): M is singular, so "
                                    "no {} (give those links their inertia, or --lock the joints)",
                                    m.name, one ? "" : "s", massless, one ? "s" : "", list));
    }
  if (d.dof > opt.max_dense_factor_dof)
    if (const std::string list = drop_forward_dynamics(); !list.empty())
      r.notes.push_back(fmt::format("{}: {} coordinates: no {} (M is factored densely in the kernel, about n^3/6 "
                                    "multiplications; generated up to {} coordinates: --max-factor-dof)",
                                    m.name, d.dof, list, opt.max_dense_factor_dof));
  Candidate plain = optimise(d, opt, plain_hooks, clock, "");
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
    hooks = clock.wrap(hooks);
    clock.enter("derive (regrouped)");
    const sym::Derivation dg = sym::derive(m, dopt);
    grouped = optimise(dg, opt, hooks, clock, " (regrouped)");
  }
  clock.enter("select");
  kernels::KernelSet ks = plain.ks;
  std::vector<ir::Kernel*> chosen = ks.all();
  RawExpander expander;
  std::string raw_skipped;  // kernels whose raw stage exceeded the budget
  // The stage as a whole gets two kernels' budgets: a model where every kernel would run into its
  // budget stops after two of them rather than trying each.
  long raw_left = 2 * opt.raw_budget;
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    KernelReport rep;
    rep.kernel = chosen[i]->name;
    if (opt.raw_stage) {
      clock.enter("raw");
      const kernels::KernelSpec& spec = kernels::spec(rep.kernel);
      const std::vector<GiNaC::ex> raw = spec.raw ? spec.raw(d) : std::vector<GiNaC::ex>{};
      if (!raw.empty()) {
        const long budget = std::min(opt.raw_budget, raw_left);
        const auto count = budget > 0 ? raw_count(raw, d, spec, expander, budget) : std::nullopt;
        rep.raw_work = budget > 0 ? expander.spent(budget) : 0;
        raw_left -= rep.raw_work;
        if (count) {
          rep.stages.push_back({"raw", *count});
        } else {
          raw_skipped += (raw_skipped.empty() ? "" : ", ") + rep.kernel;
        }
      }
      clock.enter("select");
    }
    const Candidate* c = &plain;
    // The transform list and the Jacobians have no inertia in them: their regrouped twins are the
    // same kernels (the lowering does not depend on GiNaC's term order), never cheaper.
    if (grouped && kernels::spec(rep.kernel).inertia && passes::cost(grouped->final_counts[i]) < passes::cost(plain.final_counts[i])) {
      c = &*grouped;
      *chosen[i] = *grouped->ks.all()[i];
      rep.regrouped = true;
    }
    rep.stages.insert(rep.stages.end(), c->stages[i].begin(), c->stages[i].end());
    r.report.push_back(rep);
  }
  if (!raw_skipped.empty())
    r.notes.push_back(fmt::format("{}: raw stage skipped: expansion exceeds budget ({} work units per kernel, {} in all) for {}",
                                  m.name, opt.raw_budget, 2 * opt.raw_budget, raw_skipped));
  // A floating base: the kernels whose coordinates' rates must be the velocities, and the
  // fixed-base ones, are left out (kernels::KernelSpec::fixed_base_only).
  if (d.floating) {
    std::string left;
    for (const kernels::KernelSpec& s : kernels::kernel_registry())
      if (s.fixed_base_only && !s.alternative_of && !s.selected_with && opt.kernels.erase(s.name)) left += (left.empty() ? "" : ", ") + std::string(s.name);
    if (!left.empty())
      r.notes.push_back(m.name + ": a floating base: no " + left +
                        " (the base's quaternion and twist are not coordinates and their rates; these kernels are fixed-base for now)");
  }
  // Coupled (mimic) joints: the regressor's friction columns and the IK search are per joint.
  if (d.coupled && (opt.kernels.count("regressor") || opt.kernels.count("inverse_kinematics")))
    r.notes.push_back(m.name + ": coupled (mimic) joints on the chain: no regressor and no closed-form inverse kinematics "
                               "(use the numerical solver on the generated Jacobian)");
  if (opt.kernels.count("regressor") && !d.coupled && d.dof > opt.max_regressor_dof) {
    r.notes.push_back(fmt::format("{}: {} coordinates: no regressor (a column per inertial parameter, one derivative pass "
                                  "each; generated up to {} coordinates: --max-regressor-dof)",
                                  m.name, d.dof, opt.max_regressor_dof));
    opt.kernels.erase("regressor");
  }
  if (opt.kernels.count("regressor") && !d.coupled) {
    // Its own derivation, last: every link's inertial parameters symbolic, the model as written.
    sym::DeriveOptions ro;
    ro.symbolic_inertial = true;
    ro.friction = opt.friction;
    ro.regroup = false;
    clock.enter("derive (regressor)");
    const sym::Derivation dr = sym::derive(m, ro);
    clock.enter("regressor");
    sym::Regressor rg = sym::build_regressor(m, dr, opt.friction);
    {
      KernelReport rep;
      rep.kernel = rg.kernel.name;
      rep.stages = run_stages(rg.kernel, passes::parse_pipeline(opt.passes), plain_hooks, clock);
      r.report.push_back(rep);
    }
    {
      // Slotine–Li's regressor two ways (three Newton–Euler passes, or the Christoffel symbols):
      // the cheaper after the passes is the kernel.
      KernelReport polar, christoffel;
      polar.kernel = christoffel.kernel = rg.passivity.name;
      polar.stages = run_stages(rg.passivity, passes::parse_pipeline(opt.passes), plain_hooks, clock);
      christoffel.stages = run_stages(rg.passivity_christoffel, passes::parse_pipeline(opt.passes), plain_hooks, clock);
      if (passes::cost(christoffel.stages.back().second) < passes::cost(polar.stages.back().second)) {
        rg.passivity = std::move(rg.passivity_christoffel);
        polar = std::move(christoffel);
      }
      r.report.push_back(polar);
    }
    ks["regressor"] = std::move(rg.kernel);
    ks["regressor_passivity"] = std::move(rg.passivity);
    ks.base = std::move(rg.base);
  }
  if (opt.kernels.count("inverse_kinematics") && d.tree)
    r.notes.push_back(m.name + ": a kinematic tree: no closed-form inverse kinematics (use the numerical solver on the generated "
                               "frame Jacobians)");
  if (opt.kernels.count("inverse_kinematics") && !d.coupled && !d.tree) {
    // The search makes GiNaC symbols of its own; since the lowering does not depend on GiNaC's term
    // order, they change nothing in the kernels above.
    sym::IkPlan plan;
    clock.enter("ik search");
    if (opt.ik_budget <= 0) {
      plan.reason = "no search (its budget is 0: --ik-budget=0)";
    } else {
      try {
        sym::IkOptions io;
        io.budget = opt.ik_budget;
        plan = sym::derive_ik(m, d, io);
      } catch (const std::exception& e) {  // a bug in the search must not cost the user the other kernels
        plan.solved = false;
        plan.reason = std::string("the derivation failed (") + e.what() + ")";
      }
    }
    if (plan.solved) {
      clock.enter("ik lower");
      ks["inverse_kinematics"] = sym::lower_ik(d, plan);
      ks.ik.solutions = plan.solutions;
      ks.ik.position_only = plan.position_only;
      ks.ik.steps = sym::describe(m, plan);
      KernelReport rep;
      rep.kernel = "inverse_kinematics";
      rep.stages = run_stages(ks["inverse_kinematics"], passes::parse_pipeline(opt.passes), plain_hooks, clock);
      r.report.push_back(rep);
    } else {
      r.notes.push_back(fmt::format("{}: no closed-form inverse kinematics: {}; use the numerical solver "
                                    "(runtime/control/ik.hpp) on the generated Jacobian", m.name, plan.reason));
    }
  }
  // Parameter-only work moves to update_params(); "final" is what runs every cycle.
  clock.enter("hoist");
  ks.update_params = passes::hoist_params(ks.all());
  ks.update_params = passes::run_pipeline(ks.update_params, passes::parse_pipeline("fold"));
  for (std::size_t i = 0; i < r.report.size(); ++i) r.report[i].stages.push_back({"final", passes::count_ops(*ks.all()[i])});
  // Forward dynamics two ways (M factored in the kernel, or the articulated-body algorithm): the
  // cheaper per model is the kernel; both stay in the report.
  std::optional<bool> fd_regrouped;  // set when the emitted forward_dynamics is the ABA one
  if (ks.find("forward_dynamics_aba")) {
    auto final_of = [&](const std::string& name) {
      for (const KernelReport& k : r.report)
        if (k.kernel == name) return passes::cost(k.stages.back().second);
      return 0L;
    };
    const bool aba = final_of("forward_dynamics_aba") < final_of("forward_dynamics");
    for (KernelReport& k : r.report)
      if (k.kernel == "forward_dynamics") k.formulation = aba ? "aba" : "crba_ldlt";
    if (aba) {
      for (const KernelReport& k : r.report)
        if (k.kernel == "forward_dynamics_aba") fd_regrouped = k.regrouped;
      ks["forward_dynamics"] = ks["forward_dynamics_aba"];
      ks["forward_dynamics"].name = "forward_dynamics";
    }
    ks["forward_dynamics_aba"] = ir::Kernel{};
  }
  if (!ks.update_params.outputs.empty()) r.report.push_back({"update_params", {{"final", passes::count_ops(ks.update_params)}}, false, "", 0});
  std::map<std::string, double> defaults(d.params.begin(), d.params.end());
  std::vector<double> derived = ir::evaluate(ks.update_params, [&](const ir::Input& in) { return defaults.at(in.name); });
  emit::EmitOptions eo;
  eo.cpp_namespace = opt.cpp_namespace;
  eo.passes = opt.passes.empty() ? "none" : opt.passes;  // "" and "none" both mean no pass
  if (opt.expand || opt.trig_reduce) eo.passes = (opt.trig_reduce ? "expand,trig_reduce," : "expand,") + eo.passes;
  eo.tree = opt.tree;
  eo.std_trig = opt.std_trig;
  eo.batch = opt.batch;
  eo.precision.single = opt.single;
  if (opt.std_trig) eo.passes += " (std trig)";
  if (opt.single) eo.passes += " (float)";
  for (const KernelReport& k : r.report)
    if (k.kernel == "forward_dynamics" && fd_regrouped ? *fd_regrouped : k.regrouped) eo.regrouped.push_back(k.kernel);
  if (opt.tree) eo.passes += " (tree form)";
  for (const KernelReport& k : r.report)
    if (k.kernel == "forward_dynamics") eo.forward_dynamics_aba = k.formulation == "aba";
  eo.tool_version = kVersion;
  clock.enter("emit");
  r.files = emit::emit_cpp(m, d.params, derived, ks, eo);
  clock.enter("free");  // the derivations and kernels going out of scope
  return r;
}

// The batched kernels' cost per state: the final stage's arithmetic on vectors of 2, 4 and 8 states
// (SSE2, AVX2, AVX-512), twice that many for float kernels.
namespace {
constexpr int kBatchLanes[] = {2, 4, 8};
double per_state(const passes::OpCount& c, int lanes) { return static_cast<double>(c.add + c.mul + c.div) / lanes; }
}  // namespace

std::string report_text(const model::RobotModel& m, const std::vector<KernelReport>& r, bool batch, bool single) {
  const int w = single ? 2 : 1;  // states per double's width
  std::string s = m.floating() ? fmt::format("model {} ({} joints on a floating base: {} velocity coordinates): operation counts per kernel\n",
                                             m.name, m.dof(), m.nv())
                               : fmt::format("model {} ({} DOF): operation counts per kernel\n", m.name, m.dof());
  s += fmt::format("{:<18} {:<8} {:>7} {:>7} {:>5} {:>5} {:>5} {:>5} {:>6} {:>6} {:>8}\n", "kernel", "stage", "add", "mul", "div", "sin", "cos",
                   "sqrt", "other", "paired", "shuffles");
  for (const auto& k : r)
    for (const auto& [stage, c] : k.stages)
      s += fmt::format("{:<18} {:<8} {:>7} {:>7} {:>5} {:>5} {:>5} {:>5} {:>6} {:>6} {:>8}\n", k.kernel, stage, c.add, c.mul, c.div, c.sin, c.cos,
                       c.sqrt, c.other, c.paired, c.shuffles);
  bool lanes = false;
  for (const auto& k : r)
    for (const auto& st : k.stages) lanes |= st.second.paired > 0;
  if (lanes)
    s += "(paired: the part of add + mul + 4 div done in the second lanes of 2-lane vector operations (the lanes pass); "
       "shuffles: moves between lanes)\n";
  std::string grouped;
  for (const auto& k : r)
    if (k.regrouped) grouped += (grouped.empty() ? "" : ", ") + k.kernel;
  if (!grouped.empty()) s += "from regrouped (base) inertial parameters: " + grouped + "\n";
  for (const auto& k : r)
    if (!k.formulation.empty())
      s += "forward_dynamics: " + std::string(k.formulation == "aba" ? "articulated-body algorithm (cheaper than M factored in the kernel)"
                                                                    : "M and the bias, LDL^T in the kernel (cheaper than the articulated-body algorithm)") + "\n";
  if (batch) {
    s += fmt::format("batched (--batch): per state, the final stage's add + mul + div as vector operations of SSE2 ({} states), "
                     "AVX2 ({}) and AVX-512 ({})\n", kBatchLanes[0] * w, kBatchLanes[1] * w, kBatchLanes[2] * w);
    s += fmt::format("{:<18} {:>8} {:>8} {:>8}\n", "kernel", "sse2", "avx2", "avx512");
    for (const auto& k : r)
      if (k.kernel != "update_params" && !k.stages.empty() && k.stages.back().first == "final")
        s += fmt::format("{:<18} {:>8.1f} {:>8.1f} {:>8.1f}\n", k.kernel, per_state(k.stages.back().second, kBatchLanes[0] * w),
                         per_state(k.stages.back().second, kBatchLanes[1] * w), per_state(k.stages.back().second, kBatchLanes[2] * w));
  }
  return s;
}

// One stage per line, so that every line is short (the generated report files keep the line
// limit of all generated files): {"model": ..., "kernels": {KERNEL: {STAGE: {...}}}, ...}.
std::string report_json(const model::RobotModel& m, const std::vector<KernelReport>& r, bool batch, bool single) {
  const int w = single ? 2 : 1;
  std::string s = fmt::format("{{\n  \"model\": \"{}\",\n  \"kernels\": {{", m.name);
  for (std::size_t i = 0; i < r.size(); ++i) {
    s += fmt::format("{}\n    \"{}\": {{", i ? "," : "", r[i].kernel);
    for (std::size_t j = 0; j < r[i].stages.size(); ++j) {
      const auto& [stage, c] = r[i].stages[j];
      // Pairs (the lanes pass) on a line of their own, where there are any.
      const std::string lanes = c.paired || c.shuffles ? fmt::format(",\n        \"paired\": {}, \"shuffles\": {}", c.paired, c.shuffles) : "";
      s += fmt::format("{}\n      \"{}\": {{\"add\": {}, \"mul\": {}, \"div\": {}, \"sin\": {}, \"cos\": {}, \"sqrt\": {}, \"other\": {}{}}}",
                       j ? "," : "", stage, c.add, c.mul, c.div, c.sin, c.cos, c.sqrt, c.other, lanes);
    }
    s += "\n    }";
  }
  s += "\n  },\n  \"forward_dynamics\": \"";
  for (const auto& k : r)
    if (!k.formulation.empty()) s += k.formulation;
  s += "\",\n  \"regrouped\": [";
  std::string line;
  bool first = true;
  for (const auto& k : r) {
    if (!k.regrouped) continue;
    const std::string item = fmt::format("\"{}\"", k.kernel);
    if (!first) line += ",";
    if (!line.empty() && line.size() + 1 + item.size() > 96) {
      s += "\n    " + line;
      line.clear();
    }
    line += (line.empty() ? "" : " ") + item;
    first = false;
  }
  if (!line.empty()) s += "\n    " + line + "\n  ";
  s += "]";
  if (batch) {  // {KERNEL: [per state at 2, 4, 8 lanes]} (float: 4, 8, 16)
    s += fmt::format(",\n  \"batch_ops_per_state\": {{\"lanes\": [{}, {}, {}]", kBatchLanes[0] * w, kBatchLanes[1] * w, kBatchLanes[2] * w);
    for (const auto& k : r)
      if (k.kernel != "update_params" && !k.stages.empty() && k.stages.back().first == "final") {
        const passes::OpCount& c = k.stages.back().second;
        s += fmt::format(",\n    \"{}\": [{}, {}, {}]", k.kernel, per_state(c, kBatchLanes[0] * w), per_state(c, kBatchLanes[1] * w),
                         per_state(c, kBatchLanes[2] * w));
      }
    s += "\n  }";
  }
  return s + "\n}\n";
}

}  // namespace gendyn
