// The derivation's algorithms one by one (sym/spatial.hpp, inertia.hpp, frames.hpp,
// jacobians.hpp, crba.hpp, rnea.hpp, regroup.hpp, coupling.hpp), each called directly on shipped
// models and test URDFs and evaluated numerically at random states against something it does not
// share code with: point masses, the numeric reference (tests/reference/numeric_rnea.hpp),
// finite differences, or another algorithm through an identity that must hold.
//
// The chains here are built as derive() builds them but with every chain joint its own input
// (no coupling), so the algorithms are seen on their own; the coupling test goes through derive().

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "gendyn/ir/graph.hpp"
#include "gendyn/model/load.hpp"
#include "gendyn/sym/coupling.hpp"
#include "gendyn/sym/crba.hpp"
#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/frames.hpp"
#include "gendyn/sym/inertia.hpp"
#include "gendyn/sym/jacobians.hpp"
#include "gendyn/sym/lower.hpp"
#include "gendyn/sym/quantities.hpp"
#include "gendyn/sym/regroup.hpp"
#include "gendyn/sym/rnea.hpp"
#include "gendyn/sym/spatial.hpp"
#include "reference/numeric_rnea.hpp"

namespace {

using namespace gendyn;
namespace ref = gendyn_test::ref;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using GiNaC::ex;

constexpr int kStates = 30;
constexpr double kTol = 1e-10;   // relative (ref::rel_error), identities that hold to rounding
constexpr double kStep = 1e-6;   // central differences
constexpr double kFdTol = 1e-6;  // relative, for finite-difference checks

// Shipped models (prismatic joints: scara_ts80, report_rrp_perpendicular; a symbolic parameter:
// report_rrr) and test URDFs (explicit origins; gripper_arm has named frames).
const std::vector<std::string> kModels{"report_rrr",   "report_rrp_perpendicular", "scara_ts80",         "puma3_simplified",
                                       "crs_arm",      "ur3",                      "ur5_ros_style.urdf", "gripper_arm.urdf"};

model::RobotModel load(const std::string& name) {
  if (name.ends_with(".urdf")) return model::load_urdf(std::string(GENDYN_TEST_URDF_DIR) + "/" + name);
  return model::load_model(std::string(GENDYN_MODELS_DIR) + "/" + name + ".yaml");
}

// One model's chain, every chain joint an input of its own.
struct Setup {
  explicit Setup(const std::string& name, bool symbolic_inertial = false) : m(load(name)), t(m), nf(m.dof()) {
    for (int k = 0; k < nf; ++k) {
      const std::string s = std::to_string(k);
      q.push_back(t.input_symbol(ir::InputKind::kQ, k, "q" + s, "q[" + s + "]"));
      qd.push_back(t.input_symbol(ir::InputKind::kQd, k, "qd" + s, "qd[" + s + "]"));
      qdd.push_back(t.input_symbol(ir::InputKind::kQdd, k, "qdd" + s, "qdd[" + s + "]"));
    }
    for (int k = 0; k < 3; ++k) {
      const std::string s = std::to_string(k);
      a0[static_cast<std::size_t>(k)] = t.input_symbol(ir::InputKind::kBaseAcc, k, "a" + s, "a[" + s + "]");
      f[static_cast<std::size_t>(k)] = t.input_symbol(ir::InputKind::kForce, k, "f" + s, "f[" + s + "]");
      n[static_cast<std::size_t>(k)] = t.input_symbol(ir::InputKind::kMoment, k, "n" + s, "n[" + s + "]");
    }
    for (const auto& p : m.parameters)
      if (p.symbolic) t.runtime_param(p.name, p.value);
    g = sym::chain_geometry(t, sym::Vec(q.begin(), q.end()));
    in = sym::link_inertia(t, g, symbolic_inertial);
    fl = sym::frame_list(t, g);
    tip = sym::compose(g.post.back(), g.tool);
  }
  Setup(const Setup&) = delete;
  Setup& operator=(const Setup&) = delete;

  sym::Vec qd_ex() const { return {qd.begin(), qd.end()}; }
  sym::Vec qdd_ex() const { return {qdd.begin(), qdd.end()}; }
  sym::Vec zero() const { return sym::Vec(static_cast<std::size_t>(nf), ex(0)); }
  sym::V3 minus_g() const { return {-g.gravity[0], -g.gravity[1], -g.gravity[2]}; }

  model::RobotModel m;
  sym::SymbolTable t;
  int nf;
  std::vector<GiNaC::symbol> q, qd, qdd;
  sym::V3 a0, f, n;
  sym::ChainGeometry g;
  sym::LinkInertia in;
  sym::FrameList fl;
  sym::Frame tip;
};

const sym::V3 kZero3{0, 0, 0};

struct State {
  VectorXd q, qd, qdd;
  Vector3d a0 = Vector3d::Zero(), f = Vector3d::Zero(), n = Vector3d::Zero();
};

// Expressions of one Setup lowered into one IR kernel and evaluated at states.
class Probe {
 public:
  explicit Probe(const Setup& s) : s_(s) {
    for (const auto& [name, v] : s.t.params()) params_[name] = v;
  }
  int add(const ex& e) {
    d_.symbols = s_.t.symbols();
    k_.outputs.push_back({"o", static_cast<int>(k_.outputs.size()), sym::lower_expr(d_, e, k_.graph)});
    return static_cast<int>(k_.outputs.size()) - 1;
  }
  int add(const std::vector<ex>& v) {
    const int off = static_cast<int>(k_.outputs.size());
    for (const ex& e : v) add(e);
    return off;
  }
  int add(const GiNaC::matrix& M) {  // row-major
    const int off = static_cast<int>(k_.outputs.size());
    for (unsigned r = 0; r < M.rows(); ++r)
      for (unsigned c = 0; c < M.cols(); ++c) add(M(r, c));
    return off;
  }
  int add(const sym::Frame& F) {  // R row-major, then p
    const int off = static_cast<int>(k_.outputs.size());
    for (const auto& row : F.R)
      for (const ex& e : row) add(e);
    for (const ex& e : F.p) add(e);
    return off;
  }
  int add(const sym::Body& b) {  // m, h, I row-major
    const int off = add(b.m);
    for (const ex& e : b.h) add(e);
    for (const auto& row : b.I)
      for (const ex& e : row) add(e);
    return off;
  }
  std::vector<double> at(const State& st) const {
    return ir::evaluate(k_, [&](const ir::Input& i) {
      const auto k = static_cast<Eigen::Index>(i.index);
      switch (i.kind) {
        case ir::InputKind::kQ: return st.q(k);
        case ir::InputKind::kQd: return st.qd(k);
        case ir::InputKind::kQdd: return st.qdd(k);
        case ir::InputKind::kBaseAcc: return st.a0(k);
        case ir::InputKind::kForce: return st.f(k);
        case ir::InputKind::kMoment: return st.n(k);
        case ir::InputKind::kParam: return params_.at(i.name);
        default: throw std::logic_error("unexpected input");
      }
    });
  }

 private:
  const Setup& s_;
  sym::Derivation d_;
  ir::Kernel k_;
  std::map<std::string, double> params_;
};

MatrixXd mat(const std::vector<double>& v, int off, int rows, int cols) {
  MatrixXd r(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) r(i, j) = v[static_cast<std::size_t>(off + i * cols + j)];
  return r;
}
VectorXd vec(const std::vector<double>& v, int off, int size) { return mat(v, off, size, 1); }
struct NumFrame {
  Matrix3d R;
  Vector3d p;
};
NumFrame frame(const std::vector<double>& v, int off) { return {mat(v, off, 3, 3), vec(v, off + 9, 3)}; }

// Random states from the numeric reference's sampler (within limits; prismatic in range).
struct Sampler {
  Sampler(const model::RobotModel& m, std::uint64_t seed) : arm(m), s(arm, seed) {}
  State next(bool with_wrench = true) {
    State st{s.q(), s.qd(), s.qdd()};
    st.a0 = s.vec3(3.0);
    if (with_wrench) {
      st.f = s.vec3(20.0);
      st.n = s.vec3(5.0);
    }
    return st;
  }
  ref::RefArm arm;
  ref::StateSampler s;
};

// ---- spatial.hpp --------------------------------------------------------------------------------

double num(const ex& e) { return GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(e)).to_double(); }
Matrix3d num(const sym::M3& a) {
  Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = num(a[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]);
  return r;
}
Vector3d num(const sym::V3& a) { return {num(a[0]), num(a[1]), num(a[2])}; }
sym::V3 sym3(const Vector3d& v) { return {v(0), v(1), v(2)}; }
sym::M3 sym33(const Matrix3d& a) {
  sym::M3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = a(i, j);
  return r;
}
Matrix3d point_inertia(double m, const Vector3d& r) { return m * (r.squaredNorm() * Matrix3d::Identity() - r * r.transpose()); }

}  // namespace

TEST_CASE("spatial: shift and moved agree with point masses and undo themselves", "[algorithms][spatial]") {
  std::mt19937_64 rng(0x737061746961ULL);
  std::uniform_real_distribution<double> u(-1.0, 1.0), mass(0.1, 2.0);
  for (int trial = 0; trial < 200; ++trial) {
    INFO("trial " << trial);
    // A body of four point masses about frame A's origin, and frame A seen from frame X.
    std::vector<double> ms;
    std::vector<Vector3d> rs;
    double m = 0;
    Vector3d h = Vector3d::Zero();
    Matrix3d I = Matrix3d::Zero();
    for (int k = 0; k < 4; ++k) {
      ms.push_back(mass(rng));
      rs.push_back(Vector3d(u(rng), u(rng), u(rng)));
      m += ms.back();
      h += ms.back() * rs.back();
      I += point_inertia(ms.back(), rs.back());
    }
    const Matrix3d R = Eigen::AngleAxisd(3 * u(rng), Vector3d(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    const Vector3d p(u(rng), u(rng), u(rng));
    const sym::Frame X{sym33(R), sym3(p)};
    const sym::Body b{m, sym3(h), sym33(I)};

    // moved: the same masses at R r + p.
    Vector3d h_x = Vector3d::Zero();
    Matrix3d I_x = Matrix3d::Zero();
    for (std::size_t k = 0; k < ms.size(); ++k) {
      const Vector3d r = R * rs[k] + p;
      h_x += ms[k] * r;
      I_x += point_inertia(ms[k], r);
    }
    const sym::Body bx = sym::moved(b, X);
    CHECK(std::abs(num(bx.m) - m) < 1e-12);
    CHECK((num(bx.h) - h_x).norm() < 1e-12);
    CHECK((num(bx.I) - I_x).norm() < 1e-12);
    // ... and back by the inverse frame.
    const sym::Body back = sym::moved(bx, sym::inverse(X));
    CHECK((num(back.h) - h).norm() < 1e-12);
    CHECK((num(back.I) - I).norm() < 1e-12);
    const sym::Frame id = sym::compose(X, sym::inverse(X));
    CHECK((num(id.R) - Matrix3d::Identity()).norm() < 1e-12);
    CHECK(num(id.p).norm() < 1e-12);

    // shift: about the centre of mass c = h/m (point masses at r - c) to the origin, and back.
    const Vector3d c = h / m;
    Matrix3d I_c = Matrix3d::Zero();
    for (std::size_t k = 0; k < ms.size(); ++k) I_c += point_inertia(ms[k], rs[k] - c);
    const sym::M3 up = sym::shift(sym33(I_c), m, sym3(c), +1);
    CHECK((num(up) - I).norm() < 1e-12);
    CHECK((num(sym::shift(up, m, sym3(c), -1)) - I_c).norm() < 1e-12);
  }
}

TEST_CASE("inertia: link inertia in the joint frames, as written and as runtime parameters; M symmetric positive definite",
          "[algorithms][inertia]") {
  for (const std::string& name : kModels) {
    INFO(name);
    Setup s(name), sp(name, true);
    REQUIRE(sp.t.params().size() >= static_cast<std::size_t>(10 * s.nf));  // the inertial parameters are inputs
    Probe a(s), b(sp);
    for (int i = 0; i < s.nf; ++i) {
      a.add(s.in.body[static_cast<std::size_t>(i)]);
      b.add(sp.in.body[static_cast<std::size_t>(i)]);
    }
    const State none{VectorXd::Zero(s.nf), VectorXd::Zero(s.nf), VectorXd::Zero(s.nf)};
    const std::vector<double> va = a.at(none), vb = b.at(none);
    for (int i = 0; i < s.nf; ++i) {
      INFO("link " << i + 1);
      const int off = 13 * i;
      CHECK(ref::rel_error(vec(va, off, 13), vec(vb, off, 13)) < 1e-12);
      // Symmetric, and positive semi-definite about the centre of mass (I − m(cᵀc E − c cᵀ)).
      const double m = va[static_cast<std::size_t>(off)];
      const Vector3d h = vec(va, off + 1, 3);
      const Matrix3d I = mat(va, off + 4, 3, 3);
      CHECK((I - I.transpose()).norm() < 1e-14);
      if (m > 0) {
        const Matrix3d Ic = I - point_inertia(m, h / m);
        CHECK(Eigen::SelfAdjointEigenSolver<Matrix3d>(Ic).eigenvalues().minCoeff() > -1e-12 * std::max(1.0, I.norm()));
      }
    }
    // The mass matrix of the chain: symmetric positive definite at random states.
    const std::vector<sym::ChainLink> chain = sym::chain_links(s.g, s.in);
    Probe pm(s);
    pm.add(sym::crba(chain));
    Sampler smp(s.m, 0x696e6572ULL);
    for (int k = 0; k < kStates; ++k) {
      const MatrixXd M = mat(pm.at(smp.next()), 0, s.nf, s.nf);
      CHECK((M - M.transpose()).norm() <= 1e-12 * M.norm());
      CHECK(Eigen::SelfAdjointEigenSolver<MatrixXd>(M).eigenvalues().minCoeff() > 0);
    }
  }
}

TEST_CASE("frames: the chain geometry's frames agree with the numeric reference; joint steps and named frames compose",
          "[algorithms][frames]") {
  bool named = false;
  for (const std::string& name : kModels) {
    INFO(name);
    Setup s(name);
    Probe p(s);
    std::vector<int> frames, steps, posts;
    for (const sym::Frame& F : s.fl.frames) frames.push_back(p.add(F));
    for (int i = 0; i < s.nf; ++i) {
      steps.push_back(p.add(sym::joint_step(s.g, static_cast<std::size_t>(i))));
      posts.push_back(p.add(s.g.post[static_cast<std::size_t>(i)]));
    }
    Sampler smp(s.m, 0x6672616dULL);
    for (int k = 0; k < kStates; ++k) {
      const State st = smp.next();
      const std::vector<double> v = p.at(st);
      const std::vector<Eigen::Matrix4d> T = ref::transforms(smp.arm, st.q);  // links 1..n, tool
      Eigen::Matrix4d chain = Eigen::Matrix4d::Identity();
      for (std::size_t i = 0; i < T.size(); ++i) {
        INFO("frame " << i + 1);
        const NumFrame F = frame(v, frames[i]);
        CHECK(ref::rel_error(F.R, T[i].topLeftCorner<3, 3>()) < kTol);
        CHECK(ref::rel_error(F.p, T[i].topRightCorner<3, 1>()) < kTol);
        if (i < static_cast<std::size_t>(s.nf)) {
          // The steps compose to base -> F_i, and link frame i = F_i · post_i.
          const NumFrame X = frame(v, steps[i]), B = frame(v, posts[i]);
          Eigen::Matrix4d x = Eigen::Matrix4d::Identity(), b = Eigen::Matrix4d::Identity();
          x.topLeftCorner<3, 3>() = X.R;
          x.topRightCorner<3, 1>() = X.p;
          b.topLeftCorner<3, 3>() = B.R;
          b.topRightCorner<3, 1>() = B.p;
          chain = chain * x;  // base -> F_i
          CHECK(ref::rel_error(chain * b, T[i]) < kTol);
        }
      }
      // Named frames: the link frame (or the base) times the model's fixed offset.
      for (std::size_t j = 0; j < s.m.frames.size(); ++j) {
        named = true;
        const model::NamedFrame& nfr = s.m.frames[j];
        Eigen::Matrix4d off = Eigen::Matrix4d::Identity();
        for (int r = 0; r < 3; ++r) {
          off(r, 3) = nfr.xyz[static_cast<std::size_t>(r)];
          for (int c = 0; c < 3; ++c) off(r, c) = nfr.rotation[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
        }
        const Eigen::Matrix4d expect = (nfr.link == 0 ? Eigen::Matrix4d::Identity() : T[static_cast<std::size_t>(nfr.link - 1)]) * off;
        const NumFrame F = frame(v, frames[T.size() + j]);
        CHECK(ref::rel_error(F.R, expect.topLeftCorner<3, 3>()) < kTol);
        CHECK(ref::rel_error(F.p, expect.topRightCorner<3, 1>()) < kTol);
      }
    }
  }
  CHECK(named);  // some model has named frames
}

TEST_CASE("jacobians: linear rows are the derivative of the frame origin, angular rows Ṙ Rᵀ, for the tool and every frame",
          "[algorithms][jacobians]") {
  for (const std::string& name : kModels) {
    INFO(name);
    Setup s(name);
    Probe p(s);
    std::vector<int> frames, jacs;
    for (std::size_t k = 0; k < s.fl.frames.size(); ++k) {
      frames.push_back(p.add(s.fl.frames[k]));
      jacs.push_back(p.add(sym::point_jacobian(s.fl.axes, s.g.revolute, s.fl.frames[k], sym::moving_joints(s.g, s.fl.link_of[k]))));
    }
    const std::size_t tool = static_cast<std::size_t>(s.nf);
    const sym::ToolJacobians tj = sym::tool_jacobians(s.fl.axes, s.g.revolute, s.fl.frames[tool], sym::moving_joints(s.g, static_cast<int>(s.g.tool_link)));
    const int jb = p.add(tj.base), jt = p.add(tj.tool);
    Sampler smp(s.m, 0x6a61636fULL);
    const int n = s.nf;
    for (int state = 0; state < 10; ++state) {
      State st = smp.next();
      const std::vector<double> v = p.at(st);
      std::vector<MatrixXd> fd(s.fl.frames.size(), MatrixXd(6, n)), fd_local(s.fl.frames.size(), MatrixXd(6, n));
      for (int i = 0; i < n; ++i) {
        State plus = st, minus = st;
        plus.q(i) += kStep;
        minus.q(i) -= kStep;
        const std::vector<double> vp = p.at(plus), vm = p.at(minus);
        for (std::size_t k = 0; k < s.fl.frames.size(); ++k) {
          const NumFrame F = frame(v, frames[k]), Fp = frame(vp, frames[k]), Fm = frame(vm, frames[k]);
          const Vector3d dp = (Fp.p - Fm.p) / (2 * kStep);
          const Matrix3d S = (Fp.R - Fm.R) / (2 * kStep) * F.R.transpose();  // skew(ω)
          const Matrix3d Sl = F.R.transpose() * (Fp.R - Fm.R) / (2 * kStep);  // skew(Rᵀω)
          fd[k].col(i) << dp, Vector3d(S(2, 1), S(0, 2), S(1, 0));
          fd_local[k].col(i) << F.R.transpose() * dp, Vector3d(Sl(2, 1), Sl(0, 2), Sl(1, 0));
        }
      }
      for (std::size_t k = 0; k < s.fl.frames.size(); ++k) {
        INFO("frame " << k + 1);
        CHECK(ref::rel_error(mat(v, jacs[k], 6, n), fd[k]) < kFdTol);
      }
      CHECK(ref::rel_error(mat(v, jb, 6, n), fd[tool]) < kFdTol);
      CHECK(ref::rel_error(mat(v, jt, 6, n), fd_local[tool]) < kFdTol);
    }
  }
}

TEST_CASE("crba: column j of M is the Newton-Euler force at qdd = e_j minus at qdd = 0, and M agrees with the reference",
          "[algorithms][crba]") {
  for (const std::string& name : kModels) {
    INFO(name);
    Setup s(name);
    const std::vector<sym::ChainLink> chain = sym::chain_links(s.g, s.in);
    Probe p(s);
    const int M = p.add(sym::crba(chain));
    const sym::Vec zero = s.zero();
    const int r0 = p.add(sym::rnea(chain, s.tip, s.qd_ex(), zero, s.a0, kZero3, kZero3));
    std::vector<int> rj;
    for (int j = 0; j < s.nf; ++j) {
      sym::Vec e = zero;
      e[static_cast<std::size_t>(j)] = 1;
      rj.push_back(p.add(sym::rnea(chain, s.tip, s.qd_ex(), e, s.a0, kZero3, kZero3)));
    }
    Sampler smp(s.m, 0x63726261ULL);
    for (int k = 0; k < kStates; ++k) {
      State st = smp.next(false);
      if (k % 2 == 0) {  // as the definition has it: at rest, no gravity; else any velocity and base acceleration
        st.qd.setZero();
        st.a0.setZero();
      }
      const std::vector<double> v = p.at(st);
      const MatrixXd Mv = mat(v, M, s.nf, s.nf);
      MatrixXd cols(s.nf, s.nf);
      for (int j = 0; j < s.nf; ++j) cols.col(j) = vec(v, rj[static_cast<std::size_t>(j)], s.nf) - vec(v, r0, s.nf);
      CHECK(ref::rel_error(Mv, cols) < kTol);
      // The reference's M has the reflected rotor inertia on its diagonal; crba() leaves it out.
      MatrixXd rotor = MatrixXd::Zero(s.nf, s.nf);
      for (int i = 0; i < s.nf; ++i) rotor(i, i) = smp.arm.joints[static_cast<std::size_t>(i)].rotor_inertia_reflected;
      CHECK(ref::rel_error(Mv + rotor, ref::mass_matrix(smp.arm, st.q)) < kTol);
    }
  }
}

TEST_CASE("rnea: agrees with the numeric reference (gravity, base acceleration, tool wrench); the wrench path is +J_toolᵀ[f; m]",
          "[algorithms][rnea]") {
  for (const std::string& name : kModels) {
    INFO(name);
    Setup s(name);
    const std::vector<sym::ChainLink> chain = sym::chain_links(s.g, s.in);
    const sym::Vec zero = s.zero();
    Probe p(s);
    const int tau = p.add(sym::rnea(chain, s.tip, s.qd_ex(), s.qdd_ex(), s.a0, s.f, s.n));
    const int G = p.add(sym::rnea(chain, s.tip, zero, zero, s.minus_g(), kZero3, kZero3));
    const int W = p.add(sym::rnea(chain, s.tip, zero, zero, kZero3, s.f, s.n));
    const int Jt = p.add(sym::tool_jacobians(s.fl.axes, s.g.revolute, s.fl.frames[static_cast<std::size_t>(s.nf)], sym::moving_joints(s.g, static_cast<int>(s.g.tool_link))).tool);
    Sampler smp(s.m, 0x726e6561ULL);
    for (int k = 0; k < kStates; ++k) {
      State st = smp.next();
      st.a0 -= smp.arm.gravity;  // gravity enters as a base acceleration −g
      const std::vector<double> v = p.at(st);
      CHECK(ref::rel_error(vec(v, tau, s.nf), ref::rnea(smp.arm, st.q, st.qd, st.qdd, st.a0, st.f, st.n)) < kTol);
      CHECK(ref::rel_error(vec(v, G, s.nf), ref::gravity(smp.arm, st.q)) < kTol);
      VectorXd fm(6);
      fm << st.f, st.n;
      const VectorXd w = vec(v, W, s.nf);
      CHECK(ref::rel_error(w, mat(v, Jt, 6, s.nf).transpose() * fm) < kTol);
      CHECK(ref::rel_error(w, ref::wrench_term(smp.arm, st.q, st.f, st.n)) < kTol);
      CHECK(w.norm() > 0);
    }
  }
}

TEST_CASE("regroup: M, G and tau from regrouped inertia equal those from the inertia as written", "[algorithms][regroup]") {
  for (const bool symbolic : {false, true}) {
    for (const std::string& name : kModels) {
      INFO(name << (symbolic ? " (symbolic inertial)" : ""));
      Setup s(name, symbolic);
      sym::LinkInertia grouped = s.in;
      sym::regroup(grouped, s.g);
      // Regrouping removed parameters: some link beyond the first has exact zeros where the
      // model's inertia had none.
      int removed = 0;
      for (std::size_t j = 1; j < grouped.body.size(); ++j) {
        removed += grouped.body[j].m.is_zero() && !s.in.body[j].m.is_zero();
        for (int a = 0; a < 3; ++a) removed += grouped.body[j].I[static_cast<std::size_t>(a)][static_cast<std::size_t>(a)].is_zero() &&
                                              !s.in.body[j].I[static_cast<std::size_t>(a)][static_cast<std::size_t>(a)].is_zero();
      }
      CHECK(removed > 0);
      const std::vector<sym::ChainLink> as_written = sym::chain_links(s.g, s.in), regrouped = sym::chain_links(s.g, grouped);
      const sym::Vec zero = s.zero();
      Probe p(s);
      std::vector<int> a, b;
      for (const auto* c : {&as_written, &regrouped}) {
        std::vector<int>& o = c == &as_written ? a : b;
        o.push_back(p.add(sym::crba(*c)));
        o.push_back(p.add(sym::rnea(*c, s.tip, zero, zero, s.minus_g(), kZero3, kZero3)));
        o.push_back(p.add(sym::rnea(*c, s.tip, s.qd_ex(), s.qdd_ex(), s.a0, s.f, s.n)));
      }
      Sampler smp(s.m, 0x72656772ULL);
      for (int k = 0; k < kStates; ++k) {
        State st = smp.next();
        st.a0 -= smp.arm.gravity;
        const std::vector<double> v = p.at(st);
        CHECK(ref::rel_error(mat(v, b[0], s.nf, s.nf), mat(v, a[0], s.nf, s.nf)) < kTol);
        CHECK(ref::rel_error(vec(v, b[1], s.nf), vec(v, a[1], s.nf)) < kTol);
        CHECK(ref::rel_error(vec(v, b[2], s.nf), vec(v, a[2], s.nf)) < kTol);
      }
    }
  }
}

TEST_CASE("coupling: the projected Jacobian is the derivative of the tool origin in the independent coordinates, M the projected tau's",
          "[algorithms][coupling]") {
  for (const std::string& name : {std::string("mimic_chain.urdf")}) {
    INFO(name);
    const model::RobotModel m = load(name);
    REQUIRE(m.coupled());
    const sym::Derivation d = sym::derive(m);
    const int n = d.dof;
    REQUIRE(n < m.dof());
    ir::Kernel k;
    auto add = [&](const ex& e) {
      k.outputs.push_back({"o", static_cast<int>(k.outputs.size()), sym::lower_expr(d, e, k.graph)});
      return static_cast<int>(k.outputs.size()) - 1;
    };
    const GiNaC::matrix& T = d.transforms[static_cast<std::size_t>(m.dof())];  // the tool
    int tool = -1, J = -1, M = -1, tau = -1;
    for (unsigned r = 0; r < 3; ++r) {
      const int i = add(T(r, 3));
      if (r == 0) tool = i;
    }
    for (unsigned r = 0; r < 3; ++r)
      for (unsigned c = 0; c < static_cast<unsigned>(n); ++c) {
        const int i = add(d.J(r, c));
        if (r == 0 && c == 0) J = i;
      }
    for (unsigned r = 0; r < static_cast<unsigned>(n); ++r)
      for (unsigned c = 0; c < static_cast<unsigned>(n); ++c) {
        const int i = add(d.M(r, c));
        if (r == 0 && c == 0) M = i;
      }
    for (const ex& e : d.tau) {
      const int i = add(e);
      if (tau < 0) tau = i;
    }
    std::map<std::string, double> params(d.params.begin(), d.params.end());
    auto at = [&](const VectorXd& q, const VectorXd& qd, const VectorXd& qdd) {
      return ir::evaluate(k, [&](const ir::Input& in) {
        const auto i = static_cast<Eigen::Index>(in.index);
        switch (in.kind) {
          case ir::InputKind::kQ: return q(i);
          case ir::InputKind::kQd: return qd(i);
          case ir::InputKind::kQdd: return qdd(i);
          case ir::InputKind::kParam: return params.at(in.name);
          default: return 0.0;
        }
      });
    };
    std::mt19937_64 rng(0x636f7570ULL);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int s = 0; s < kStates; ++s) {
      VectorXd q(n), qd(n);
      for (int i = 0; i < n; ++i) {
        q(i) = 0.5 * u(rng);
        qd(i) = u(rng);
      }
      const VectorXd zero = VectorXd::Zero(n);
      const std::vector<double> v = at(q, qd, zero);
      MatrixXd fd(3, n), cols(n, n);
      for (int i = 0; i < n; ++i) {
        VectorXd qp = q, qm = q, e = zero;
        qp(i) += kStep;
        qm(i) -= kStep;
        e(i) = 1;
        fd.col(i) = (vec(at(qp, qd, zero), tool, 3) - vec(at(qm, qd, zero), tool, 3)) / (2 * kStep);
        cols.col(i) = vec(at(q, qd, e), tau, n) - vec(v, tau, n);
      }
      CHECK(ref::rel_error(mat(v, J, 3, n), fd) < kFdTol);
      CHECK(ref::rel_error(mat(v, M, n, n), cols) < kTol);
    }
  }
}
