// Output that does not depend on memory addresses (tracker issue 15). GiNaC orders the terms of
// sums and products by hash values made from the addresses of its type descriptors and from
// symbol serial numbers, and it even stores a sum inside a product with the sign its hash-first
// term gives it. generate() must nevertheless write the same bytes for the same model: in every
// process (tests/check_address_independence.cmake runs the CLI under several address layouts), in
// every build (tests/check_clang_build.cmake: clang against GCC) and, here, twice in one process,
// where every symbol made in between moves the serial numbers, hence the hashes, of the next run.

#include <catch2/catch.hpp>

#include <ginac/ginac.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "gendyn/driver.hpp"
#include "gendyn/model/load.hpp"
#include "gendyn/sym/derive.hpp"

using namespace gendyn;
namespace fs = std::filesystem;

namespace {

// models/*.yaml and models/ur3.urdf (what generated/ and the URDF example ship), then the test
// URDFs of tests/urdf/.
std::vector<std::string> model_paths() {
  std::vector<std::string> shipped, extra;
  for (const auto& e : fs::directory_iterator(GENDYN_MODELS_DIR))
    if (e.path().extension() == ".yaml" || e.path().extension() == ".urdf") shipped.push_back(e.path().string());
  for (const auto& e : fs::directory_iterator(std::string(GENDYN_SOURCE_DIR) + "/tests/urdf"))
    if (e.path().extension() == ".urdf") extra.push_back(e.path().string());
  std::sort(shipped.begin(), shipped.end());
  std::sort(extra.begin(), extra.end());
  shipped.insert(shipped.end(), extra.begin(), extra.end());
  return shipped;
}

// Everything a run writes: the files and the JSON report (generated/NAME/NAME_report.json).
// A test URDF named tree_*.urdf is a kinematic tree: loaded whole.
model::RobotModel load(const std::string& path) {
  model::LoadOptions o;
  o.tree = fs::path(path).filename().string().rfind("tree_", 0) == 0;
  return model::load_model(path, o);
}

std::map<std::string, std::string> outputs(const std::string& path) {
  const model::RobotModel m = load(path);
  const GenerateResult r = generate(m, GenerateOptions{});
  std::map<std::string, std::string> out;
  for (const emit::GeneratedFile& f : r.files) out[f.name] = f.content;
  out["report.json"] = report_json(m, r.report);
  for (const std::string& note : r.notes) out["notes"] += note + "\n";
  // The raw stage's work, to the unit: whether it fits its budget must not depend on addresses either.
  for (const KernelReport& k : r.report) out["raw work"] += k.kernel + " " + std::to_string(k.raw_work) + "\n";
  return out;
}

// GiNaC's printed form of some of a derivation's expressions: it follows GiNaC's term order.
std::string printed(const std::string& path) {
  const sym::Derivation d = sym::derive(load(path));
  std::ostringstream s;
  for (unsigned i = 0; i < d.M.rows(); ++i) s << d.M(i, i) << "\n";
  for (const GiNaC::ex& t : d.tau) s << t << "\n";
  return s.str();
}

}  // namespace

TEST_CASE("generate() twice in one process gives the same bytes: other model order and unrelated GiNaC symbols in between",
          "[determinism]") {
  const std::vector<std::string> paths = model_paths();
  REQUIRE(paths.size() >= 13);  // 9 YAML models, ur3.urdf, 3 test URDFs
  std::map<std::string, std::map<std::string, std::string>> first;
  std::map<std::string, std::string> first_printed;
  for (const std::string& p : paths) {
    first[p] = outputs(p);
    first_printed[p] = printed(p);
  }
  // The second round in reverse order, each model after a different number of unrelated symbols
  // and expressions on them (kept alive, so nothing is reused): every symbol the derivation makes
  // then has another serial number, hence another hash, so GiNaC orders (and signs) terms anew.
  std::vector<GiNaC::ex> junk;
  int perturbed = 0;
  for (std::size_t i = paths.size(); i-- > 0;) {
    const std::string& p = paths[i];
    for (std::size_t k = 0; k < 3 + 5 * i; ++k) {
      GiNaC::symbol a("junk_a" + std::to_string(k)), b("junk_b" + std::to_string(k));
      junk.push_back(GiNaC::pow(a - b, 2) * GiNaC::sin(a) + b);
    }
    INFO(p);
    if (printed(p) != first_printed.at(p)) ++perturbed;
    const auto again = outputs(p);
    const auto& before = first.at(p);
    CHECK(again.size() == before.size());
    for (const auto& [name, text] : before) {
      INFO(name);
      auto it = again.find(name);
      REQUIRE(it != again.end());
      CHECK(it->second == text);  // byte for byte
    }
  }
  // The perturbation reached GiNaC: the same derivations print in another term order.
  CHECK(perturbed > 0);
}
