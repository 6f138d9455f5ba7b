// The recursions on a kinematic tree (sym/crba.hpp, sym/rnea.hpp take links with a parent each):
// a hand-built fixed-base tree of revolute and prismatic joints on three branches, random
// geometry and inertia, checked at random states against what does not share their code: the
// kinetic energy from link velocities computed here in world coordinates, the potential
// energy's finite-difference gradient, the power balance q̇ᵀ(C q̇) = ½ q̇ᵀ Ṁ q̇, the CRBA–RNEA
// column identity, the tool wrench against a finite-difference Jacobian of the tool point, and
// the mass matrix's structural zeros between branches.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <random>
#include <vector>

#include "gendyn/sym/crba.hpp"
#include "gendyn/sym/rnea.hpp"
#include "gendyn/sym/spatial.hpp"

namespace {

using namespace gendyn;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using GiNaC::ex;

// link: 0 1 2 3 4 5 6   (base -> 0 -> 1 -> 2; 0 -> 3 -> 4; base -> 5 -> 6)
const std::vector<int> kParent{-1, 0, 1, 0, 3, -1, 5};
const std::vector<bool> kRevolute{true, true, false, true, true, true, false};
constexpr int kTool = 4;  // the tool hangs from link 4 (not the last)

struct Link {
  Matrix3d R0;   // fixed rotation before the motion, in the parent's frame
  Vector3d p0;   // fixed origin
  double m;
  Vector3d c;    // centre of mass in the link frame
  Matrix3d Ic;   // inertia about the centre of mass, link axes
};

Matrix3d rot(const Vector3d& axis_angle) {
  const double a = axis_angle.norm();
  return a == 0 ? Matrix3d::Identity() : Matrix3d(Eigen::AngleAxisd(a, axis_angle / a));
}

struct Tree {
  std::vector<Link> links;
  Matrix3d tool_R;
  Vector3d tool_p;
  std::vector<GiNaC::symbol> q, qd, qdd;
  std::vector<sym::ChainLink> chain;
  sym::Frame tip;

  explicit Tree(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1, 1), pos(0.2, 2);
    const std::size_t n = kParent.size();
    for (std::size_t i = 0; i < n; ++i) {
      Link l;
      l.R0 = rot(Vector3d(u(rng), u(rng), u(rng)) * 1.5);
      l.p0 = Vector3d(u(rng), u(rng), u(rng)) * 0.5;
      l.m = pos(rng);
      l.c = Vector3d(u(rng), u(rng), u(rng)) * 0.3;
      const Matrix3d Q = rot(Vector3d(u(rng), u(rng), u(rng)) * 2);
      const Vector3d d(pos(rng), pos(rng), pos(rng));  // principal moments, made to satisfy the triangle inequality
      const Vector3d moments(d(1) + d(2), d(0) + d(2), d(0) + d(1));
      l.Ic = 0.05 * Q * moments.asDiagonal() * Q.transpose();
      links.push_back(l);
      q.emplace_back("q" + std::to_string(i));
      qd.emplace_back("qd" + std::to_string(i));
      qdd.emplace_back("qdd" + std::to_string(i));
    }
    tool_R = rot(Vector3d(0.3, -0.2, 0.9));
    tool_p = Vector3d(0.1, 0.2, 0.3);
    for (std::size_t i = 0; i < n; ++i) {
      const Link& l = links[i];
      sym::ChainLink c;
      c.parent = kParent[i];
      c.revolute = kRevolute[i];
      // F_i in the parent's frame: the fixed part, then Rz(q) or Tz(q).
      const ex cq = GiNaC::cos(q[i]), sq = GiNaC::sin(q[i]);
      for (unsigned r = 0; r < 3; ++r) {
        for (unsigned k = 0; k < 3; ++k) {
          if (!c.revolute) {
            c.R(r, k) = l.R0(r, k);
          } else if (k == 2) {
            c.R(r, k) = l.R0(r, 2);
          } else {  // R0 · Rz(q): columns x and y turn about z
            c.R(r, k) = k == 0 ? l.R0(r, 0) * cq + l.R0(r, 1) * sq : -l.R0(r, 0) * sq + l.R0(r, 1) * cq;
          }
        }
        c.p(r, 0) = c.revolute ? ex(l.p0(r)) : l.p0(r) + l.R0(r, 2) * q[i];
      }
      // The body in F_i about its origin: h = m c, I = Ic + m (cᵀc E − c cᵀ).
      const Matrix3d I = l.Ic + l.m * (l.c.squaredNorm() * Matrix3d::Identity() - l.c * l.c.transpose());
      c.mass = l.m;
      for (unsigned r = 0; r < 3; ++r) {
        c.h(r, 0) = l.m * l.c(r);
        for (unsigned k = 0; k < 3; ++k) c.I(r, k) = I(r, k);
      }
      c.rotor = 0;
      chain.push_back(c);
    }
    for (unsigned r = 0; r < 3; ++r) {
      tip.p[r] = tool_p(r);
      for (unsigned k = 0; k < 3; ++k) tip.R[r][k] = tool_R(r, k);
    }
  }

  std::size_t size() const { return links.size(); }

  // World (base-frame) poses of every link frame at q, computed here from the fixed parts.
  void poses(const VectorXd& x, std::vector<Matrix3d>& Rw, std::vector<Vector3d>& ow, std::vector<Vector3d>& zw) const {
    const std::size_t n = size();
    Rw.assign(n, Matrix3d::Identity());
    ow.assign(n, Vector3d::Zero());
    zw.assign(n, Vector3d::Zero());
    for (std::size_t i = 0; i < n; ++i) {
      const Link& l = links[i];
      const Matrix3d Rp = kParent[i] < 0 ? Matrix3d::Identity() : Rw[static_cast<std::size_t>(kParent[i])];
      const Vector3d op = kParent[i] < 0 ? Vector3d::Zero() : ow[static_cast<std::size_t>(kParent[i])];
      const Matrix3d Rpre = Rp * l.R0;
      zw[i] = Rpre.col(2);
      if (kRevolute[i]) {
        Rw[i] = Rpre * Eigen::AngleAxisd(x(static_cast<Eigen::Index>(i)), Vector3d::UnitZ()).toRotationMatrix();
        ow[i] = op + Rp * l.p0;
      } else {
        Rw[i] = Rpre;
        ow[i] = op + Rp * l.p0 + zw[i] * x(static_cast<Eigen::Index>(i));
      }
    }
  }

  // Kinetic energy from link velocities propagated in world coordinates (no recursion of sym/).
  double kinetic(const VectorXd& x, const VectorXd& v) const {
    std::vector<Matrix3d> Rw;
    std::vector<Vector3d> ow, zw;
    poses(x, Rw, ow, zw);
    const std::size_t n = size();
    std::vector<Vector3d> w(n), vo(n);
    double T = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const int p = kParent[i];
      const Vector3d wp = p < 0 ? Vector3d::Zero() : w[static_cast<std::size_t>(p)];
      const Vector3d vp = p < 0 ? Vector3d::Zero() : vo[static_cast<std::size_t>(p)];
      const Vector3d op = p < 0 ? Vector3d::Zero() : ow[static_cast<std::size_t>(p)];
      const double qi = v(static_cast<Eigen::Index>(i));
      w[i] = wp + (kRevolute[i] ? Vector3d(zw[i] * qi) : Vector3d::Zero());
      vo[i] = vp + wp.cross(ow[i] - op) + (kRevolute[i] ? Vector3d::Zero() : Vector3d(zw[i] * qi));
      const Vector3d rc = Rw[i] * links[i].c;
      const Vector3d vc = vo[i] + w[i].cross(rc);
      const Matrix3d Iw = Rw[i] * links[i].Ic * Rw[i].transpose();
      T += 0.5 * links[i].m * vc.squaredNorm() + 0.5 * w[i].dot(Iw * w[i]);
    }
    return T;
  }

  // Potential energy in gravity g (base frame).
  double potential(const VectorXd& x, const Vector3d& g) const {
    std::vector<Matrix3d> Rw;
    std::vector<Vector3d> ow, zw;
    poses(x, Rw, ow, zw);
    double P = 0;
    for (std::size_t i = 0; i < size(); ++i) P -= links[i].m * g.dot(ow[i] + Rw[i] * links[i].c);
    return P;
  }

  Vector3d tool_point(const VectorXd& x) const {
    std::vector<Matrix3d> Rw;
    std::vector<Vector3d> ow, zw;
    poses(x, Rw, ow, zw);
    return ow[kTool] + Rw[kTool] * tool_p;
  }
  Matrix3d tool_rotation(const VectorXd& x) const {
    std::vector<Matrix3d> Rw;
    std::vector<Vector3d> ow, zw;
    poses(x, Rw, ow, zw);
    return Rw[kTool] * tool_R;
  }
};

double value(const ex& e, const GiNaC::lst& at) { return GiNaC::ex_to<GiNaC::numeric>(e.subs(at).evalf()).to_double(); }

GiNaC::lst state(const Tree& t, const VectorXd& x, const VectorXd& v, const VectorXd& a) {
  GiNaC::lst at;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    at.append(t.q[i] == x(k));
    at.append(t.qd[i] == v(k));
    at.append(t.qdd[i] == a(k));
  }
  return at;
}

VectorXd values(const sym::Vec& v, const GiNaC::lst& at) {
  VectorXd r(static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) r(static_cast<Eigen::Index>(i)) = value(v[i], at);
  return r;
}

MatrixXd values(const GiNaC::matrix& M, const GiNaC::lst& at) {
  MatrixXd r(M.rows(), M.cols());
  for (unsigned i = 0; i < M.rows(); ++i)
    for (unsigned j = 0; j < M.cols(); ++j) r(i, j) = value(M(i, j), at);
  return r;
}

bool ancestor(int a, int b) {  // a is b or on b's path to the base
  for (int x = b; x >= 0; x = kParent[static_cast<std::size_t>(x)])
    if (x == a) return true;
  return false;
}

}  // namespace

TEST_CASE("tree: CRBA and RNEA on a branched tree against energy, power, the wrench and structural zeros", "[algorithms][tree]") {
  std::mt19937_64 rng(20261223);
  const Tree t(rng);
  const std::size_t n = t.size();
  const auto N = static_cast<Eigen::Index>(n);
  const GiNaC::matrix M = sym::crba(t.chain);
  const sym::V3 z3{0, 0, 0};
  const sym::Vec zero(n, ex(0));
  const sym::Vec qd(t.qd.begin(), t.qd.end()), qdd(t.qdd.begin(), t.qdd.end());
  const Vector3d g(0.3, -0.4, -9.81);
  const sym::V3 minus_g{-g(0), -g(1), -g(2)};
  const sym::Vec bias = sym::rnea(t.chain, t.tip, qd, zero, z3, z3, z3, kTool);
  const sym::Vec grav = sym::rnea(t.chain, t.tip, zero, zero, minus_g, z3, z3, kTool);
  const sym::Vec tau = sym::rnea(t.chain, t.tip, qd, qdd, minus_g, z3, z3, kTool);
  GiNaC::symbol fx("fx"), fy("fy"), fz("fz");
  const sym::Vec wrench = sym::rnea(t.chain, t.tip, zero, zero, z3, {fx, fy, fz}, z3, kTool);

  // Structural zeros: joints on different branches share no entry, as expressions.
  int zeros = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (!ancestor(static_cast<int>(i), static_cast<int>(j)) && !ancestor(static_cast<int>(j), static_cast<int>(i))) {
        INFO("M(" << i << ", " << j << ")");
        CHECK(M(static_cast<unsigned>(i), static_cast<unsigned>(j)).is_zero());
        ++zeros;
      }
  CHECK(zeros == 2 * (2 * 2 + 5 * 2));  // {1,2} x {3,4} and {0..4} x {5,6}, both ways

  std::uniform_real_distribution<double> u(-2, 2);
  double worst = 0;
  auto rel = [&](double a, double b) { worst = std::max(worst, std::abs(a - b) / std::max(1.0, std::abs(b))); };
  for (int s = 0; s < 20; ++s) {
    VectorXd x(N), v(N), a(N);
    for (Eigen::Index i = 0; i < N; ++i) {
      x(i) = u(rng);
      v(i) = u(rng);
      a(i) = u(rng);
    }
    const GiNaC::lst at = state(t, x, v, a);
    const MatrixXd Mn = values(M, at);
    // Symmetric positive definite; ½ q̇ᵀ M q̇ is the kinetic energy of the links.
    CHECK((Mn - Mn.transpose()).cwiseAbs().maxCoeff() == 0.0);
    CHECK(Eigen::SelfAdjointEigenSolver<MatrixXd>(Mn).eigenvalues().minCoeff() > 0);
    rel(0.5 * v.dot(Mn * v), t.kinetic(x, v));
    // Column j of M = RNEA at q̈ = e_j minus RNEA at q̈ = 0 (q̇ = 0, no gravity).
    const VectorXd zeroN = VectorXd::Zero(N);
    for (Eigen::Index j = 0; j < N; ++j) {
      const VectorXd col = values(sym::rnea(t.chain, t.tip, zero, qdd, z3, z3, z3, kTool), state(t, x, zeroN, VectorXd::Unit(N, j)));
      for (Eigen::Index i = 0; i < N; ++i) rel(col(i), Mn(i, j));
    }
    // G = ∂P/∂q, by central differences of the potential computed here.
    const VectorXd Gn = values(grav, at);
    for (Eigen::Index i = 0; i < N; ++i) {
      const double h = 1e-6;
      const double dP = (t.potential(x + h * VectorXd::Unit(N, i), g) - t.potential(x - h * VectorXd::Unit(N, i), g)) / (2 * h);
      CHECK(Gn(i) == Approx(dP).epsilon(1e-7).margin(1e-7));
    }
    // τ = M q̈ + bias + G.
    const VectorXd taun = values(tau, at), biasn = values(bias, at);
    for (Eigen::Index i = 0; i < N; ++i) rel(taun(i), (Mn * a + biasn + Gn)(i));
    // Power: q̇ᵀ bias = ½ q̇ᵀ Ṁ q̇ (Ṁ − 2C skew), Ṁ by central differences along q̇.
    const double h = 1e-6;
    const MatrixXd Mdot = (values(M, state(t, x + h * v, v, a)) - values(M, state(t, x - h * v, v, a))) / (2 * h);
    CHECK(v.dot(biasn) == Approx(0.5 * v.dot(Mdot * v)).epsilon(1e-6).margin(1e-7));
    // A tool force f (tool frame) on link 4: τ = J_vᵀ R_tool f, J_v the tool point's finite-difference Jacobian.
    const Vector3d f(u(rng), u(rng), u(rng));
    GiNaC::lst atf = at;
    atf.append(fx == f(0));
    atf.append(fy == f(1));
    atf.append(fz == f(2));
    const VectorXd wn = values(wrench, atf);
    MatrixXd Jv(3, N);
    for (Eigen::Index i = 0; i < N; ++i)
      Jv.col(i) = (t.tool_point(x + h * VectorXd::Unit(N, i)) - t.tool_point(x - h * VectorXd::Unit(N, i))) / (2 * h);
    const VectorXd expect = Jv.transpose() * (t.tool_rotation(x) * f);
    for (Eigen::Index i = 0; i < N; ++i) {
      INFO("joint " << i);
      CHECK(wn(i) == Approx(expect(i)).epsilon(1e-6).margin(1e-7));
      if (!ancestor(static_cast<int>(i), kTool)) CHECK(wrench[static_cast<std::size_t>(i)].is_zero());
    }
  }
  INFO("worst relative error " << worst);
  CHECK(worst < 1e-12);
}

TEST_CASE("tree: a link listed before its parent is refused", "[algorithms][tree]") {
  std::mt19937_64 rng(1);
  Tree t(rng);
  t.chain[2].parent = 4;  // a parent listed after its child
  CHECK_THROWS_AS(sym::crba(t.chain), std::logic_error);
  const sym::V3 z3{0, 0, 0};
  const sym::Vec zero(t.size(), ex(0));
  CHECK_THROWS_AS(sym::rnea(t.chain, t.tip, zero, zero, z3, z3, z3), std::logic_error);
}
