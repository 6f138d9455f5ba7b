// The kernels of a kinematic tree (issue 16), through derive, lower and the default pipeline and
// evaluated on the IR: tests/urdf/tree_solo_arm.urdf loaded with LoadOptions::tree (two legs and
// an arm on one torso, a mimic finger: 10 joints, 9 coordinates). The oracle test
// (tests/oracles/test_urdf_chains.cpp) compares τ, M, G and every pose with KDL's tree solvers and
// MuJoCo; here the kernels the oracles do not see are checked against the core ones and against
// physics: forward dynamics inverts inverse dynamics, every frame's Jacobian is the derivative of
// its pose, J̇q̇ the derivative of J along q̇, the Coriolis matrix gives V with Ṁ − 2C skew, the
// derivative kernels match finite differences, and M is symmetric positive definite with zeros
// exactly between the branches.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <random>
#include <set>

#include "gendyn/driver.hpp"
#include "gendyn/ir/graph.hpp"
#include "gendyn/passes/pipeline.hpp"
#include "gendyn/model/load.hpp"
#include "support/ir_kernels.hpp"

namespace {

using namespace gendyn;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd row_major(const std::vector<double>& v, Eigen::Index rows, Eigen::Index cols, std::size_t offset = 0) {
  MatrixXd r(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j) r(i, j) = v[offset + static_cast<std::size_t>(i * cols + j)];
  return r;
}

}  // namespace

TEST_CASE("tree kernels: forward dynamics, Jacobians, Coriolis and derivatives on a kinematic tree", "[tree][urdf]") {
  model::LoadOptions lo;
  lo.tree = true;
  const model::RobotModel m = model::load_urdf(std::string(GENDYN_TEST_URDF_DIR) + "/tree_solo_arm.urdf", lo);
  REQUIRE(m.is_tree());
  const gendyn_test::IrKernels k(m, {"frame_jacobians", "jacobian_dot", "coriolis", "forward_dynamics", "inverse_dynamics_derivatives"});
  const sym::Derivation& d = k.d;
  const int n = d.dof;
  const auto N = static_cast<Eigen::Index>(n);
  REQUIRE(n == 9);
  CHECK_FALSE(k.aba_generated);  // the mimic finger is coupled: M factored in the kernel only
  // The other kernels, lowered the same way.
  sym::LowerOptions opt;
  opt.kernels = {"jacobian_dot", "coriolis", "inverse_dynamics_derivatives"};
  kernels::KernelSet ks = sym::lower(d, opt);
  const auto pipeline = passes::parse_pipeline(passes::kDefaultPipeline);
  const ir::Kernel jd = passes::run_pipeline(ks["jacobian_dot"], pipeline), C = passes::run_pipeline(ks["coriolis"], pipeline),
                   dtau = passes::run_pipeline(ks["inverse_dynamics_derivatives"], pipeline);
  CHECK(ks.find("inverse_kinematics") == nullptr);

  // Which coordinates move which: the independent joints' ancestry (the mimic finger follows its master).
  const std::vector<int> ind = m.independent_joints();
  auto related = [&](int a, int b) {  // coordinate a's joint is on b's path to the base or b's on a's
    auto on_path = [&](int x, int y) {
      for (int j = y; j >= 0; j = m.parent(static_cast<std::size_t>(j)))
        if (j == x) return true;
      return false;
    };
    const int ja = ind[static_cast<std::size_t>(a)], jb = ind[static_cast<std::size_t>(b)];
    return on_path(ja, jb) || on_path(jb, ja);
  };

  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  auto random = [&] {
    VectorXd v(N);
    for (Eigen::Index i = 0; i < N; ++i) v(i) = u(rng);
    // Prismatic fingers: a stroke of centimetres.
    for (int i = 0; i < n; ++i)
      if (m.joints[static_cast<std::size_t>(ind[static_cast<std::size_t>(i)])].type == model::JointType::kPrismatic) v(i) *= 0.01;
    return v;
  };
  const double h = 1e-6;
  const std::size_t frames = d.transforms.size();
  double worst = 0;
  auto rel = [&](const MatrixXd& got, const MatrixXd& want, double tol) {
    const double e = (got - want).cwiseAbs().maxCoeff() / std::max(1.0, want.cwiseAbs().maxCoeff());
    worst = std::max(worst, e);
    CHECK(e <= tol);
  };
  int zeros = 0;
  for (int s = 0; s < 25; ++s) {
    const VectorXd q = random(), qd = random(), qdd = random();
    const MatrixXd M = k.M_at(q);
    CHECK((M - M.transpose()).cwiseAbs().maxCoeff() == 0.0);
    CHECK(Eigen::SelfAdjointEigenSolver<MatrixXd>(M).eigenvalues().minCoeff() > 0);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        if (!related(a, b)) {
          CHECK(M(a, b) == 0.0);
          zeros += s == 0;
        }
    // Forward dynamics inverts inverse dynamics.
    const VectorXd tau = k.tau_at(q, qd, qdd);
    const auto a = k.eval(k.fd, q, qd, tau);
    rel(Eigen::Map<const VectorXd>(a.data(), N), qdd, 1e-9);
    // Every frame's Jacobian: linear rows the derivative of its origin, angular rows of Ṙ Rᵀ.
    const auto J = k.eval(k.J, q), T0 = k.eval(k.T, q);
    for (std::size_t f = 0; f < frames; ++f) {
      MatrixXd fd(6, N);
      const Matrix3d R = row_major(T0, 4, 4, 16 * f).topLeftCorner<3, 3>();
      for (Eigen::Index j = 0; j < N; ++j) {
        const auto Tp = k.eval(k.T, q + h * VectorXd::Unit(N, j)), Tm = k.eval(k.T, q - h * VectorXd::Unit(N, j));
        const MatrixXd dT = (row_major(Tp, 4, 4, 16 * f) - row_major(Tm, 4, 4, 16 * f)) / (2 * h);
        const Matrix3d W = dT.topLeftCorner<3, 3>() * R.transpose();
        fd.block<3, 1>(0, j) = dT.block<3, 1>(0, 3);
        fd.block<3, 1>(3, j) << W(2, 1), W(0, 2), W(1, 0);
      }
      INFO("frame " << f);
      rel(row_major(J, 6, N, static_cast<std::size_t>(6 * n) * f), fd, 1e-7);
    }
    // J̇ q̇ of the tool: the derivative of J along q̇.
    const auto Jd = k.eval(jd, q, qd);
    const std::size_t tool = static_cast<std::size_t>(m.dof());  // the tool's frame index
    const MatrixXd Jdot = (row_major(k.eval(k.J, q + h * qd), 6, N, static_cast<std::size_t>(6 * n) * tool) -
                           row_major(k.eval(k.J, q - h * qd), 6, N, static_cast<std::size_t>(6 * n) * tool)) / (2 * h);
    rel(row_major(Jd, 6, N), Jdot, 1e-7);
    // Coriolis: C q̇ = V (the bias at q̈ = 0 without gravity), Ṁ − 2C skew.
    const MatrixXd Cm = row_major(k.eval(C, q, qd, qdd), N, N);
    const VectorXd V = k.tau_at(q, qd, VectorXd::Zero(N)) - k.tau_at(q, VectorXd::Zero(N), VectorXd::Zero(N));
    rel(Cm * qd, V, 1e-10);
    const MatrixXd Mdot = (k.M_at(q + h * qd) - k.M_at(q - h * qd)) / (2 * h);
    const MatrixXd S = Mdot - 2 * Cm;
    rel(S + S.transpose(), MatrixXd::Zero(N, N), 1e-7);
    // ∂τ/∂q and ∂τ/∂q̇ against central differences of inverse dynamics.
    const auto dv = k.eval(dtau, q, qd, qdd);
    MatrixXd dq(N, N), dqd(N, N);
    for (Eigen::Index j = 0; j < N; ++j) {
      dq.col(j) = (k.tau_at(q + h * VectorXd::Unit(N, j), qd, qdd) - k.tau_at(q - h * VectorXd::Unit(N, j), qd, qdd)) / (2 * h);
      dqd.col(j) = (k.tau_at(q, qd + h * VectorXd::Unit(N, j), qdd) - k.tau_at(q, qd - h * VectorXd::Unit(N, j), qdd)) / (2 * h);
    }
    rel(row_major(dv, N, N), dq, 1e-6);
    rel(row_major(dv, N, N, static_cast<std::size_t>(n * n)), dqd, 1e-6);
  }
  INFO("worst " << worst);
  // Two legs of three joints and an arm of three coordinates, on one torso: no joint is shared.
  CHECK(zeros == 2 * (3 * 3 + 3 * 3 + 3 * 3));
}

// The articulated-body algorithm on a tree and on a floating base (the formulation the driver
// does not choose when it costs more, but both are in the report): it must invert inverse
// dynamics, built by the other recursion (RNEA), at random states with unit quaternions.
TEST_CASE("the articulated-body algorithm inverts inverse dynamics on trees and floating bases", "[tree][floating][aba]") {
  struct Case {
    std::string name;
    model::RobotModel m;
  };
  auto urdf = [](const std::string& file, const char* base) {
    model::LoadOptions lo;
    lo.tree = true;
    lo.base = base;
    return model::load_urdf(file, lo);
  };
  const std::string models = GENDYN_MODELS_DIR, tests = GENDYN_TEST_URDF_DIR;
  const std::vector<Case> cases = {
      {"solo12 (floating tree)", model::load_model(models + "/solo12.yaml")},
      {"dual_ur3 (fixed tree)", model::load_model(models + "/dual_ur3.yaml")},
      {"mobile_ur3 (planar base)", model::load_model(models + "/mobile_ur3.yaml")},
      {"ur5 chain (floating)", urdf(tests + "/ur5_ros_style.urdf", "floating")},
  };
  const auto pipeline = passes::parse_pipeline(passes::kDefaultPipeline);
  for (const Case& c : cases) {
    DYNAMIC_SECTION(c.name) {
      const sym::Derivation d = sym::derive(c.m);
      sym::LowerOptions lo;
      lo.kernels = {"forward_dynamics"};
      kernels::KernelSet ks = sym::lower(d, lo);
      REQUIRE(!ks["forward_dynamics_aba"].name.empty());
      const ir::Kernel aba = passes::run_pipeline(ks["forward_dynamics_aba"], pipeline);
      const ir::Kernel tau = passes::run_pipeline(ks["inverse_dynamics"], pipeline);
      std::map<std::string, double> params(d.params.begin(), d.params.end());
      std::mt19937_64 rng(0xaba);
      std::uniform_real_distribution<double> u(-1, 1);
      std::normal_distribution<double> normal;
      double worst = 0;
      for (int s = 0; s < 200; ++s) {
        VectorXd q(d.nq), qd(d.dof), qdd(d.dof);
        for (int i = 0; i < d.nq; ++i) q(i) = 1.5 * u(rng);
        if (d.floating) {
          Eigen::Vector4d quat(normal(rng), normal(rng), normal(rng), normal(rng));
          q.segment<4>(3) = quat.normalized();
        }
        for (int i = 0; i < d.dof; ++i) {
          qd(i) = 2 * u(rng);
          qdd(i) = 5 * u(rng);
        }
        auto eval = [&](const ir::Kernel& k, const VectorXd& x) {
          return ir::evaluate(k, [&](const ir::Input& in) {
            const auto i = static_cast<Eigen::Index>(in.index);
            switch (in.kind) {
              case ir::InputKind::kQ: return q(i);
              case ir::InputKind::kQd: return qd(i);
              case ir::InputKind::kQdd:
              case ir::InputKind::kTau: return x(i);
              case ir::InputKind::kParam: return params.at(in.name);
              default: return 0.0;
            }
          });
        };
        const std::vector<double> t = eval(tau, qdd);
        const std::vector<double> a = eval(aba, Eigen::Map<const VectorXd>(t.data(), d.dof));
        const VectorXd got = Eigen::Map<const VectorXd>(a.data(), d.dof);
        worst = std::max(worst, (got - qdd).cwiseAbs().maxCoeff() / std::max(1.0, qdd.cwiseAbs().maxCoeff()));
      }
      INFO(c.name << ": worst qdd " << worst);
      CHECK(worst < 1e-10);
    }
  }
}

TEST_CASE("a joint that moves no inertia: no forward dynamics, a note, everything else", "[tree][urdf]") {
  // The last joint carries a link of zero mass and inertia (as public URDFs write sensors and fingers):
  // M has a zero on its diagonal, so forward dynamics does not exist.
  const std::string urdf = R"(<robot name="massless_tip">
  <link name="base"/>
  <link name="upper"><inertial><mass value="1.5"/><origin xyz="0.2 0 0"/>
    <inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="sensor"><inertial><mass value="0"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
  <joint name="sensor_pan" type="revolute"><parent link="upper"/><child link="sensor"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="2"/></joint>
</robot>)";
  const model::RobotModel m = model::load_urdf_from_string(urdf, "massless_tip.urdf");
  GenerateOptions o;
  o.raw_stage = false;
  const GenerateResult r = generate(m, o);
  std::string notes;
  for (const auto& n : r.notes) notes += n + "\n";
  INFO(notes);
  CHECK(notes.find("joint sensor_pan moves no inertia") != std::string::npos);
  std::set<std::string> kernels;
  for (const auto& k : r.report) kernels.insert(k.kernel);
  CHECK(kernels.count("forward_dynamics") == 0);
  CHECK(kernels.count("forward_dynamics_derivatives") == 0);
  CHECK(kernels.count("inverse_dynamics") == 1);
  CHECK(kernels.count("mass_matrix") == 1);
  CHECK(kernels.count("jacobian") == 1);
}

TEST_CASE("forward dynamics and the regressor are left out, with a note, above their coordinate limits", "[tree]") {
  const model::RobotModel m = model::load_model(std::string(GENDYN_MODELS_DIR) + "/report_rrr.yaml");
  GenerateOptions o;
  o.raw_stage = false;
  o.max_dense_factor_dof = 2;  // report_rrr has 3
  o.max_regressor_dof = 2;
  const GenerateResult r = generate(m, o);
  std::string notes;
  for (const auto& n : r.notes) notes += n + "\n";
  INFO(notes);
  CHECK(notes.find("3 coordinates: no forward_dynamics and forward_dynamics_derivatives") != std::string::npos);
  CHECK(notes.find("3 coordinates: no regressor") != std::string::npos);
  for (const auto& k : r.report) {
    CHECK(k.kernel.rfind("forward_dynamics", 0) != 0);
    CHECK(k.kernel.rfind("regressor", 0) != 0);
  }
  o.max_regressor_dof = 3;
  o.max_dense_factor_dof = 3;
  bool fd = false;
  for (const auto& k : generate(m, o).report) fd = fd || k.kernel == "forward_dynamics";
  CHECK(fd);
}

TEST_CASE("a YAML model on a URDF takes the whole tree with tree: true", "[tree][urdf]") {
  const std::string dir = GENDYN_TEST_URDF_DIR;
  const std::string yaml = "name: solo_arm_yaml\nurdf: tree_solo_arm.urdf\ntree: true\ntip: tool0\n";
  const model::RobotModel m = model::load_model_from_string(yaml, dir + "/solo_arm_on_urdf.yaml");
  CHECK(m.is_tree());
  CHECK(m.dof() == 10);
  CHECK(m.tool.name == "tool0");
  CHECK_FALSE(model::load_model_from_string("name: solo_arm_yaml\nurdf: tree_solo_arm.urdf\ntree: false\ntip: tool0\n",
                                            dir + "/solo_arm_on_urdf.yaml")
                  .is_tree());
  try {
    (void)model::load_model_from_string("name: x\nurdf: tree_solo_arm.urdf\ntree: yes please\n", dir + "/bad.yaml");
    FAIL("accepted tree: yes please");
  } catch (const model::ModelError& e) {
    CHECK(std::string(e.what()).find("bad.yaml:3:7: error: tree: expected true or false (got 'yes please')") != std::string::npos);
  }
}
