// Loader validation: every error class gives file:line:col, a clear message, exit code 2 from the
// CLI, and writes nothing (an existing output file is left byte-for-byte as it was).
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "gendyn/kernels/registry.hpp"
#include "gendyn/model/load.hpp"

namespace fs = std::filesystem;
using gendyn::model::load_model_from_string;
using gendyn::model::ModelError;

namespace {

const char* kGood = R"(name: arm2
convention: dh
gravity: [0, 0, -9.81]
parameters:
  L1: 0.5
  m1: 2 * L1
joints:
  - {name: q1, type: revolute, dh: {a: L1, alpha: 0}}
  - {name: q2, type: revolute, dh: {a: 0.4, alpha: 0}}
links:
  - {mass: m1, com: [-0.25, 0, 0], inertia: {xx: 0.01, yy: 0.05, zz: 0.05}}
  - {mass: 1.5, com: [-0.2, 0, 0], inertia: {xx: 0.01, yy: 0.04, zz: 0.04}}
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  auto p = s.find(from);
  REQUIRE(p != std::string::npos);
  return s.replace(p, from.size(), to);
}

struct Diag {
  int line = 0, col = 0;
  std::string msg;
};

Diag diag_of(const std::string& text) {
  try {
    load_model_from_string(text, "m.yaml");
  } catch (const ModelError& e) {
    return {e.pos().line, e.pos().column, e.message()};
  }
  FAIL("expected a ModelError");
  return {};
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("a valid model loads with evaluated parameters", "[model]") {
  auto m = load_model_from_string(kGood, "m.yaml");
  CHECK(m.name == "arm2");
  CHECK(m.dof() == 2);
  CHECK(m.links[0].mass.value == Approx(1.0));
  CHECK(m.joints[0].dh.a.value == Approx(0.5));
  CHECK(m.hash.size() == 16);
}

TEST_CASE("kernels: selects the optional kernels", "[model]") {
  const auto m = load_model_from_string(std::string(kGood) + "kernels: [jacobian, regressor]\n", "m.yaml");
  CHECK(m.kernels_given);
  CHECK(m.kernels == std::vector<std::string>{"jacobian", "regressor"});
  CHECK(load_model_from_string(std::string(kGood) + "kernels: none\n", "m.yaml").kernels.empty());
  CHECK(load_model_from_string(std::string(kGood) + "kernels: all\n", "m.yaml").kernels == gendyn::kernels::optional_kernels());
  CHECK_FALSE(load_model_from_string(kGood, "m.yaml").kernels_given);
}

TEST_CASE("a missing file is a model error without a position", "[model][diagnostics]") {
  CHECK_THROWS_WITH(gendyn::model::load_model("/nonexistent/arm.yaml"),
                    Catch::StartsWith("/nonexistent/arm.yaml: error: cannot open model file"));
}

TEST_CASE("validation errors name the position and the problem", "[model][diagnostics]") {
  struct Case {
    const char* what;
    std::string text;
    int line, col;
    const char* needle;
  };
  const std::string g = kGood;
  std::vector<Case> cases = {
      {"unknown top-level key", g + "colour: red\n", 13, 1, "unknown key 'colour'"},
      {"a list as a key", g + "[a, b]: red\n", 13, 1, "expected a key name"},
      {"unknown joint key", replace(g, "type: revolute, dh: {a: L1", "type: revolute, axle: 1, dh: {a: L1"), 8, 32, "unknown key 'axle'"},
      {"missing name", replace(g, "name: arm2\n", ""), 1, 1, "missing key 'name'"},
      {"missing mass", replace(g, "{mass: 1.5, ", "{"), 12, 5, "missing key 'mass'"},
      {"wrong table length", replace(g, "  - {mass: 1.5, com: [-0.2, 0, 0], inertia: {xx: 0.01, yy: 0.04, zz: 0.04}}\n", ""), 11, 3, "expected 2 links (one per joint), got 1"},
      {"unknown joint type", replace(g, "q2, type: revolute", "q2, type: helical"), 9, 22, "unknown joint type 'helical'"},
      {"negative mass", replace(g, "mass: 1.5", "mass: -1.5"), 12, 12, "negative mass"},
      {"not positive semi-definite", replace(g, "xx: 0.01, yy: 0.04", "xx: -0.01, yy: 0.04"), 12, 45, "not positive semi-definite"},
      {"triangle inequality", replace(g, "xx: 0.01, yy: 0.04, zz: 0.04", "xx: 0.01, yy: 0.01, zz: 0.04"), 12, 45, "triangle inequality"},
      {"undefined parameter", replace(g, "m1: 2 * L1", "m1: 2 * L7"), 6, 11, "undefined parameter 'L7'"},
      {"circular parameters", replace(g, "L1: 0.5", "L1: m1 / 2"), 5, 7, "circular parameter reference"},
      {"bad unit", replace(g, "a: 0.4,", "a: 0.4furlong,"), 9, 43, "unknown unit 'furlong'"},
      {"theta on a revolute joint", replace(g, "a: 0.4, alpha: 0", "a: 0.4, theta: 1"), 9, 52, "theta is the joint variable"},
      {"YAML syntax", replace(g, "gravity: [0, 0, -9.81]", "gravity: [0, 0, -9.81"), 3, 10, "YAML syntax: '[' is never closed (expected ']')"},
      {"bad name", replace(g, "name: arm2", "name: 2arm"), 1, 7, "not usable as a C++ identifier"},
      {"unknown kernel", g + "kernels: [jacobian, corolis]\n", 13, 21, "unknown kernel 'corolis'"},
      {"kernels not a list", g + "kernels: some\n", 13, 10, "expected all, none or a list"},
  };
  fs::path dir = fs::temp_directory_path() / "gendyn_cli_each_error";
  fs::remove_all(dir);
  fs::create_directories(dir / "out");
  std::ofstream(dir / "out" / "arm2.hpp") << "// precious\n";
  for (const auto& c : cases) {
    INFO(c.what);
    Diag d = diag_of(c.text);
    CHECK_THAT(d.msg, Catch::Contains(c.needle));
    CHECK(d.line == c.line);
    CHECK(d.col == c.col);
    // Through the CLI: exit code 2, the diagnostic on stderr, the output directory untouched.
    std::ofstream(dir / "m.yaml", std::ios::trunc) << c.text;
    std::string cmd = std::string(GENDYN_EXE) + " " + (dir / "m.yaml").string() + " -o " + (dir / "out").string() + " 2> " + (dir / "err.txt").string();
    int rc = std::system(cmd.c_str());
    REQUIRE(WIFEXITED(rc));
    CHECK(WEXITSTATUS(rc) == 2);
    CHECK_THAT(slurp(dir / "err.txt"), Catch::Contains((dir / "m.yaml").string() + ":" + std::to_string(c.line) + ":" + std::to_string(c.col) + ": error: "));
    int files = 0;
    for (auto& e : fs::directory_iterator(dir / "out")) { (void)e; ++files; }
    CHECK(files == 1);
    CHECK(slurp(dir / "out" / "arm2.hpp") == "// precious\n");
  }
  fs::remove_all(dir);
}

TEST_CASE("the CLI reports a bad model with exit code 2 and writes nothing", "[cli][diagnostics]") {
  fs::path dir = fs::temp_directory_path() / "gendyn_cli_bad_model";
  fs::remove_all(dir);
  fs::create_directories(dir / "out");
  // An existing output file must survive untouched.
  std::ofstream(dir / "out" / "arm2.hpp") << "// precious\n";
  std::ofstream(dir / "bad.yaml") << replace(kGood, "mass: 1.5", "mass: -1.5");
  std::string cmd = std::string(GENDYN_EXE) + " " + (dir / "bad.yaml").string() + " -o " + (dir / "out").string() + " 2> " + (dir / "err.txt").string();
  int rc = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(rc));
  CHECK(WEXITSTATUS(rc) == 2);
  std::string err = slurp(dir / "err.txt");
  CHECK_THAT(err, Catch::Contains((dir / "bad.yaml").string() + ":12:12: error: negative mass"));
  int files = 0;
  for (auto& e : fs::directory_iterator(dir / "out")) { (void)e; ++files; }
  CHECK(files == 1);
  CHECK(slurp(dir / "out" / "arm2.hpp") == "// precious\n");

  // The same model, fixed, writes its kernels.
  std::ofstream(dir / "good.yaml") << kGood;
  cmd = std::string(GENDYN_EXE) + " " + (dir / "good.yaml").string() + " -o " + (dir / "out").string();
  rc = std::system(cmd.c_str());
  CHECK(WEXITSTATUS(rc) == 0);
  CHECK(fs::exists(dir / "out" / "arm2_dynamics.cpp"));
  CHECK(slurp(dir / "out" / "arm2.hpp") != "// precious\n");

  // Usage errors are exit code 1; an unwritable output is exit code 3.
  rc = std::system((std::string(GENDYN_EXE) + " --passes=nosuch " + (dir / "good.yaml").string() + " 2>/dev/null").c_str());
  CHECK(WEXITSTATUS(rc) == 1);
  std::ofstream(dir / "file") << "x";
  rc = std::system((std::string(GENDYN_EXE) + " " + (dir / "good.yaml").string() + " -o " + (dir / "file" / "sub").string() + " 2>/dev/null").c_str());
  CHECK(WEXITSTATUS(rc) == 3);
  fs::remove_all(dir);
}
