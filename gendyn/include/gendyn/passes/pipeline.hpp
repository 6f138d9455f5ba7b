#pragma once
// The pass pipeline: one explicit, ordered table of passes. `--passes=` picks a sequence of
// names from it; the default is kDefaultPipeline. The pipeline, not each pass, holds the rule
// that no pass adds work: a pass's result is kept only if it costs no more than its input
// (passes::cost), else the input goes on unchanged (run_pass).

#include <functional>
#include <string>
#include <vector>

#include "gendyn/ir/graph.hpp"

namespace gendyn::passes {

struct PassInfo {
  const char* name;
  ir::Kernel (*run)(const ir::Kernel&);
  const char* summary;
};

// Every known pass, in the order of the default pipeline.
const std::vector<PassInfo>& pass_table();

inline constexpr const char* kDefaultPipeline = "fold,trig,fold,pythag,fold,lanes,factor,fold,cse";

// Splits and checks a comma-separated pass list ("none": no pass); throws std::invalid_argument naming an
// unknown pass and the known ones.
std::vector<const PassInfo*> parse_pipeline(const std::string& list);

// The stage name of each pass of a pipeline, as the report prints them: a repeated pass is
// numbered (fold, trig, fold.2, ...).
std::vector<std::string> stage_names(const std::vector<const PassInfo*>& pipeline);

struct PipelineHooks {
  // Called after each pass with its name and result (for --dump-after).
  std::function<void(const std::string& pass, const ir::Kernel&)> after_pass;
  // Accumulates seconds spent per pass (for --time-passes).
  std::function<void(const std::string& pass, double seconds)> timing;
};

// One step of the pipeline: `pass` on `k`, kept only if it costs no more than `k`.
ir::Kernel run_pass(const PassInfo& pass, const ir::Kernel& k);

ir::Kernel run_pipeline(const ir::Kernel& k, const std::vector<const PassInfo*>& passes,
                        const PipelineHooks& hooks = {});

}  // namespace gendyn::passes
