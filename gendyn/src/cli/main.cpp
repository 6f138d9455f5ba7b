// gendyn command line: gendyn MODEL.yaml [-o DIR] [--report[=text|json]] ...
// Exit codes: 0 success, 1 usage error, 2 model error, 3 output error, 4 internal error.

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "gendyn/driver.hpp"
#include "gendyn/emit/write_files.hpp"
#include "gendyn/export/export.hpp"
#include "gendyn/kernels/registry.hpp"
#include "gendyn/model/load.hpp"
#include "gendyn/passes/pipeline.hpp"

namespace {
constexpr int kExitUsage = 1;
constexpr int kExitModel = 2;
constexpr int kExitOutput = 3;
constexpr int kExitInternal = 4;
}  // namespace

// --depfile FILE: one Makefile-syntax rule, "every output: every file the model was read from"
// (the YAML and the URDF it builds on), for build tools (CMake's add_custom_command DEPFILE) to
// regenerate when any of them changes. Written only when the outputs are: it is staged beside
// its target before them and renamed into place after them, so a failing run leaves it as it was.
namespace depfile {
namespace fs = std::filesystem;
using gendyn::emit::GeneratedFile;
using gendyn::emit::WriteError;

// A path as make, Ninja and CMake's DEPFILE grammar read it.
std::string escape(const std::string& path) {
  if (path.find('\n') != std::string::npos) throw WriteError("cannot name '" + path + "' in a depfile: it holds a newline");
  std::string r;
  for (char c : path) {
    if (c == ' ' || c == '#') r += '\\';
    else if (c == '$') r += '$';
    r += c;
  }
  return r;
}

// Writes `files` into `dir` and, unless `path` is empty, the depfile naming them; throws WriteError.
void write_with(const std::string& dir, const std::vector<GeneratedFile>& files, const std::string& path,
                const std::vector<std::string>& sources) {
  fs::path staged;  // the new depfile, beside its target until the outputs are in place
  std::error_code ec;
  if (!path.empty()) {
    // The targets sorted, so the first is <name>.hpp whatever order the emitter has: Ninja
    // checks the first against the first OUTPUT of the custom command.
    std::vector<std::string> targets;
    for (const GeneratedFile& f : files) targets.push_back(escape((fs::path(dir) / f.name).string()));
    std::sort(targets.begin(), targets.end());
    std::string text;
    for (const std::string& t : targets) text += (text.empty() ? "" : " ") + t;
    text += ":";
    for (const std::string& s : sources) text += " " + escape(s);
    text += "\n";
    if (fs::is_directory(path, ec)) throw WriteError("cannot replace '" + path + "': Is a directory");
    std::ifstream in(path, std::ios::binary);
    std::ostringstream old;
    if (in) old << in.rdbuf();
    if (!in || old.str() != text) {  // an unchanged depfile keeps its mtime, as the outputs do
      // write_files stages it: temporary + rename, errors and SIGXFSZ handled as for the outputs.
      const fs::path parent = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
      const std::string name = "." + fs::path(path).filename().string() + ".staged" + std::to_string(::getpid());
      gendyn::emit::write_files(parent.string(), {{name, text}});
      staged = parent / name;
    }
  }
  try {
    gendyn::emit::write_files(dir, files);
  } catch (...) {
    if (!staged.empty()) fs::remove(staged, ec);
    throw;
  }
  if (staged.empty()) return;
  fs::rename(staged, path, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(staged, ec);
    throw WriteError("cannot replace '" + path + "': " + why);
  }
}
}  // namespace depfile

int main(int argc, char** argv) {
  const auto start = std::chrono::steady_clock::now();  // for --time-passes
  CLI::App app{"gendyn: robot description -> specialised C++ kinematics and dynamics kernels"};
  std::string model_path, out_dir = ".", ns, passes = gendyn::passes::kDefaultPipeline, dump_after, report, export_format, tip;
  bool time_passes = false, no_write = false, expand = false, tree = false, no_regroup = false, std_trig = false,
       trig_reduce = false, batch = false;
  std::string name_override, symbolic, kernels = "all", depfile_path, precision = "double";
  bool no_friction = false;
  app.add_option("model", model_path, "model description (YAML)")->required();
  app.add_option("-o,--output", out_dir, "output directory (created if missing)");
  app.add_option("--namespace", ns, "C++ namespace of the kernels (default: the model name), e.g. a::b");
  app.add_option("--passes", passes, "comma-separated pass pipeline")->default_str(gendyn::passes::kDefaultPipeline);
  app.add_option("--dump-after", dump_after, "print each kernel's IR after this pass (every time it runs) or after one stage of the report (fold.4)");
  app.add_flag("--time-passes", time_passes, "print the time spent in each stage of the run and in each pass (stderr)");
  int max_factor_dof = gendyn::GenerateOptions::kDefaultMaxDenseFactorDof;
  int max_regressor_dof = gendyn::GenerateOptions::kDefaultMaxRegressorDof;
  app.add_option("--max-factor-dof", max_factor_dof,
                 "above this many coordinates, no forward dynamics and no derivatives of it (M is factored in the kernel)")
      ->default_str(std::to_string(gendyn::GenerateOptions::kDefaultMaxDenseFactorDof));
  app.add_option("--max-regressor-dof", max_regressor_dof, "above this many coordinates, no regressor")
      ->default_str(std::to_string(gendyn::GenerateOptions::kDefaultMaxRegressorDof));
  long ik_budget = gendyn::sym::IkOptions::kDefaultBudget;
  app.add_option("--ik-budget", ik_budget,
                 "work budget of the closed-form inverse-kinematics search, in terms multiplied out (deterministic); "
                 "past it the search gives up with a note; 0: no search")
      ->check(CLI::NonNegativeNumber)
      ->default_str(std::to_string(gendyn::sym::IkOptions::kDefaultBudget));
  app.add_option("--report", report, "print operation counts per kernel and stage (text or json)")->expected(0, 1)->default_str("text");
  app.add_flag("--no-write", no_write, "check the model and print reports, write nothing");
  app.add_flag("--expand", expand, "emit the fully expanded (raw, unsimplified) form; for comparisons");
  app.add_flag("--trig-reduce", trig_reduce,
               "trig-reduce the expanded form: products and powers of sin/cos of the joint angles become sin/cos of "
               "multiple angles (sin(2 q2 + 2 q3)), as the report's Mathematica simplification did; implies --expand; "
               "for comparisons");
  app.add_flag("--tree", tree,
               "emit each output as one expression tree: no shared temporaries, sin/cos called where they occur "
               "(how a computer-algebra system prints it); for comparisons");
  app.add_option("--symbolic", symbolic, "extra runtime parameters: 'inertial' = every link's mass, first moments and inertia")
      ->check(CLI::IsMember({"inertial"}));
  app.add_flag("--no-friction", no_friction, "drop all friction terms");
  app.add_flag("--std-trig", std_trig,
               "call std::sin/std::cos for the joint angles (default: the inline sin_cos() emitted into the model "
               "header, within 2 ulp and faster)");
  app.add_flag("--batch", batch,
               "also emit NAME_batch.hpp/.cpp: every kernel over n states in one call, batch::KERNEL(n, ...), on SIMD vectors "
               "(structure of arrays; for MPC, sampling, identification, learning); their sines and cosines always come from "
               "the model header's sin_cos() polynomials, --std-trig or not");
  app.add_option("--precision", precision,
                 "the kernels' scalar type: double, or float (every array, parameter and constant a float, sin_cos() in "
                 "float arithmetic, batches of twice the lanes; for FPUs without double and batched use; no Kernels binding, "
                 "as the runtime is double)")
      ->check(CLI::IsMember({"double", "float"}))
      ->default_str("double");
  app.add_flag("--no-regroup", no_regroup,
               "keep every link's own inertial parameters in the dynamics (default: regroup into base parameters, "
               "same results, fewer operations)");
  app.add_option("--tip", tip, "URDF input: the link the chain ends at; its frame is the tool frame (default: the "
                               "unbranched trunk from the root, its tool by the rule in docs/model_format.md)");
  std::string root_link;
  std::vector<std::string> locks;
  // Not --tree: that one prints each output as one expression tree (above).
  bool kinematic_tree = false;
  app.add_flag("--kinematic-tree", kinematic_tree,
               "URDF input: keep every branch of the URDF's tree (legged robots, dual arms, hands) instead of one chain; "
               "every moving joint below the root is a joint (depth-first, file order), every link a frame; --tip names "
               "the tool link, --lock makes single joints rigid");
  std::string base;
  app.add_option("--base", base,
                 "URDF input: how the root link moves (a URDF never says): fixed (default); floating, a free-flying base "
                 "(legged robots, humanoids) whose pose (x, y, z, quaternion qx, qy, qz, qw) and twist lead q and qd; or planar, "
                 "a mobile base whose x, y and yaw are three joints before the URDF's")
      ->check(CLI::IsMember({"fixed", "floating", "planar"}));
  double snap_angles = -1.0;
  app.add_option("--root", root_link, "URDF input: the link the chain starts from (default: the URDF's root link)");
  app.add_option("--lock", locks, "URDF input: JOINT=VALUE, a joint off the chain locked at VALUE (rad or m; default 0); repeatable")
      ->allow_extra_args(false);
  app.add_option("--snap-angles", snap_angles,
                 "angles within TOL rad of a multiple of 90 degrees are exact right angles (default 1e-9; 0 keeps the "
                 "file's values exactly)")
      ->check(CLI::Range(0.0, 0.1));
  app.add_option("--export", export_format,
                 "write the model as MuJoCo MJCF ('mjcf': NAME.xml) or URDF ('urdf': NAME.urdf) into the output "
                 "directory instead of generating kernels");
  std::string kernel_names;
  for (const auto& k : gendyn::kernels::optional_kernels()) kernel_names += (kernel_names.empty() ? "" : ", ") + k;
  app.add_option("--kernels", kernels,
                 "optional kernels to generate besides transforms, dynamics, inverse_dynamics, mass_matrix and gravity: "
                 "'all', 'none' or a comma-separated list of " + kernel_names + " (regressor brings regressor_passivity); "
                 "-NAME leaves one out: all,-inverse_kinematics")
      ->default_str("all");
  app.add_option("--name", name_override, "name the output files and default namespace NAME instead of the model's name");
  app.add_option("--depfile", depfile_path,
                 "also write FILE, a Makefile-syntax rule: the written files depend on every file the model was read "
                 "from (the YAML and the URDF it builds on); for build systems (CMake's DEPFILE)");
  app.set_version_flag("--version", std::string("gendyn ") + gendyn::kVersion);
  app.add_flag_callback(
      "--manifest",
      [] {
        std::cout << gendyn::kernels::cmake_manifest();
        throw CLI::Success();
      },
      "print the list of files gendyn writes for a model (cmake/GendynManifest.cmake, which gendyn_add_model reads) and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : kExitUsage;
  }
  bool want_report = app.count("--report") > 0;
  if (want_report && report.empty()) report = "text";
  if (want_report && report != "text" && report != "json") {
    std::cerr << "gendyn: error: --report takes text or json (got '" << report << "')\n";
    return kExitUsage;
  }
  if (batch && tree) {  // one expression tree per output, on vectors: GCC 12 crashes compiling it
    std::cerr << "gendyn: error: --batch cannot be combined with --tree (the tree form is for measurements; expected one of them)\n";
    return kExitUsage;
  }
  if (!name_override.empty()) {
    if (!gendyn::model::is_usable_identifier(name_override)) {
      std::cerr << "gendyn: error: --name takes a C++ identifier (got '" << name_override << "')\n";
      return kExitUsage;
    }
  }
  // --kernels: items in order; 'all' and 'none' set, NAME adds, -NAME removes (a list starting
  // with -NAME starts from all).
  std::set<std::string> kernel_set;
  {
    std::stringstream ks(kernels);
    bool first = true;
    for (std::string k; std::getline(ks, k, ','); first = false) {
      const bool remove = !k.empty() && k[0] == '-';
      const std::string name = remove ? k.substr(1) : k;
      if (first && remove) kernel_set.insert(gendyn::kernels::optional_kernels().begin(), gendyn::kernels::optional_kernels().end());
      if (name == "all" && !remove) {
        kernel_set.insert(gendyn::kernels::optional_kernels().begin(), gendyn::kernels::optional_kernels().end());
      } else if (name == "none" && !remove) {
        kernel_set.clear();
      } else if (std::find(gendyn::kernels::optional_kernels().begin(), gendyn::kernels::optional_kernels().end(), name) == gendyn::kernels::optional_kernels().end()) {
        std::cerr << "gendyn: error: --kernels: unknown kernel '" << k << "' (expected all, none or a list of " << kernel_names
                  << ", each optionally prefixed by - to leave it out)\n";
        return kExitUsage;
      } else if (remove) {
        kernel_set.erase(name);
      } else {
        kernel_set.insert(name);
      }
    }
  }
  gendyn::exporter::Format format{};
  if (!export_format.empty() && !gendyn::exporter::parse_format(export_format, format)) {
    std::cerr << "gendyn: error: --export: unknown format '" << export_format << "' (expected mjcf or urdf)\n";
    return kExitUsage;
  }
  std::vector<std::string> stage_names;
  try {
    stage_names = gendyn::passes::stage_names(gendyn::passes::parse_pipeline(passes));
    if (!dump_after.empty() && std::find(stage_names.begin(), stage_names.end(), dump_after) == stage_names.end()) {
      const auto dot = dump_after.find('.');
      gendyn::passes::parse_pipeline(dump_after.substr(0, dot));  // an unknown pass: its own message
      std::string known;
      for (const std::string& st : stage_names) known += (known.empty() ? "" : ", ") + st;
      if (dot != std::string::npos)
        throw std::invalid_argument("--dump-after: no stage '" + dump_after + "' in the pipeline (expected one of " + known + ")");
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "gendyn: error: " << e.what() << "\n";
    return kExitUsage;
  }
  try {
    gendyn::model::LoadOptions lo;
    lo.tip = tip;
    lo.root = root_link;
    lo.tree = kinematic_tree;
    lo.base = base;
    lo.name = name_override;
    lo.snap_tolerance = snap_angles;
    for (const std::string& l : locks) {
      const auto eq = l.find('=');
      double v = 0;
      std::size_t used = 0;
      bool ok = eq != std::string::npos && eq > 0;
      if (ok) {
        try {
          v = std::stod(l.substr(eq + 1), &used);
        } catch (const std::exception&) {
          ok = false;
        }
        ok = ok && used == l.size() - eq - 1 && std::isfinite(v);
      }
      if (!ok) {
        std::cerr << "gendyn: error: --lock takes JOINT=VALUE with VALUE a number (got '" << l << "')\n";
        return kExitUsage;
      }
      lo.locks[l.substr(0, eq)] = v;
    }
    gendyn::model::RobotModel m = gendyn::model::load_model(model_path, lo);
    // Only a URDF (alone or under a YAML model) gives joints explicit origins.
    const bool on_urdf = std::any_of(m.joints.begin(), m.joints.end(),
                                     [](const auto& j) { return j.geometry == gendyn::model::JointGeometry::kOrigin; });
    if ((!tip.empty() || !root_link.empty() || !locks.empty() || kinematic_tree || !base.empty()) && !on_urdf) {
      std::cerr << "gendyn: error: --tip, --root, --lock, --kinematic-tree and --base apply to URDF input (or a YAML model on a URDF) only\n";
      return kExitUsage;
    }
    for (const std::string& note : m.notes) std::cerr << "gendyn: note: " << note << "\n";
    if (!export_format.empty()) {
      // Trees, floating and planar bases are exported as such (gendyn/export/export.hpp says how).
      if (m.coupled())  // a mimic joint is a degree of freedom of its own to MuJoCo and KDL
        std::cerr << "gendyn: note: the export writes every joint as an independent joint; mimic couplings are also "
                     "written as MJCF joint equalities and URDF <mimic>, transmissions (coupling plus:) are not in it\n";
      std::string file = m.name + gendyn::exporter::file_extension(format);
      if (!no_write) depfile::write_with(out_dir, {{file, gendyn::exporter::to_format(m, format)}}, depfile_path, m.source_files);
      return 0;
    }
    gendyn::GenerateOptions opt;
    opt.expand = expand;
    opt.trig_reduce = trig_reduce;
    opt.tree = tree;
    opt.std_trig = std_trig;
    opt.batch = batch;
    opt.single = precision == "float";
    opt.symbolic_inertial = symbolic == "inertial";
    opt.friction = !no_friction;
    opt.regroup = !no_regroup;
    opt.passes = passes;
    opt.kernels = kernel_set;
    if (app.count("--kernels") == 0 && m.kernels_given) opt.kernels = {m.kernels.begin(), m.kernels.end()};
    opt.cpp_namespace = ns;
    opt.ik_budget = ik_budget;
    opt.max_dense_factor_dof = max_factor_dof;
    opt.max_regressor_dof = max_regressor_dof;
    opt.raw_stage = want_report;  // the raw stage's full expansion only when its counts are printed
    std::map<std::string, double> times;
    std::vector<std::pair<std::string, double>> stages;  // in the order they first ran
    auto add_stage = [&](const std::string& st, double s) {
      auto it = std::find_if(stages.begin(), stages.end(), [&](const auto& e) { return e.first == st; });
      if (it == stages.end()) stages.push_back({st, s});
      else it->second += s;
    };
    auto since = [](std::chrono::steady_clock::time_point t) {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    };
    if (time_passes) {
      opt.hooks.timing = [&](const std::string& p, double s) { times[p] += s; };
      opt.stage_timing = add_stage;
      add_stage("load", since(start));  // options and the model
    }
    std::map<std::string, std::size_t> stage_of;  // kernel -> passes run so far (mod the pipeline)
    if (!dump_after.empty())
      opt.hooks.after_pass = [&](const std::string& p, const gendyn::ir::Kernel& k) {
        const std::string& stage = stage_names[stage_of[k.name]++ % stage_names.size()];
        if (p == dump_after || stage == dump_after)
          std::cout << "// after " << stage << ": " << k.name << "\n" << gendyn::emit::emit_body(k) << "\n";
      };
    gendyn::GenerateResult r = gendyn::generate(m, opt);
    for (const std::string& note : r.notes) std::cerr << "gendyn: note: " << note << "\n";
    const auto written = std::chrono::steady_clock::now();
    if (!no_write) depfile::write_with(out_dir, r.files, depfile_path, m.source_files);
    if (want_report) std::cout << (report == "json" ? gendyn::report_json(m, r.report, batch, precision == "float")
                                                     : gendyn::report_text(m, r.report, batch, precision == "float"));
    if (time_passes) {
      add_stage(want_report ? "write and report" : "write", since(written));
      // Stages (their own time, passes excluded) and passes add up to the total.
      for (const auto& [st, s] : stages) std::cerr << fmt::format("stage {:<20} {:10.3f} ms\n", st, s * 1e3);
      for (const auto& [p, s] : times) std::cerr << fmt::format("pass {:<21} {:10.3f} ms\n", p, s * 1e3);
      std::cerr << fmt::format("total {:<20} {:10.3f} ms\n", "", since(start) * 1e3);
    }
    return 0;
  } catch (const gendyn::model::ModelError& e) {
    std::cerr << e.what() << "\n";
    return kExitModel;
  } catch (const gendyn::emit::WriteError& e) {
    std::cerr << "gendyn: error: " << e.what() << "\n";
    return kExitOutput;
  } catch (const std::exception& e) {
    std::cerr << "gendyn: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}
