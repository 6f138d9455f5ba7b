// Every fuzz seed and every input a fuzzer once broke on (fuzz/corpus/*, fuzz/regressions/*),
// through the same entry points as the libFuzzer targets: each must load or be rejected with a
// ModelError (a parse error for expressions), so the regressions run without clang.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "entry_points.hpp"

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> inputs(const std::string& target) {
  std::vector<fs::path> files;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(GENDYN_SOURCE_DIR) / "fuzz" / kind / target;
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

template <class Run>
void run_all(const std::string& target, Run run) {
  const auto files = inputs(target);
  CHECK(!files.empty());
  for (const auto& f : files) {
    INFO(f.string());
    CHECK_NOTHROW(run(slurp(f)));
  }
}

}  // namespace

TEST_CASE("fuzz regressions: YAML models load or throw ModelError", "[fuzz]") {
  run_all("model_yaml", [](const std::string& text) { gendyn::fuzz::run_model_yaml(text, GENDYN_MODELS_DIR); });
}

TEST_CASE("fuzz regressions: expressions parse, evaluate and render back, or fail to parse", "[fuzz]") {
  run_all("expr", [](const std::string& text) { gendyn::fuzz::run_expr(text); });
}

TEST_CASE("fuzz regressions: URDF files load or throw ModelError", "[fuzz]") {
  run_all("urdf", [](const std::string& text) { gendyn::fuzz::run_urdf(text); });
}
