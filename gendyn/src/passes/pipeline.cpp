#include "gendyn/passes/pipeline.hpp"

#include <chrono>
#include <map>
#include <stdexcept>

#include "gendyn/ir/lanes.hpp"
#include "gendyn/passes/count_ops.hpp"
#include "gendyn/passes/cse_pairs.hpp"
#include "gendyn/passes/factor_sums.hpp"
#include "gendyn/passes/fold_constants.hpp"
#include "gendyn/passes/pair_lanes.hpp"
#include "gendyn/passes/pythagorean.hpp"
#include "gendyn/passes/rewrite_trig.hpp"

namespace gendyn::passes {

const std::vector<PassInfo>& pass_table() {
  static const std::vector<PassInfo> kTable = {
      {"fold", fold_constants, "constant folding and algebraic clean-up"},
      {"trig", rewrite_trig, "sin/cos of angle + constant -> per-joint sin/cos; phase shifts"},
      {"pythag", pythagorean, "s^2 + c^2 -> 1 inside sums"},
      {"lanes", pair_lanes, "mirrored limbs' twin subexpressions as one 2-lane vector operation"},
      {"factor", factor_sums, "pull factors shared by several terms out of sums (Horner)"},
      {"cse", cse_pairs, "share operand pairs that recur across sums and products"},
  };
  return kTable;
}

std::vector<const PassInfo*> parse_pipeline(const std::string& list) {
  std::vector<const PassInfo*> out;
  if (list == "none") return out;  // the IR exactly as lowered
  std::size_t start = 0;
  while (start <= list.size()) {
    std::size_t end = list.find(',', start);
    if (end == std::string::npos) end = list.size();
    std::string name = list.substr(start, end - start);
    if (!name.empty()) {
      const PassInfo* found = nullptr;
      for (const auto& p : pass_table())
        if (name == p.name) found = &p;
      if (!found) {
        std::string known;
        for (const auto& p : pass_table()) known += (known.empty() ? "" : ", ") + std::string(p.name);
        throw std::invalid_argument("unknown pass '" + name + "' (expected one of " + known + ")");
      }
      out.push_back(found);
    }
    start = end + 1;
  }
  return out;
}

std::vector<std::string> stage_names(const std::vector<const PassInfo*>& pipeline) {
  std::map<std::string, int> seen;
  std::vector<std::string> names;
  for (const PassInfo* p : pipeline) {
    const int n = ++seen[p->name];
    names.push_back(n == 1 ? std::string(p->name) : std::string(p->name) + "." + std::to_string(n));
  }
  return names;
}

ir::Kernel run_pass(const PassInfo& pass, const ir::Kernel& k) {
  // fold, trig and pythag rewrite scalars: after `lanes` they leave the kernel as it is. factor
  // and cse only regroup sums and products, which holds lane by lane.
  if (pass.run != cse_pairs && pass.run != factor_sums && pass.run != pair_lanes && ir::has_lanes(k)) return k;
  ir::Kernel out = pass.run(k);
  if (cost(out) <= cost(k)) return out;
  return k;
}

ir::Kernel run_pipeline(const ir::Kernel& k, const std::vector<const PassInfo*>& passes, const PipelineHooks& hooks) {
  ir::Kernel cur = k;
  for (const PassInfo* p : passes) {
    auto t0 = std::chrono::steady_clock::now();
    cur = run_pass(*p, cur);
    auto t1 = std::chrono::steady_clock::now();
    if (hooks.timing) hooks.timing(p->name, std::chrono::duration<double>(t1 - t0).count());
    if (hooks.after_pass) hooks.after_pass(p->name, cur);
  }
  return cur;
}

}  // namespace gendyn::passes
