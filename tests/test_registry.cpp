// The kernel registry (kernels/registry.hpp) is the one list of kernels: what the lowering builds,
// what the emitter declares and defines, the files written and the manifest gendyn_add_model()
// reads, and the names --kernels and the YAML's `kernels:` accept all follow from it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "gendyn/driver.hpp"
#include "gendyn/kernels/registry.hpp"
#include "gendyn/model/load.hpp"
#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/lower.hpp"

using namespace gendyn;
using kernels::KernelSpec;

namespace {

std::string signature_of(const KernelSpec& s) {
  std::string r = std::string("void ") + s.name + "(";
  for (std::size_t i = 0; i < s.args.size(); ++i)
    r += std::string(i ? ", " : "") + (s.args[i].output ? "double* " : "const double* ") + s.args[i].name;
  return r;
}

// Text with the line breaks that wrapping puts after commas taken out.
std::string unwrapped(const std::string& text) { return std::regex_replace(text, std::regex(",\\s*\n\\s*"), ", "); }

std::string file_text(const GenerateResult& r, const std::string& name) {
  for (const auto& f : r.files)
    if (f.name == name) return unwrapped(f.content);
  return "";
}

}  // namespace

TEST_CASE("registry: entries are well formed", "[registry]") {
  std::set<std::string> names;
  int core = 0;
  for (const KernelSpec& s : kernels::kernel_registry()) {
    INFO(s.name);
    CHECK(names.insert(s.name).second);
    CHECK(std::find(kernels::families().begin(), kernels::families().end(), s.family) != kernels::families().end());
    CHECK(std::string(s.doc).rfind("// ", 0) == 0);
    std::istringstream doc(s.doc);
    for (std::string line; std::getline(doc, line);) CHECK(line.size() <= 120);
    CHECK(std::any_of(s.args.begin(), s.args.end(), [](const kernels::Arg& a) { return a.output; }));
    core += s.core;
    if (s.core) CHECK(s.lower != nullptr);
    if (s.alternative_of) CHECK(kernels::spec(s.alternative_of).name != s.name);
    if (s.selected_with) CHECK(kernels::find_spec(s.selected_with) != nullptr);
  }
  CHECK(core == 5);
  CHECK_THROWS_AS(kernels::spec("no_such_kernel"), std::logic_error);
  for (const std::string& n : kernels::optional_kernels()) {
    const KernelSpec& s = kernels::spec(n);
    CHECK_FALSE(s.core);
    CHECK(s.alternative_of == nullptr);
  }
}

TEST_CASE("registry: lower() builds every entry that has a lowering, and only those", "[registry]") {
  const auto m = model::load_model(std::string(GENDYN_MODELS_DIR) + "/report_rrr.yaml");
  const sym::Derivation d = sym::derive(m);
  kernels::KernelSet ks = sym::lower(d);
  for (const KernelSpec& s : kernels::kernel_registry()) {
    INFO(s.name);
    CHECK((ks.find(s.name) != nullptr) == (s.lower != nullptr));
    if (s.lower) CHECK_FALSE(ks[s.name].outputs.empty());
  }
  // Left out by --kernels: an optional kernel and what is chosen with it.
  sym::LowerOptions lo;
  lo.kernels.erase("forward_dynamics");
  ks = sym::lower(d, lo);
  CHECK(ks.find("forward_dynamics") == nullptr);
  CHECK(ks.find("forward_dynamics_aba") == nullptr);
  CHECK(ks.find("mass_matrix") != nullptr);
}

TEST_CASE("registry: the emitter declares each generated kernel with its entry's signature and doc, in its family's header",
          "[registry]") {
  const auto m = model::load_model(std::string(GENDYN_MODELS_DIR) + "/ur3.yaml");
  GenerateOptions o;
  o.raw_stage = false;
  const GenerateResult r = generate(m, o);
  std::vector<std::string> written;
  for (const auto& f : r.files) written.push_back(f.name);
  std::sort(written.begin(), written.end());
  CHECK(written == kernels::generated_files(m.name));
  const std::string umbrella = file_text(r, m.name + ".hpp");
  int emitted = 0;
  for (const KernelSpec& s : kernels::kernel_registry()) {
    INFO(s.name);
    const std::string header = file_text(r, m.name + "_" + s.family + ".hpp");
    const std::string source = file_text(r, m.name + "_" + s.family + ".cpp");
    REQUIRE_FALSE(header.empty());
    if (s.alternative_of) {  // another formulation, emitted under the other's name
      CHECK(header.find(std::string("void ") + s.name + "(") == std::string::npos);
      continue;
    }
    ++emitted;
    CHECK(header.find(unwrapped(std::string(s.doc) + "\n" + signature_of(s))) != std::string::npos);
    CHECK(source.find(signature_of(s)) != std::string::npos);
    CHECK(umbrella.find(std::string("static void ") + s.name + "(") != std::string::npos);  // Kernels::
    // No other family's files hold it.
    for (const std::string& f : kernels::families())
      if (f != s.family) CHECK(file_text(r, m.name + "_" + f + ".hpp").find(signature_of(s)) == std::string::npos);
  }
  CHECK(emitted == static_cast<int>(kernels::kernel_registry().size()) - 1);
  for (const std::string& f : kernels::families()) CHECK(umbrella.find("#include \"" + m.name + "_" + f + ".hpp\"") != std::string::npos);
}

TEST_CASE("registry: the manifest gendyn_add_model() reads lists the files for any name", "[registry]") {
  const std::string manifest = kernels::cmake_manifest();
  for (const std::string& f : kernels::generated_files("@NAME@")) CHECK(manifest.find("\n    " + f) != std::string::npos);
  std::ifstream kept(std::string(GENDYN_SOURCE_DIR) + "/cmake/GendynManifest.cmake");
  std::stringstream text;
  text << kept.rdbuf();
  CHECK(text.str() == manifest);
  CHECK(kernels::generated_files("arm").front() == "arm.hpp");  // Ninja's first OUTPUT
}

TEST_CASE("registry: the YAML's kernels: takes exactly the optional kernels", "[registry]") {
  const std::string base = "name: k\nconvention: dh\ngravity: [0, 0, -9.81]\n"
                           "joints:\n  - {name: q1, type: revolute, dh: {a: 0.5, alpha: 0}}\n"
                           "links:\n  - {mass: 1, com: [-0.25, 0, 0], inertia: {xx: 0.01, yy: 0.05, zz: 0.05}}\n";
  for (const std::string& n : kernels::optional_kernels()) {
    INFO(n);
    CHECK(model::load_model_from_string(base + "kernels: [" + n + "]\n", "k.yaml").kernels == std::vector<std::string>{n});
  }
  for (const char* n : {"transforms", "forward_dynamics_aba", "regressor_passivity"})
    CHECK_THROWS(model::load_model_from_string(base + "kernels: [" + n + "]\n", "k.yaml"));
}

TEST_CASE("registry: the emitter depends on ir/, model/ and kernels/ only, without GiNaC", "[registry]") {
  // Every gendyn header the emitter's sources include, followed transitively.
  const std::string root = GENDYN_SOURCE_DIR;
  std::vector<std::string> todo{root + "/gendyn/src/emit/cpp_emitter.cpp", root + "/gendyn/src/emit/wrap.cpp",
                                root + "/gendyn/src/emit/write_files.cpp"};
  std::set<std::string> seen;
  const std::regex include(R"re(^\s*#\s*include\s*[<"]([^>"]+)[>"])re");
  while (!todo.empty()) {
    const std::string file = todo.back();
    todo.pop_back();
    if (!seen.insert(file).second) continue;
    std::ifstream in(file);
    REQUIRE(in.good());
    for (std::string line; std::getline(in, line);) {
      std::smatch m;
      if (!std::regex_search(line, m, include)) continue;
      const std::string target = m[1];
      INFO(file << " includes " << target);
      CHECK(target.rfind("ginac", 0) != 0);
      if (target.rfind("gendyn/", 0) != 0) continue;
      const std::string dir = target.substr(7, target.find('/', 7) - 7);
      CHECK((dir == "emit" || dir == "ir" || dir == "model" || dir == "kernels"));
      todo.push_back(root + "/gendyn/include/" + target);
    }
  }
  CHECK(seen.size() > 5);
}
