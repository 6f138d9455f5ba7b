// The kernels of kinematic trees and moving bases (issue 16) against the independent numeric tree
// reference (tests/reference/numeric_tree.*: Featherstone's spatial algorithms in plain Eigen,
// nothing of gendyn's sym/ or ir/): τ, M, V, G, F, the bias, forward dynamics, every frame's pose
// and Jacobians, J̇q̇, the centre of mass and its Jacobian, A_G q̇ and Ȧ_G q̇, at random states
// (random unit quaternions on a floating base), to 1e-12 relative. The shipped models go through
// their compiled kernels (the kernel table); tests/urdf/tree_solo_arm.urdf (a fixed tree with a
// mimic finger, floating, on a planar base, and with motors and friction added) through the IR
// evaluator. The reference itself is checked against physics that uses none of its recursions
// but the ones named: energies, finite differences of its poses, the old chain reference.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "gendyn/model/load.hpp"
#include "reference/numeric_rnea.hpp"
#include "reference/numeric_tree.hpp"
#include "support/ir_kernels.hpp"
#include "support/kernel_table.hpp"

namespace {

namespace ref = gendyn_test::ref;
using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using ref::Vector6d;

constexpr int kStates = 200;
constexpr double kTol = 1e-12;  // max|a-b| / max(1, max|b|)

// The worst error per quantity, in first-seen order, each checked against its tolerance.
class ErrorLog {
 public:
  explicit ErrorLog(std::string what) : what_(std::move(what)) {}
  void add(const std::string& name, double err, double tol = kTol) {
    auto it = std::find_if(rows_.begin(), rows_.end(), [&](const Row& r) { return r.name == name; });
    if (it == rows_.end()) {
      rows_.push_back({name, 0.0, tol, 0});
      it = rows_.end() - 1;
    }
    if (!(err <= it->worst)) it->worst = std::isnan(err) ? std::numeric_limits<double>::infinity() : std::max(it->worst, err);
    ++it->count;
  }
  void add(const std::string& name, const MatrixXd& got, const MatrixXd& want, double tol = kTol) {
    add(name, ref::rel_error(got, want), tol);
  }
  // Prints the table and checks every quantity.
  void finish() const {
    std::ostringstream os;
    os << "tree reference, " << what_ << ":";
    for (const Row& r : rows_) os << "  " << r.name << " " << std::setprecision(2) << r.worst;
    std::cout << os.str() << "\n";
    for (const Row& r : rows_) {
      INFO(what_ << ": " << r.name << " worst " << r.worst << " over " << r.count << " (tolerance " << r.tol << ")");
      CHECK(r.worst <= r.tol);
    }
  }

 private:
  struct Row {
    std::string name;
    double worst, tol;
    int count;
  };
  std::string what_;
  std::vector<Row> rows_;
};

MatrixXd row_major(const double* data, Eigen::Index rows, Eigen::Index cols) {
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(data, rows, cols);
}
MatrixXd row_major(const std::vector<double>& v, Eigen::Index rows, Eigen::Index cols, std::size_t offset = 0) {
  return row_major(v.data() + offset, rows, cols);
}
VectorXd vec(const std::vector<double>& v, std::size_t offset, Eigen::Index n) { return Eigen::Map<const VectorXd>(v.data() + offset, n); }

// A frame Jacobian in the frame's own axes (pose T).
MatrixXd local(const MatrixXd& J, const Matrix4d& T) {
  MatrixXd r(J.rows(), J.cols());
  const Matrix3d Rt = T.topLeftCorner<3, 3>().transpose();
  r.topRows<3>() = Rt * J.topRows<3>();
  r.bottomRows<3>() = Rt * J.bottomRows<3>();
  return r;
}

// J̇ of frame f by central differences of the reference's Jacobian along the motion at qd.
MatrixXd jacobian_rate(const ref::RefTree& tree, const VectorXd& q, const VectorXd& qd, int f, double h = 1e-6) {
  const auto fu = static_cast<std::size_t>(f);
  return (ref::frame_jacobians(tree, ref::integrate(tree, q, qd, h))[fu] - ref::frame_jacobians(tree, ref::integrate(tree, q, qd, -h))[fu]) /
         (2 * h);
}

// The kernels both sources have (compiled through the kernel table, or evaluated on the IR), as
// Eigen values; an empty function: the model has no such kernel.
struct Kernels {
  std::function<VectorXd(const VectorXd&, const VectorXd&, const VectorXd&)> tau;
  std::function<MatrixXd(const VectorXd&)> M;
  std::function<VectorXd(const VectorXd&)> G;
  std::function<VectorXd(const VectorXd&, const VectorXd&)> bias;  // from dynamics(): V + G + F
  std::function<VectorXd(const VectorXd&, const VectorXd&)> h;     // the bias kernel, when generated
  std::function<VectorXd(const VectorXd&, const VectorXd&, const VectorXd&)> fd;
  std::function<std::vector<double>(const VectorXd&)> T, J;
  std::function<std::vector<double>(const VectorXd&)> com;                      // c (3), J (3 x nv)
  std::function<std::vector<double>(const VectorXd&, const VectorXd&)> centroidal;  // A (6 x nv), Adqd (6)
};

// τ, M, G, the bias, forward dynamics, every pose and frame Jacobian, the centre of mass and its
// Jacobian, A_G q̇ and Ȧ_G q̇ at one state.
void compare(const ref::RefTree& tree, const Kernels& k, const VectorXd& q, const VectorXd& qd, const VectorXd& qdd,
             ErrorLog& log) {
  const auto nv = static_cast<Eigen::Index>(tree.nv);
  log.add("tau", k.tau(q, qd, qdd), ref::inverse_dynamics(tree, q, qd, qdd));
  const MatrixXd M = ref::mass_matrix(tree, q);
  log.add("M", k.M(q), M);
  log.add("G", k.G(q), ref::gravity(tree, q));
  log.add("bias", k.bias(q, qd), ref::bias(tree, q, qd));
  if (k.h) log.add("bias kernel", k.h(q, qd), ref::bias(tree, q, qd));
  if (k.fd) {
    // Applied forces that give qdd, then others: the kernel's solve against the reference's.
    const VectorXd tau = ref::inverse_dynamics(tree, q, qd, qdd);
    log.add("forward_dynamics(tau(qdd))", k.fd(q, qd, tau), qdd);
    const VectorXd other = tau + M * VectorXd::LinSpaced(nv, -1.0, 1.0);
    log.add("forward_dynamics", k.fd(q, qd, other), ref::forward_dynamics(tree, q, qd, other));
  }
  const std::vector<Matrix4d> poses = ref::transforms(tree, q);
  const std::vector<double> T = k.T(q);
  REQUIRE(T.size() == 16 * poses.size());
  for (std::size_t f = 0; f < poses.size(); ++f) log.add("poses", row_major(T, 4, 4, 16 * f), poses[f]);
  if (k.J) {
    const std::vector<MatrixXd> Jr = ref::frame_jacobians(tree, q);
    const std::vector<double> J = k.J(q);
    REQUIRE(J.size() == static_cast<std::size_t>(6 * nv) * Jr.size());
    for (std::size_t f = 0; f < Jr.size(); ++f) log.add("frame Jacobians", row_major(J, 6, nv, static_cast<std::size_t>(6 * nv) * f), Jr[f]);
  }
  if (k.com) {
    const ref::CenterOfMass c = ref::center_of_mass(tree, q);
    const std::vector<double> v = k.com(q);
    log.add("centre of mass", vec(v, 0, 3), c.c);
    log.add("COM Jacobian", row_major(v, 3, nv, 3), c.J);
  }
  if (k.centroidal) {
    const ref::CentroidalMomentum h = ref::centroidal_momentum(tree, q, qd);
    const std::vector<double> v = k.centroidal(q, qd);
    const MatrixXd A = row_major(v, 6, nv);
    log.add("A_G qd", A * qd, h.A * qd);
    log.add("A_G", A, h.A);
    log.add("Adot_G qd", vec(v, static_cast<std::size_t>(6 * nv), 6), h.Adqd);
  }
}

Kernels compiled(const gendyn_test::KernelTable& t) {
  Kernels k;
  const auto nv = static_cast<Eigen::Index>(t.dof);
  const auto n = static_cast<std::size_t>(t.dof);
  k.tau = [&t, nv](const VectorXd& q, const VectorXd& qd, const VectorXd& qdd) {
    VectorXd tau(nv);
    t.inverse_dynamics(q.data(), qd.data(), qdd.data(), tau.data());
    return tau;
  };
  k.M = [&t, n, nv](const VectorXd& q) {
    std::vector<double> M(n * n);
    t.mass_matrix(q.data(), M.data());
    return row_major(M, nv, nv);
  };
  k.G = [&t, nv](const VectorXd& q) {
    VectorXd G(nv);
    t.gravity(q.data(), G.data());
    return G;
  };
  // dynamics() in parts with no base acceleration and no tool wrench: V + G + F (friction).
  k.bias = [&t, n, nv](const VectorXd& q, const VectorXd& qd) {
    const double zero[3] = {0, 0, 0};
    std::vector<double> M(n * n);
    VectorXd V(nv), G(nv), F(nv);
    t.dynamics(q.data(), qd.data(), zero, zero, zero, M.data(), V.data(), G.data(), F.data());
    return VectorXd(V + G + F);
  };
  if (t.has("bias"))
    k.h = [&t, nv](const VectorXd& q, const VectorXd& qd) {
      VectorXd h(nv);
      t["bias"](q.data(), qd.data(), h.data());
      return h;
    };
  if (t.has("forward_dynamics"))
    k.fd = [&t, nv](const VectorXd& q, const VectorXd& qd, const VectorXd& tau) {
      VectorXd qdd(nv);
      t["forward_dynamics"](q.data(), qd.data(), tau.data(), qdd.data());
      return qdd;
    };
  k.T = [&t](const VectorXd& q) {
    std::vector<double> T(16 * 64, std::nan(""));  // more than any shipped model's frames; the size is checked below
    t.transforms(q.data(), T.data());
    std::size_t frames = 0;
    while (frames < 64 && !std::isnan(T[16 * frames])) ++frames;
    T.resize(16 * frames);
    return T;
  };
  if (t.has("frame_jacobians"))
    k.J = [&t, n](const VectorXd& q) {
      std::vector<double> J(6 * n * 64, std::nan(""));
      t["frame_jacobians"](q.data(), J.data());
      std::size_t frames = 0;
      while (frames < 64 && !std::isnan(J[6 * n * frames])) ++frames;
      J.resize(6 * n * frames);
      return J;
    };
  if (t.has("center_of_mass"))
    k.com = [&t, n](const VectorXd& q) {
      std::vector<double> v(3 + 3 * n);
      t["center_of_mass"](q.data(), v.data(), v.data() + 3);
      return v;
    };
  if (t.has("centroidal_momentum"))
    k.centroidal = [&t, n](const VectorXd& q, const VectorXd& qd) {
      std::vector<double> v(6 * n + 6);
      t["centroidal_momentum"](q.data(), qd.data(), v.data(), v.data() + 6 * n);
      return v;
    };
  return k;
}

Kernels on_ir(const gendyn_test::IrKernels& ir) {
  Kernels k;
  const auto nv = static_cast<Eigen::Index>(ir.d.dof);
  k.tau = [&ir](const VectorXd& q, const VectorXd& qd, const VectorXd& qdd) { return ir.tau_at(q, qd, qdd); };
  k.M = [&ir](const VectorXd& q) { return ir.M_at(q); };
  k.G = [&ir, nv](const VectorXd& q) { return vec(ir.eval(ir.G, q), 0, nv); };
  k.bias = [&ir, nv](const VectorXd& q, const VectorXd& qd) { return ir.tau_at(q, qd, VectorXd::Zero(nv)); };
  if (!ir.fd.name.empty())
    k.fd = [&ir, nv](const VectorXd& q, const VectorXd& qd, const VectorXd& tau) { return vec(ir.eval(ir.fd, q, qd, tau), 0, nv); };
  k.T = [&ir](const VectorXd& q) { return ir.eval(ir.T, q); };
  if (!ir.J.name.empty()) k.J = [&ir](const VectorXd& q) { return ir.eval(ir.J, q); };
  if (!ir.com.name.empty()) k.com = [&ir](const VectorXd& q) { return ir.eval(ir.com, q); };
  if (!ir.centroidal.name.empty())
    k.centroidal = [&ir](const VectorXd& q, const VectorXd& qd) { return ir.eval(ir.centroidal, q, qd); };
  return k;
}

// tests/urdf/tree_solo_arm.urdf as a tree: fixed, floating, on a planar base, or floating with a
// motor on every joint (the mimic finger's too, its multiplier made 0.8: a² N² J_m) and friction
// on some (the mimic finger's: not modelled, so ignored by both sides).
enum class Variant { kFixed, kFloating, kPlanar, kMotorsFriction };

gendyn::model::RobotModel solo_arm(Variant v) {
  using namespace gendyn::model;
  LoadOptions lo;
  lo.tree = true;
  lo.base = v == Variant::kFixed ? "fixed" : v == Variant::kPlanar ? "planar" : "floating";
  RobotModel m = load_urdf(std::string(GENDYN_TEST_URDF_DIR) + "/tree_solo_arm.urdf", lo);
  if (v != Variant::kMotorsFriction) return m;
  auto q = [](double x) {
    Quantity r;
    r.expr = make_number(x);
    r.value = x;
    return r;
  };
  for (std::size_t i = 0; i < m.joints.size(); ++i) {
    Joint& j = m.joints[i];
    const double k = static_cast<double>(i + 1);
    j.motor.present = true;
    j.motor.gear_ratio = q(5.0 + k);
    j.motor.rotor_inertia = q(1e-5 * k);
    for (Quantity* x : {&j.motor.torque_constant, &j.motor.back_emf, &j.motor.resistance, &j.motor.inductance}) *x = q(0);
    if (j.coupling.master >= 0) {  // a multiplier other than 1: the rotor reaches M as a² N² J_m
      j.coupling.multiplier = 0.8;
      j.coupling.offset = 0.003;
    }
    if (i % 3 == 0 || j.coupling.master >= 0) {
      Friction& f = j.friction;
      f.present = true;
      f.has_band = i % 2 == 0;
      f.viscous_pos = q(0.1 * k);
      f.viscous_neg = q(0.12 * k);
      f.coulomb_pos = q(0.05 * k);
      f.coulomb_neg = q(-0.04 * k);
      f.band_velocity = q(f.has_band ? 0.3 : 0.0);
      f.band_slope = q(f.has_band ? 0.7 * k : 0.0);
    }
  }
  return m;
}

const char* variant_name(Variant v) {
  switch (v) {
    case Variant::kFixed: return "tree_solo_arm fixed";
    case Variant::kFloating: return "tree_solo_arm floating";
    case Variant::kPlanar: return "tree_solo_arm planar";
    case Variant::kMotorsFriction: return "tree_solo_arm floating, motors and friction";
  }
  return "";
}

}  // namespace

TEST_CASE("tree reference: the shipped models' kernels agree with the numeric tree reference", "[reference][tree_reference]") {
  int trees = 0, floating = 0, planar = 0;
  for (const gendyn_test::KernelTable& t : gendyn_test::every_model()) {
    const gendyn::model::RobotModel model = gendyn::model::load_model(t.yaml_path);
    const bool is_planar = model.dof() >= 3 && model.joints[0].name == "base_x" && model.joints[1].name == "base_y" &&
                           model.joints[2].name == "base_yaw";
    // Serial chains on a fixed base have numeric_rnea (test_kernels_vs_reference.cpp); they run
    // here too, as more cases (couplings, friction, motors) of the same reference.
    trees += model.is_tree();
    floating += model.floating();
    planar += is_planar;
    DYNAMIC_SECTION(t.name) {
      const ref::RefTree tree(model);
      REQUIRE(tree.nv == t.dof);
      REQUIRE(tree.nq == t.nq);
      REQUIRE(tree.floating == t.floating);
      const Kernels k = compiled(t);
      ErrorLog log(t.name + (model.is_tree() ? " (tree)" : "") + (model.floating() ? " (floating)" : "") + (is_planar ? " (planar)" : ""));
      ref::TreeSampler s(tree, 0x74726565ULL);  // "tree"
      const auto nv = static_cast<Eigen::Index>(tree.nv);
      const auto n = static_cast<std::size_t>(tree.nv);
      const int tool = tree.tool_frame;
      for (int state = 0; state < kStates; ++state) {
        const VectorXd q = s.q(), qd = s.qd(), qdd = s.qdd();
        compare(tree, k, q, qd, qdd, log);
        // dynamics() in its parts, with a base acceleration (fixed bases) and a tool wrench.
        const Vector3d ba(s.uniform(-3, 3), s.uniform(-3, 3), s.uniform(-3, 3)), fe(s.uniform(-20, 20), s.uniform(-20, 20), s.uniform(-20, 20)),
            me(s.uniform(-5, 5), s.uniform(-5, 5), s.uniform(-5, 5));
        std::vector<double> M(n * n);
        VectorXd V(nv), G(nv), F(nv);
        t.dynamics(q.data(), qd.data(), ba.data(), fe.data(), me.data(), M.data(), V.data(), G.data(), F.data());
        log.add("dynamics: M", row_major(M, nv, nv), ref::mass_matrix(tree, q));
        log.add("dynamics: V", V, ref::coriolis(tree, q, qd));
        log.add("dynamics: G", G, ref::gravity(tree, q));
        log.add("dynamics: F", F, ref::force_term(tree, q, qd, ba, fe, me));
        // The tool's Jacobians and J̇ q̇.
        const std::vector<MatrixXd> Jr = ref::frame_jacobians(tree, q);
        const std::vector<Matrix4d> poses = ref::transforms(tree, q);
        const auto ut = static_cast<std::size_t>(tool);
        std::vector<double> J(6 * n);
        if (t.has("jacobian")) {
          t["jacobian"](q.data(), J.data());
          log.add("jacobian", row_major(J, 6, nv), Jr[ut]);
        }
        if (t.has("jacobian_tool")) {
          t["jacobian_tool"](q.data(), J.data());
          log.add("jacobian_tool", row_major(J, 6, nv), local(Jr[ut], poses[ut]));
        }
        if (t.has("frame_jacobians_local")) {
          std::vector<double> Jl(6 * n * 64);  // more than any shipped model's frames
          REQUIRE(Jr.size() <= 64);
          t["frame_jacobians_local"](q.data(), Jl.data());
          for (std::size_t f = 0; f < Jr.size(); ++f)
            log.add("frame_jacobians_local", row_major(Jl, 6, nv, 6 * n * f), local(Jr[f], poses[f]));
        }
        if (t.has("jacobian_dot")) {
          std::vector<double> Jd(6 * n), Jdqd(6);
          t["jacobian_dot"](q.data(), qd.data(), Jd.data(), Jdqd.data());
          log.add("jacobian_dot: Jdqd", vec(Jdqd, 0, 6), ref::frame_bias_acceleration(tree, q, qd, tool));
          // Jd against the reference's Jacobian differentiated numerically along the motion.
          if (state < 20) log.add("jacobian_dot: Jd (vs central differences)", row_major(Jd, 6, nv), jacobian_rate(tree, q, qd, tool), 1e-7);
        }
        // Every frame's J̇ q̇ (contact accelerations): the reference's bias acceleration of each frame.
        if (t.has("frame_jacobians_dot")) {
          std::vector<double> Jdqd(6 * 64, std::numeric_limits<double>::quiet_NaN());  // more than any shipped model's frames
          REQUIRE(Jr.size() <= 64);
          t["frame_jacobians_dot"](q.data(), qd.data(), Jdqd.data());
          for (std::size_t f = 0; f < Jr.size(); ++f)
            log.add("frame_jacobians_dot", vec(Jdqd, 6 * f, 6), ref::frame_bias_acceleration(tree, q, qd, static_cast<int>(f)));
          CHECK(std::isnan(Jdqd[6 * Jr.size()]));  // nothing written past the frames
        }
      }
      log.finish();
    }
  }
  // The shipped set has what issue 16 asks to check: a tree, a floating base and a planar one.
  CHECK(trees >= 2);
  CHECK(floating >= 1);
  CHECK(planar >= 1);
}

TEST_CASE("tree reference: tree_solo_arm's IR kernels (mimic finger; fixed, floating, planar, motors and friction)",
          "[reference][tree_reference]") {
  for (const Variant v : {Variant::kFixed, Variant::kFloating, Variant::kPlanar, Variant::kMotorsFriction}) {
    DYNAMIC_SECTION(variant_name(v)) {
      const gendyn::model::RobotModel m = solo_arm(v);
      REQUIRE(m.is_tree());
      REQUIRE(m.coupled());  // the mimic finger
      const gendyn_test::IrKernels ir(m, {"frame_jacobians", "forward_dynamics", "center_of_mass", "centroidal_momentum"});
      const ref::RefTree tree(m);
      REQUIRE(tree.nv == ir.d.dof);
      REQUIRE(tree.nq == ir.d.nq);
      REQUIRE(!ir.fd.name.empty());
      REQUIRE(!ir.centroidal.name.empty());
      const Kernels k = on_ir(ir);
      ErrorLog log(variant_name(v));
      ref::TreeSampler s(tree, 0x736f6c6fULL);  // "solo"
      // The added motors and friction change M and the bias, on both sides.
      const ref::RefTree plain(solo_arm(Variant::kFloating));
      double rotor_share = 0, friction_share = 0;
      for (int state = 0; state < kStates; ++state) {
        const VectorXd q = s.q(), qd = s.qd(), qdd = s.qdd();
        compare(tree, k, q, qd, qdd, log);
        if (v == Variant::kMotorsFriction) {
          rotor_share = std::max(rotor_share, (k.M(q) - ref::mass_matrix(plain, q)).cwiseAbs().maxCoeff());
          friction_share = std::max(friction_share, (k.bias(q, qd) - ref::bias(plain, q, qd)).cwiseAbs().maxCoeff());
        }
      }
      if (v == Variant::kMotorsFriction) {
        INFO("largest rotor term in M " << rotor_share << ", friction in the bias " << friction_share);
        CHECK(rotor_share > 1e-3);
        CHECK(friction_share > 1e-2);
      }
      log.finish();
    }
  }
}

namespace {

Vector3d vee(const Matrix3d& w) { return {w(2, 1), w(0, 2), w(1, 0)}; }

// Kinetic and potential energy from the reference's poses alone: every body's velocity by central
// differences of its pose along the motion, each rotor from its own coordinate's rate.
struct Energies {
  double T = 0, P = 0;
};
Energies energies_from_poses(const ref::RefTree& tree, const VectorXd& q, const VectorXd& qd, double h = 1e-6) {
  const VectorXd qp = ref::integrate(tree, q, qd, h), qm = ref::integrate(tree, q, qd, -h);
  const std::vector<Matrix4d> L = ref::link_poses(tree, q), Lp = ref::link_poses(tree, qp), Lm = ref::link_poses(tree, qm);
  Energies e;
  auto body = [&](const ref::TreeBody& b, const Matrix4d& T, const Matrix4d& Tp, const Matrix4d& Tm) {
    auto com = [&](const Matrix4d& X) { return Vector3d(X.topRightCorner<3, 1>() + X.topLeftCorner<3, 3>() * b.com); };
    const Matrix3d R = T.topLeftCorner<3, 3>();
    const Vector3d cd = (com(Tp) - com(Tm)) / (2 * h);
    const Vector3d w = vee((Tp.topLeftCorner<3, 3>() - Tm.topLeftCorner<3, 3>()) / (2 * h) * R.transpose());
    e.T += 0.5 * b.mass * cd.squaredNorm() + 0.5 * w.dot(R * b.inertia_com * R.transpose() * w);
    e.P -= b.mass * tree.gravity.dot(com(T));
  };
  if (tree.floating) body(tree.base, ref::base_pose(tree, q), ref::base_pose(tree, qp), ref::base_pose(tree, qm));
  for (std::size_t i = 0; i < L.size(); ++i) body(tree.links[i], L[i], Lp[i], Lm[i]);
  const VectorXd qj = qd.tail(tree.n);  // each rotor turns with its own coordinate
  e.T += 0.5 * qj.dot(ref::rotor_inertia(tree) * qj);
  return e;
}

double potential(const ref::RefTree& tree, const VectorXd& q) {
  double P = 0;
  const std::vector<Matrix4d> L = ref::link_poses(tree, q);
  for (std::size_t i = 0; i < L.size(); ++i)
    P -= tree.links[i].mass * tree.gravity.dot(L[i].topRightCorner<3, 1>() + L[i].topLeftCorner<3, 3>() * tree.links[i].com);
  if (tree.floating) {
    const Matrix4d B = ref::base_pose(tree, q);
    P -= tree.base.mass * tree.gravity.dot(B.topRightCorner<3, 1>() + B.topLeftCorner<3, 3>() * tree.base.com);
  }
  return P;
}

// The reference's own consistency and physics at one state (no kernels).
void self_check(const ref::RefTree& tree, ref::TreeSampler& s, bool finite_differences, ErrorLog& log) {
  const VectorXd q = s.q(), qd = s.qd(), qdd = s.qdd();
  const auto nv = static_cast<Eigen::Index>(tree.nv);
  const MatrixXd M = ref::mass_matrix(tree, q);
  // M: symmetric positive definite, and its columns RNEA's response to unit accelerations.
  log.add("M symmetric", M, M.transpose(), 1e-15);
  log.add("M positive definite (LLT fails: 1)", Eigen::LLT<MatrixXd>(M).info() == Eigen::Success ? 0.0 : 1.0, 0.0);
  const VectorXd still = ref::inverse_dynamics(tree, q, VectorXd::Zero(nv), VectorXd::Zero(nv));
  MatrixXd cols(nv, nv);
  for (Eigen::Index c = 0; c < nv; ++c) cols.col(c) = ref::inverse_dynamics(tree, q, VectorXd::Zero(nv), VectorXd::Unit(nv, c)) - still;
  log.add("CRBA = RNEA columns", M, cols);
  const VectorXd tau = ref::inverse_dynamics(tree, q, qd, qdd);
  log.add("tau = M qdd + bias", tau, M * qdd + ref::bias(tree, q, qd));
  log.add("bias = V + G + friction", ref::bias(tree, q, qd), ref::coriolis(tree, q, qd) + ref::gravity(tree, q) + ref::friction(tree, qd));
  log.add("forward dynamics inverts tau", ref::forward_dynamics(tree, q, qd, tau), qdd, 1e-10);
  // Kinetic energy: the CRBA quadratic form, the spatial velocities', and the poses' own.
  const double T = 0.5 * qd.dot(M * qd);
  log.add("1/2 qd'M qd = sum 1/2 v'Iv", std::abs(T - ref::kinetic_energy(tree, q, qd)) / std::max(1.0, T));
  // The centre of mass and momentum: A's linear rows are m J_com.
  const ref::CenterOfMass c = ref::center_of_mass(tree, q);
  const ref::CentroidalMomentum h = ref::centroidal_momentum(tree, q, qd);
  log.add("A_G linear rows = m J_com", h.A.topRows<3>(), tree.mass * c.J);
  // The tool wrench's share of F through RNEA is J_toolᵀ [f; m] (tool axes).
  {
    const Vector3d f(s.uniform(-20, 20), s.uniform(-20, 20), s.uniform(-20, 20)), m(s.uniform(-5, 5), s.uniform(-5, 5), s.uniform(-5, 5));
    Vector6d w;
    w << f, m;
    const auto tool = static_cast<std::size_t>(tree.tool_frame);
    const MatrixXd Jt = local(ref::frame_jacobians(tree, q)[tool], ref::transforms(tree, q)[tool]);
    const VectorXd zero = VectorXd::Zero(nv);
    log.add("F's wrench = J_tool' w", ref::force_term(tree, q, zero, Vector3d::Zero(), f, m), Jt.transpose() * w);
  }
  if (tree.floating) {
    // Gravity on the base: the whole weight, base axes; under joint torques alone the momentum's
    // rate is the weight, through the centre of mass.
    const Matrix3d R = ref::base_pose(tree, q).topLeftCorner<3, 3>();
    log.add("G's base force = weight", ref::gravity(tree, q).head<3>(), -tree.mass * (R.transpose() * tree.gravity));
    VectorXd joint_tau = VectorXd::Zero(nv);
    joint_tau.tail(tree.n) = s.qdd();
    const VectorXd a = ref::forward_dynamics(tree, q, qd, joint_tau);
    Vector6d weight;
    weight << tree.mass * tree.gravity, Vector3d::Zero();
    log.add("A qdd + Adot qd = weight (free flight)", (h.A * a + h.Adqd) / (tree.mass * 9.81), weight / (tree.mass * 9.81), 1e-11);
  }
  if (!finite_differences) return;
  const double eps = 1e-6;
  const Energies e = energies_from_poses(tree, q, qd);
  log.add("1/2 qd'M qd = kinetic energy from poses", std::abs(T - e.T) / std::max(1.0, T), 1e-7);
  // Power: qdᵀ(τ − friction) = d/dt (T + P) along qd, qdd.
  auto energy = [&](double t) {
    const VectorXd qt = ref::integrate(tree, q, qd, t), vt = qd + t * qdd;
    return 0.5 * vt.dot(ref::mass_matrix(tree, qt) * vt) + potential(tree, qt);
  };
  const VectorXd rigid = tau - ref::friction(tree, qd);
  const double power = qd.dot(rigid), rate = (energy(eps) - energy(-eps)) / (2 * eps);
  log.add("power = d(T+P)/dt", std::abs(power - rate) / std::max(1.0, qd.cwiseAbs().dot(rigid.cwiseAbs())), 1e-7);
  // Every frame's Jacobian: the derivative of its pose along each velocity coordinate.
  const std::vector<MatrixXd> J = ref::frame_jacobians(tree, q);
  const std::vector<Matrix4d> T0 = ref::transforms(tree, q);
  std::vector<MatrixXd> fd(J.size(), MatrixXd(6, nv));
  MatrixXd Jcom(3, nv);
  for (Eigen::Index k = 0; k < nv; ++k) {
    const VectorXd e_k = VectorXd::Unit(nv, k);
    const VectorXd qp = ref::integrate(tree, q, e_k, eps), qm = ref::integrate(tree, q, e_k, -eps);
    const std::vector<Matrix4d> Tp = ref::transforms(tree, qp), Tm = ref::transforms(tree, qm);
    for (std::size_t f = 0; f < J.size(); ++f) {
      const Matrix4d dT = (Tp[f] - Tm[f]) / (2 * eps);
      fd[f].block<3, 1>(0, k) = dT.topRightCorner<3, 1>();
      fd[f].block<3, 1>(3, k) = vee(dT.topLeftCorner<3, 3>() * T0[f].topLeftCorner<3, 3>().transpose());
    }
    Jcom.col(k) = (ref::center_of_mass(tree, qp).c - ref::center_of_mass(tree, qm).c) / (2 * eps);
  }
  for (std::size_t f = 0; f < J.size(); ++f) log.add("J = d pose / dq", J[f], fd[f], 1e-7);
  log.add("J_com = d com / dq", c.J, Jcom, 1e-7);
  // Ȧ q̇ and every frame's J̇ q̇: derivatives along the motion at constant qd.
  const VectorXd qp = ref::integrate(tree, q, qd, eps), qm = ref::integrate(tree, q, qd, -eps);
  log.add("Adot qd = d(A qd)/dt", h.Adqd, (ref::centroidal_momentum(tree, qp, qd).A * qd - ref::centroidal_momentum(tree, qm, qd).A * qd) / (2 * eps),
          1e-6);
  const std::vector<MatrixXd> Jp = ref::frame_jacobians(tree, qp), Jm = ref::frame_jacobians(tree, qm);
  for (std::size_t f = 0; f < J.size(); ++f)
    log.add("Jdot qd = d(J qd)/dt", ref::frame_bias_acceleration(tree, q, qd, static_cast<int>(f)), (Jp[f] - Jm[f]) * qd / (2 * eps), 1e-6);
}

}  // namespace

TEST_CASE("tree reference: itself against physics, no kernels", "[reference][tree_reference]") {
  std::vector<std::pair<std::string, gendyn::model::RobotModel>> models;
  for (const gendyn_test::KernelTable& t : gendyn_test::every_model()) models.emplace_back(t.name, gendyn::model::load_model(t.yaml_path));
  for (const Variant v : {Variant::kFixed, Variant::kFloating, Variant::kPlanar, Variant::kMotorsFriction})
    models.emplace_back(variant_name(v), solo_arm(v));
  for (const auto& [name, model] : models) {
    DYNAMIC_SECTION(name) {
      const ref::RefTree tree(model);
      ErrorLog log("self-check " + name);
      ref::TreeSampler s(tree, 0x73656c66ULL);  // "self"
      for (int state = 0; state < kStates; ++state) self_check(tree, s, state < 25, log);
      log.finish();
    }
  }
}

TEST_CASE("tree reference: equals the chain reference (numeric_rnea) on every fixed serial chain", "[reference][tree_reference]") {
  for (const gendyn_test::KernelTable& t : gendyn_test::all_models()) {
    DYNAMIC_SECTION(t.name) {
      const gendyn::model::RobotModel model = gendyn::model::load_model(t.yaml_path);
      const ref::RefTree tree(model);
      const ref::RefArm arm(model);
      REQUIRE_FALSE(tree.floating);
      ErrorLog log("vs numeric_rnea " + t.name + (model.coupled() ? " (coupled)" : ""));
      ref::TreeSampler s(tree, 0x636861696eULL);  // "chain"
      const MatrixXd& G = tree.coupling;  // numeric_rnea's coordinates are the chain joints'
      for (int state = 0; state < kStates; ++state) {
        const VectorXd q = s.q(), qd = s.qd(), qdd = s.qdd();
        const VectorXd qf = G * q + tree.coupling_offset, qdf = G * qd, qddf = G * qdd;
        const std::vector<Matrix4d> mine = ref::transforms(tree, q), chain = ref::transforms(arm, qf);
        REQUIRE(mine.size() >= chain.size());
        for (std::size_t f = 0; f < chain.size(); ++f) log.add("poses", mine[f], chain[f]);
        log.add("M", ref::mass_matrix(tree, q), G.transpose() * ref::mass_matrix(arm, qf) * G);
        log.add("V", ref::coriolis(tree, q, qd), G.transpose() * ref::coriolis(arm, qf, qdf));
        log.add("G", ref::gravity(tree, q), G.transpose() * ref::gravity(arm, qf));
        log.add("tau - friction", ref::inverse_dynamics(tree, q, qd, qdd) - ref::friction(tree, qd),
                G.transpose() * (ref::inverse_dynamics(arm, qf, qdf, qddf) - ref::friction(arm, qdf)));
        if (!model.coupled()) log.add("friction", ref::friction(tree, qd), ref::friction(arm, qd));
        const Vector3d ba(s.uniform(-3, 3), s.uniform(-3, 3), s.uniform(-3, 3)), fe(s.uniform(-20, 20), s.uniform(-20, 20), s.uniform(-20, 20)),
            me(s.uniform(-5, 5), s.uniform(-5, 5), s.uniform(-5, 5));
        const VectorXd zero = VectorXd::Zero(tree.nv);
        const Vector3d none = Vector3d::Zero();
        log.add("F: tool wrench", ref::force_term(tree, q, zero, none, fe, me) - ref::friction(tree, zero),
                G.transpose() * ref::wrench_term(arm, qf, fe, me));
        log.add("F: base acceleration", ref::force_term(tree, q, zero, ba, none, none) - ref::friction(tree, zero),
                G.transpose() * ref::base_acc_term(arm, qf, ba));
        const double T = ref::kinetic_energy(arm, qf, qdf);
        log.add("kinetic energy", std::abs(ref::kinetic_energy(tree, q, qd) - T) / std::max(1.0, T));
      }
      log.finish();
    }
  }
}

TEST_CASE("tree reference: a transmission coupling (the CRS arm in motor coordinates) through the IR", "[reference][tree_reference]") {
  // No shipped model has one: joint 3 of crs_arm turned by th3m − th2m (tests/test_couplings.cpp),
  // with the arm's friction, and motors on joints 2 and 3 whose rotors turn with th2m and th3m.
  std::ifstream in(std::string(GENDYN_MODELS_DIR) + "/crs_arm.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto insert_after = [&](const std::string& anchor, const std::string& line) {
    const auto at = text.find(anchor);
    REQUIRE(at != std::string::npos);
    text.insert(at + anchor.size(), line);
  };
  insert_after("  - name: q3\n", "    coupling: {q2: -1}\n    motor: {gear_ratio: 20, rotor_inertia: 4.0e-5}\n");
  insert_after("  - name: q2\n", "    motor: {gear_ratio: 30, rotor_inertia: 2.5e-5}\n");
  const gendyn::model::RobotModel m = gendyn::model::load_model_from_string(text, "crs_motor.yaml");
  REQUIRE(m.coupled());
  {
    // The rotors' kinetic energy is ½ N² J_m th_m'² per motor: M gains N² J_m on the motor's own
    // diagonal entry and nothing off it, whatever the transmission does to the links.
    std::string plain = text;
    for (const char* motor : {"    motor: {gear_ratio: 20, rotor_inertia: 4.0e-5}\n", "    motor: {gear_ratio: 30, rotor_inertia: 2.5e-5}\n"})
      plain.erase(plain.find(motor), std::string(motor).size());
    const gendyn::model::RobotModel m_plain = gendyn::model::load_model_from_string(plain, "crs_plain.yaml");
    const gendyn_test::IrKernels with(m, {}), without(m_plain, {});
    const Kernels kw = on_ir(with), ko = on_ir(without);
    const VectorXd q = VectorXd::LinSpaced(3, 0.3, -0.7);
    MatrixXd expected = MatrixXd::Zero(3, 3);
    expected(1, 1) = 30.0 * 30.0 * 2.5e-5;
    expected(2, 2) = 20.0 * 20.0 * 4.0e-5;
    CHECK((kw.M(q) - ko.M(q) - expected).cwiseAbs().maxCoeff() < 1e-15);
  }
  const gendyn_test::IrKernels ir(m, {"frame_jacobians", "forward_dynamics", "center_of_mass", "centroidal_momentum"});
  const ref::RefTree tree(m);
  REQUIRE(tree.nv == ir.d.dof);
  const Kernels k = on_ir(ir);
  ErrorLog log("crs_arm with coupling {q2: -1}");
  ref::TreeSampler s(tree, 0x63727321ULL);  // "crs!"
  for (int state = 0; state < kStates; ++state) {
    const VectorXd q = s.q(), qd = s.qd(), qdd = s.qdd();
    compare(tree, k, q, qd, qdd, log);
  }
  log.finish();
}

// The derivative kernels on trees and floating bases: ∂τ/∂q (along each velocity coordinate's
// tangent: a floating base moved along and turned about its own axes), ∂τ/∂q̇, ∂q̈/∂q, ∂q̈/∂q̇ and
// M⁻¹ against central differences of the reference (q advanced along e_j by ref::integrate,
// whose first order is that tangent) and the inverse of its M.
TEST_CASE("tree reference: the derivative kernels against central differences of the reference", "[reference][tree_reference][derivatives]") {
  int floating = 0;
  for (const gendyn_test::KernelTable& t : gendyn_test::every_model()) {
    if (!t.tree && !t.floating) continue;
    if (!t.has("inverse_dynamics_derivatives") || !t.has("forward_dynamics_derivatives")) continue;
    floating += t.floating;
    DYNAMIC_SECTION(t.name) {
      const gendyn::model::RobotModel model = gendyn::model::load_model(t.yaml_path);
      const ref::RefTree tree(model);
      ref::TreeSampler s(tree, 0xd3d1ULL);
      const auto nv = static_cast<Eigen::Index>(tree.nv);
      const auto n = static_cast<std::size_t>(tree.nv);
      const double h = 1e-6;
      double w_tq = 0, w_tqd = 0, w_aq = 0, w_aqd = 0, w_minv = 0;
      for (int state = 0; state < 20; ++state) {
        const VectorXd q = s.q(), qd = s.qd(), qdd = s.qdd();
        const VectorXd tau = ref::inverse_dynamics(tree, q, qd, qdd);
        std::vector<double> dtq(n * n), dtqd(n * n), a(n), daq(n * n), daqd(n * n), minv(n * n);
        t["inverse_dynamics_derivatives"](q.data(), qd.data(), qdd.data(), dtq.data(), dtqd.data());
        t["forward_dynamics_derivatives"](q.data(), qd.data(), tau.data(), a.data(), daq.data(), daqd.data(), minv.data());
        MatrixXd Tq(nv, nv), Tqd(nv, nv), Aq(nv, nv), Aqd(nv, nv);
        for (Eigen::Index j = 0; j < nv; ++j) {
          const VectorXd e = VectorXd::Unit(nv, j);
          const VectorXd qp = ref::integrate(tree, q, e, h), qm = ref::integrate(tree, q, e, -h);
          Tq.col(j) = (ref::inverse_dynamics(tree, qp, qd, qdd) - ref::inverse_dynamics(tree, qm, qd, qdd)) / (2 * h);
          Tqd.col(j) = (ref::inverse_dynamics(tree, q, qd + h * e, qdd) - ref::inverse_dynamics(tree, q, qd - h * e, qdd)) / (2 * h);
          Aq.col(j) = (ref::forward_dynamics(tree, qp, qd, tau) - ref::forward_dynamics(tree, qm, qd, tau)) / (2 * h);
          Aqd.col(j) = (ref::forward_dynamics(tree, q, qd + h * e, tau) - ref::forward_dynamics(tree, q, qd - h * e, tau)) / (2 * h);
        }
        w_tq = std::max(w_tq, ref::rel_error(row_major(dtq, nv, nv), Tq));
        w_tqd = std::max(w_tqd, ref::rel_error(row_major(dtqd, nv, nv), Tqd));
        w_aq = std::max(w_aq, ref::rel_error(row_major(daq, nv, nv), Aq));
        w_aqd = std::max(w_aqd, ref::rel_error(row_major(daqd, nv, nv), Aqd));
        w_minv = std::max(w_minv, ref::rel_error(row_major(minv, nv, nv), ref::mass_matrix(tree, q).inverse()));
      }
      INFO(t.name << ": dtau_dq " << w_tq << ", dtau_dqd " << w_tqd << ", dqdd_dq " << w_aq << ", dqdd_dqd " << w_aqd << ", Minv " << w_minv);
      std::printf("tree reference derivatives %s: dtau_dq %.1e, dtau_dqd %.1e, dqdd_dq %.1e, dqdd_dqd %.1e, Minv %.1e\n", t.name.c_str(), w_tq,
                  w_tqd, w_aq, w_aqd, w_minv);
      CHECK(w_tq < 1e-6);
      CHECK(w_tqd < 1e-6);
      CHECK(w_aq < 1e-6);
      CHECK(w_aqd < 1e-6);
      CHECK(w_minv < 1e-9);
    }
  }
  CHECK(floating >= 1);  // the shipped quadruped has them
}

// The Coriolis matrix on trees and floating bases against the reference alone: C q̇ is its V,
// Ṁ − 2C is skew-symmetric with Ṁ by central differences of its M along the motion (q advanced by
// q̇: on a floating base the base moved by its own twist), and C is linear in q̇.
TEST_CASE("tree reference: the Coriolis matrix (C q̇ = V, Ṁ − 2C skew, linear in q̇) on trees and floating bases",
          "[reference][tree_reference][coriolis]") {
  int floating = 0;
  for (const gendyn_test::KernelTable& t : gendyn_test::every_model()) {
    if (!t.tree && !t.floating) continue;
    floating += t.floating;
    DYNAMIC_SECTION(t.name) {
      REQUIRE(t.has("coriolis"));
      const gendyn::model::RobotModel model = gendyn::model::load_model(t.yaml_path);
      const ref::RefTree tree(model);
      ref::TreeSampler s(tree, 0xc0c0ULL);
      const auto nv = static_cast<Eigen::Index>(tree.nv);
      const auto n = static_cast<std::size_t>(tree.nv);
      const double h = 1e-6;
      auto coriolis = [&](const VectorXd& q, const VectorXd& qd) {
        std::vector<double> c(n * n);
        t["coriolis"](q.data(), qd.data(), c.data());
        return row_major(c, nv, nv);
      };
      double w_v = 0, w_skew = 0, w_lin = 0;
      for (int state = 0; state < 50; ++state) {
        const VectorXd q = s.q(), qd = s.qd(), qd2 = s.qd();
        const MatrixXd C = coriolis(q, qd);
        w_v = std::max(w_v, ref::rel_error(C * qd, ref::coriolis(tree, q, qd)));
        const MatrixXd Md = (ref::mass_matrix(tree, ref::integrate(tree, q, qd, h)) - ref::mass_matrix(tree, ref::integrate(tree, q, qd, -h))) / (2 * h);
        const MatrixXd N = Md - 2 * C;
        w_skew = std::max(w_skew, (N + N.transpose()).cwiseAbs().maxCoeff() / std::max(1.0, Md.cwiseAbs().maxCoeff()));
        w_lin = std::max(w_lin, ref::rel_error(coriolis(q, qd + qd2), C + coriolis(q, qd2)));
      }
      INFO(t.name << ": V " << w_v << ", skew " << w_skew << ", linearity " << w_lin);
      std::printf("tree reference coriolis %s: C qd - V %.1e, Mdot - 2C skew %.1e, linearity %.1e\n", t.name.c_str(), w_v, w_skew, w_lin);
      CHECK(w_v < 1e-12);
      CHECK(w_skew < 1e-7);
      CHECK(w_lin < 1e-12);
    }
  }
  CHECK(floating >= 1);
}
