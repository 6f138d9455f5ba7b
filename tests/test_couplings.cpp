// Coupled joints in the YAML format: `coupling:` (a transmission, the CRS arm's motor 3 driving
// its DH angle th3m - th2m) and `mimic:` (a joint without a coordinate of its own). The CRS arm in
// motor coordinates must give the lab's dynamics directly (seed 003: D, G in motor angles); a
// mimic joint must give the projected dynamics of the uncoupled chain.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "gendyn/ir/graph.hpp"
#include "gendyn/model/load.hpp"
#include "gendyn/passes/pipeline.hpp"
#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/lower.hpp"
#include "support/ir_kernels.hpp"

using namespace gendyn;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string insert_after(std::string s, const std::string& anchor, const std::string& text) {
  const auto p = s.find(anchor);
  REQUIRE(p != std::string::npos);
  s.insert(p + anchor.size(), text);
  return s;
}

using Kernels = gendyn_test::IrKernels;

}  // namespace

TEST_CASE("couplings: the CRS arm in motor coordinates gives the lab's D and G", "[couplings]") {
  std::string text = slurp(std::string(GENDYN_MODELS_DIR) + "/crs_arm.yaml");
  text = insert_after(text, "  - name: q3\n", "    coupling: {q2: -1}   # motor 3 turns the DH angle by th3m - th2m\n");
  const model::RobotModel m = model::load_model_from_string(text, "crs_motor.yaml");
  REQUIRE(m.dof() == 3);
  REQUIRE(m.joints[2].coupling.plus == std::vector<std::pair<int, double>>{{1, -1.0}});
  REQUIRE(m.independent_joints().size() == 3);
  const Kernels k(m);
  CHECK_FALSE(k.aba_generated);  // coupled: M factored in the kernel
  auto p = [&](const char* n) { return m.find_parameter(n)->value; };
  const double g = 9.8;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int s = 0; s < 40; ++s) {
    Eigen::VectorXd th(3), thd(3), x(3);
    for (int i = 0; i < 3; ++i) th(i) = u(rng), thd(i) = 0, x(i) = u(rng);
    const auto M = k.eval(k.M, th, thd, x);
    const double c = -p("p3") * std::sin(th(2) - th(1));
    CHECK(M[4] == Approx(p("p1")).epsilon(1e-12));
    CHECK(M[5] == Approx(c).epsilon(1e-12).margin(1e-14));
    CHECK(M[7] == Approx(c).epsilon(1e-12).margin(1e-14));
    CHECK(M[8] == Approx(p("p2")).epsilon(1e-12));
    const auto G = k.eval(k.G, th, thd, x);
    CHECK(G[1] == Approx(-p("p4") * g * std::sin(th(1))).epsilon(1e-12).margin(1e-14));
    CHECK(G[2] == Approx(-p("p5") * g * std::cos(th(2))).epsilon(1e-12).margin(1e-14));
    // Forward dynamics inverts inverse dynamics in the same coordinates (friction included).
    for (int i = 0; i < 3; ++i) thd(i) = u(rng);
    const auto tau = k.eval(k.tau, th, thd, x);
    const auto qdd = k.eval(k.fd, th, thd, Eigen::Map<const Eigen::VectorXd>(tau.data(), 3));
    for (int i = 0; i < 3; ++i) CHECK(qdd[static_cast<std::size_t>(i)] == Approx(x(i)).epsilon(1e-10).margin(1e-12));
  }
}

TEST_CASE("couplings: a YAML mimic joint is the uncoupled chain projected", "[couplings]") {
  const std::string base = R"(name: pinch
convention: mdh
gravity: [0, -9.81, 0]
joints:
  - {name: a, type: revolute, dh: {a: 0, alpha: 0, d: 0}}
  - {name: b, type: revolute, dh: {a: 0.3, alpha: 0.4, d: 0.05}}
  - {name: c, type: revolute, dh: {a: 0.2, alpha: -0.3, d: 0}}
links:
  - {mass: 1.0, com: [0.1, 0, 0], inertia: {xx: 0.01, yy: 0.02, zz: 0.02, xy: 0, xz: 0, yz: 0}}
  - {mass: 0.7, com: [0.1, 0.01, 0], inertia: {xx: 0.005, yy: 0.01, zz: 0.01, xy: 0.001, xz: 0, yz: 0}}
  - {mass: 0.4, com: [0.05, 0, 0.01], inertia: {xx: 0.002, yy: 0.004, zz: 0.004, xy: 0, xz: 0.0002, yz: 0}}
)";
  std::string coupled = base;
  coupled.replace(coupled.find("{name: c, type: revolute, dh: {a: 0.2, alpha: -0.3, d: 0}}"), 58,
                  "{name: c, type: revolute, dh: {a: 0.2, alpha: -0.3, d: 0}, mimic: {joint: b, multiplier: -1.5, offset: 0.2}}");
  const model::RobotModel mc = model::load_model_from_string(coupled, "c.yaml"), mf = model::load_model_from_string(base, "f.yaml");
  REQUIRE(mc.independent_joints() == std::vector<int>{0, 1});
  const Kernels kc(mc), kf(mf);
  Eigen::MatrixXd Gq = Eigen::MatrixXd::Zero(3, 2);
  Gq(0, 0) = 1;
  Gq(1, 1) = 1;
  Gq(2, 1) = -1.5;
  Eigen::VectorXd off(3);
  off << 0, 0, 0.2;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int s = 0; s < 40; ++s) {
    Eigen::VectorXd q(2), qd(2), qdd(2);
    for (int i = 0; i < 2; ++i) q(i) = u(rng), qd(i) = u(rng), qdd(i) = u(rng);
    const auto tc = kc.eval(kc.tau, q, qd, qdd);
    const auto tf = kf.eval(kf.tau, Gq * q + off, Gq * qd, Gq * qdd);
    const Eigen::VectorXd want = Gq.transpose() * Eigen::Map<const Eigen::VectorXd>(tf.data(), 3);
    for (int i = 0; i < 2; ++i) CHECK(tc[static_cast<std::size_t>(i)] == Approx(want(i)).epsilon(1e-12).margin(1e-13));
  }
}

TEST_CASE("couplings: bad couplings get their YAML position", "[couplings][diagnostics]") {
  const std::string base = R"(name: pinch
joints:
  - {name: a, type: revolute, dh: {a: 0.3, alpha: 0, d: 0}}
  - {name: b, type: revolute, dh: {a: 0.3, alpha: 0, d: 0}}
links:
  - {mass: 1.0, com: [0.1, 0, 0], inertia: {xx: 0.01, yy: 0.02, zz: 0.02, xy: 0, xz: 0, yz: 0}}
  - {mass: 0.7, com: [0.1, 0, 0], inertia: {xx: 0.005, yy: 0.01, zz: 0.01, xy: 0, xz: 0, yz: 0}}
)";
  auto error = [&](const std::string& from, const std::string& to) {
    std::string t = base;
    t.replace(t.find(from), from.size(), to);
    try {
      model::load_model_from_string(t, "bad.yaml");
    } catch (const model::ModelError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(error("dh: {a: 0.3, alpha: 0, d: 0}}\n  - {name: b", "dh: {a: 0.3, alpha: 0, d: 0}, mimic: {joint: z}}\n  - {name: b"),
             Catch::Contains("bad.yaml:3:") && Catch::Contains("unknown joint 'z' in mimic (expected one of a, b)"));
  CHECK_THAT(error("{name: b, type: revolute, dh: {a: 0.3, alpha: 0, d: 0}}", "{name: b, type: revolute, dh: {a: 0.3, alpha: 0, d: 0}, mimic: {joint: b}}"),
             Catch::Contains("cannot mimic itself"));
  CHECK_THAT(error("{name: b, type: revolute, dh: {a: 0.3, alpha: 0, d: 0}}", "{name: b, type: revolute, dh: {a: 0.3, alpha: 0, d: 0}, coupling: [a]}"),
             Catch::Contains("expected coupling as {JOINT: coefficient, ...}"));
}
