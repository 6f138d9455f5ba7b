#include "gendyn/sym/regressor.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

#include "gendyn/ir/derivative.hpp"
#include "gendyn/sym/kernel_lowering.hpp"
#include "gendyn/sym/lower.hpp"

namespace gendyn::sym {
namespace {

constexpr int kStatesPerParam = 2;     // random states stacked for the rank decision
constexpr double kRankTol = 1e-9;      // relative residual below which a column is dependent
constexpr double kZero = 1e-12;        // |K| entries below this (relative) are exact zeros
constexpr std::uint64_t kSeed = 0x726567ULL;

// Kept order: parameters that regrouping absorbs (m, mz, Iyy) go last, so the ones kept are those a
// reader expects (Khalil–Kleinfinger's XXR = XX − YY names the column of XX).
const char* const kInertialOrder[] = {"Ixx", "Ixy", "Ixz", "Iyz", "Izz", "mx", "my"};
const char* const kAbsorbedOrder[] = {"Iyy", "mz", "m"};

}  // namespace

Regressor build_regressor(const model::RobotModel& m, const Derivation& d, bool friction) {
  const int n = d.dof;
  const auto un = static_cast<std::size_t>(n);
  // A floating base's six coordinates come first and have no joint; the joints' follow.
  const std::size_t bv = d.floating ? 6 : 0, bq = d.floating ? 7 : 0;
  const std::vector<int> ind = m.independent_joints();
  auto joint_of = [&](std::size_t c) -> const model::Joint& { return m.joints[static_cast<std::size_t>(ind[c - bv])]; };
  Regressor r;
  ir::Kernel full;
  full.name = "regressor";
  ir::Graph& g = full.graph;
  // τ of the rigid bodies (rotor inertia and friction get their own columns below).
  std::vector<ir::NodeId> tau;
  for (std::size_t i = 0; i < un; ++i) tau.push_back(lower_expr(d, d.tau[i], g));
  std::map<std::string, double> defaults(d.params.begin(), d.params.end());
  // Slotine–Li's M(q) a + C(q, q̇) v + G(q) with the reference velocity v = q̇_r and acceleration
  // a = q̈_r, C from the Christoffel symbols of M: linear in the same parameters, through the same
  // base parameters. The Christoffel symbols Γ_kji are symmetric in i, j, so C(q, q̇) v = C(q, v) q̇
  // is the polarisation of V(q, q̇) = C(q, q̇) q̇:  C(q, q̇) v = ¼ [V(q̇ + v) − V(q̇ − v)]. Hence
  //   M a + C(q, q̇) v + G = τ(q, 0, a) + ¼ [τ(q, q̇ + v, 0) − τ(q, q̇ − v, 0)]
  // (G cancels in the difference): three Newton–Euler passes instead of n³ Christoffel terms.
  std::vector<ir::NodeId> tau_sl, tau_cf, sl_accel;
  // On a floating base (Hamel's equations, lower_coriolis) C(q, ν) = C_Γ(ν) − A(M ν), whose C_Γ is
  // symmetric in its two velocities but whose A(M ν) v is not: the polarisation gives
  // C_Γ(ν) v − ½ [A(M ν) v + A(M v) ν], so C(ν) v is it plus ½ [A(M v) ν − A(M ν) v], with the
  // base rows of M x = τ(q, 0, x) − τ(q, 0, 0). The Christoffel form below differentiates along
  // coordinates, so there it is the polarised one again.
  {
    std::vector<ir::NodeId> a, v, qd, plus, minus;
    const ir::NodeId zero = g.constant(0);
    for (std::size_t i = 0; i < un; ++i) {
      const std::string jn = i < bv ? model::kBaseTwistNames[i] : joint_of(i).name, ix = "[" + std::to_string(i) + "]";
      a.push_back(g.input({ir::InputKind::kQdd, static_cast<int>(i), "qdd_r_" + jn, "qdd_r" + ix}));
      v.push_back(g.input({ir::InputKind::kQdRef, static_cast<int>(i), "qd_r_" + jn, "qd_r" + ix}));
      qd.push_back(lower_expr(d, d.qd[i], g));
      plus.push_back(g.add({qd.back(), v.back()}));
      minus.push_back(g.add({qd.back(), g.neg(v.back())}));
    }
    auto at = [&](const std::vector<ir::NodeId>* velocity, const std::vector<ir::NodeId>* accel) {
      return ir::substitute(g, tau, [&](const ir::Input& in, ir::NodeId self) {
        const auto k = static_cast<std::size_t>(in.index);
        if (in.kind == ir::InputKind::kQd) return velocity ? (*velocity)[k] : zero;
        if (in.kind == ir::InputKind::kQdd) return accel ? (*accel)[k] : zero;
        return self;
      });
    };
    const std::vector<ir::NodeId> inertia = at(nullptr, &a), vp = at(&plus, nullptr), vm = at(&minus, nullptr);
    const ir::NodeId quarter = g.constant(0.25);
    for (std::size_t r = 0; r < un; ++r) tau_sl.push_back(g.add({inertia[r], g.mul({quarter, g.add({vp[r], g.neg(vm[r])})})}));
    if (d.floating) {
      const std::vector<ir::NodeId> G0 = at(nullptr, nullptr), Mqd = at(nullptr, &qd), Mv = at(nullptr, &v);
      std::vector<ir::NodeId> mu_qd, mu_v;
      for (std::size_t r = 0; r < 6; ++r) {
        mu_qd.push_back(g.add({Mqd[r], g.neg(G0[r])}));
        mu_v.push_back(g.add({Mv[r], g.neg(G0[r])}));
      }
      const std::vector<ir::NodeId> A_qd = base_coadjoint(g, mu_qd), A_v = base_coadjoint(g, mu_v);
      const ir::NodeId half = g.constant(0.5);
      for (std::size_t r = 0; r < 6; ++r) {
        std::vector<ir::NodeId> terms{tau_sl[r]};
        for (std::size_t c = 0; c < 6; ++c) {
          terms.push_back(g.mul({half, A_v[r * 6 + c], qd[c]}));
          terms.push_back(g.neg(g.mul({half, A_qd[r * 6 + c], v[c]})));
        }
        tau_sl[r] = g.add(std::move(terms));
      }
    }
    sl_accel = a;
    if (!d.floating) {
      // The same from the Christoffel symbols directly (cheaper for short chains, where the three
      // passes cost more than the n³ terms): both are built, the driver keeps the cheaper.
      std::vector<ir::NodeId> M;
      for (std::size_t i = 0; i < un; ++i) {
        for (std::size_t j = 0; j < un; ++j) M.push_back(lower_expr(d, d.M(static_cast<unsigned>(i), static_cast<unsigned>(j)), g));
      }
      const std::vector<ir::NodeId> C = christoffel_coriolis(g, M, qd);
      for (std::size_t r = 0; r < un; ++r) {
        std::vector<ir::NodeId> terms{lower_expr(d, d.G[r], g)};
        for (std::size_t c = 0; c < un; ++c) {
          terms.push_back(g.mul({M[r * un + c], a[c]}));
          terms.push_back(g.mul({C[r * un + c], v[c]}));
        }
        tau_cf.push_back(g.add(terms));
      }
    } else {
      tau_cf = tau_sl;
    }
  }
  auto qd_node = [&](std::size_t i) { return lower_expr(d, d.qd[i], g); };
  auto qdd_node = [&](std::size_t i) { return lower_expr(d, d.qdd[i], g); };
  std::vector<std::vector<ir::NodeId>> cols, sl_cols, cf_cols;  // per full parameter: one node per joint
  auto add_column = [&](const std::string& name, const std::string& about, double value, std::vector<ir::NodeId> c,
                        std::vector<ir::NodeId> sl = {}, std::vector<ir::NodeId> cf = {}) {
    r.base.full_names.push_back(name);
    r.base.full_about.push_back(about);
    r.base.full_defaults.push_back(value);
    cols.push_back(std::move(c));
    sl_cols.push_back(sl.empty() ? cols.back() : std::move(sl));
    cf_cols.push_back(cf.empty() ? sl_cols.back() : std::move(cf));
  };
  // Inertial columns, in the kept order.
  // `link` = -1: a floating base's own body (suffix 0).
  auto inertial = [&](const std::string& kind, int link) {
    const std::string name = kind + "_" + std::to_string(link + 1);
    auto it = defaults.find(name);
    if (it == defaults.end()) throw std::logic_error("regressor: no parameter " + name);
    auto seed = [&](const ir::Input& in) { return g.constant(in.kind == ir::InputKind::kParam && in.name == name ? 1 : 0); };
    std::vector<ir::NodeId> c = ir::derivative(g, tau, seed), sl = ir::derivative(g, tau_sl, seed), cf = ir::derivative(g, tau_cf, seed);
    const std::string& ln = link < 0 ? m.base_link.name : m.links[static_cast<std::size_t>(link)].name;
    std::string about = kind == "m" ? ln + " mass" : kind[0] == 'm' ? ln + " first moment m*c" + kind.substr(1) : ln + " inertia " + kind.substr(1) + " about its frame origin";
    add_column(name, about, it->second, c, sl, cf);
  };
  const int first_body = d.floating ? -1 : 0, links = static_cast<int>(m.links.size());
  for (int l = first_body; l < links; ++l)
    for (const char* k : kInertialOrder) inertial(k, l);
  for (int l = first_body; l < links; ++l)
    for (const char* k : kAbsorbedOrder) inertial(k, l);
  const ir::NodeId zero = g.constant(0), one = g.constant(1);
  auto unit_col = [&](std::size_t joint, ir::NodeId v) {
    std::vector<ir::NodeId> c(un, zero);
    c[joint] = v;
    return c;
  };
  // Rotor and friction columns: per joint coordinate i, named after the joint's number.
  for (std::size_t i = bv; i < un; ++i) {
    const model::Joint& j = joint_of(i);
    if (j.motor.present) {
      double N = j.motor.gear_ratio.value;
      add_column("Ia_" + std::to_string(i - bv + 1), j.name + " reflected rotor inertia N^2 Jm", N * N * j.motor.rotor_inertia.value,
                 unit_col(i, qdd_node(i)), unit_col(i, sl_accel[i]));
    }
  }
  for (std::size_t i = bv; i < un && friction; ++i) {
    const model::Joint& j = joint_of(i);
    if (!j.friction.present) continue;
    const model::Friction& f = j.friction;
    ir::NodeId x = qd_node(i);
    const std::string s = std::to_string(i - bv + 1);
    // The kernels' branches: q̇ > v_b, q̇ < −v_b, else the band.
    const auto edges = friction_edges(g, x, f.has_band ? std::optional(g.constant(f.band_velocity.value, j.name + ".band_velocity")) : std::nullopt);
    // Not a structured binding: clang 14 (the fuzz build) cannot capture one in a lambda.
    const ir::NodeId above = edges.above, below = edges.below;
    auto pos = [&](ir::NodeId v) { return g.select(above, v, zero); };
    auto neg = [&](ir::NodeId v) { return g.select(above, zero, g.select(below, v, zero)); };
    add_column("fv_pos_" + s, j.name + " viscous friction, positive velocity", f.viscous_pos.value, unit_col(i, pos(x)));
    add_column("fv_neg_" + s, j.name + " viscous friction, negative velocity", f.viscous_neg.value, unit_col(i, neg(x)));
    add_column("fc_pos_" + s, j.name + " Coulomb friction, positive velocity", f.coulomb_pos.value, unit_col(i, pos(one)));
    add_column("fc_neg_" + s, j.name + " Coulomb friction, negative velocity (signed)", f.coulomb_neg.value, unit_col(i, neg(one)));
    if (f.has_band)
      add_column("fband_" + s, j.name + " friction slope inside the band", f.band_slope.value,
                 unit_col(i, g.select(above, zero, g.select(below, zero, x))));
  }
  const std::size_t P = cols.size();
  for (std::size_t i = 0; i < un; ++i)
    for (std::size_t k = 0; k < P; ++k) full.outputs.push_back({"Y", static_cast<int>(i * P + k), cols[k][i]});

  // Numeric rank decision on stacked random states (geometry and other parameters nominal).
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> u(-1, 1);
  const int states = std::max(4, kStatesPerParam * static_cast<int>(P) / std::max(1, n) + 2);
  Eigen::MatrixXd W(states * n, static_cast<Eigen::Index>(P));
  for (int s = 0; s < states; ++s) {
    std::vector<double> q(un - bv + bq), qd(un), qdd(un);
    if (d.floating) {
      // Any pose (a random unit quaternion) and twist of the base.
      double norm = 0;
      for (std::size_t k = 0; k < 7; ++k) {
        q[k] = u(rng);
        if (k >= 3) norm += q[k] * q[k];
      }
      for (std::size_t k = 3; k < 7; ++k) q[k] /= std::sqrt(norm);
      for (std::size_t k = 0; k < 6; ++k) {
        qd[k] = 2 * u(rng);
        qdd[k] = 5 * u(rng);
      }
    }
    for (std::size_t i = bv; i < un; ++i) {
      const model::Joint& j = joint_of(i);
      const bool prismatic = j.type == model::JointType::kPrismatic;
      q[i - bv + bq] = prismatic ? 0.25 + 0.25 * u(rng) : 3.14159 * u(rng);
      // Every friction branch must occur, or its column looks like zero: joint i's velocity is
      // positive, negative or inside the friction band in turn.
      const model::Friction& f = j.friction;
      const double vb = f.present && f.has_band ? f.band_velocity.value : 0.0;
      const int mode = (s + static_cast<int>(i)) % 3;
      const double mag = vb + 0.05 + 2 * std::abs(u(rng));
      qd[i] = mode == 0 ? mag : mode == 1 ? -mag : (vb > 0 ? 0.9 * vb * u(rng) : 2 * u(rng));
      qdd[i] = 5 * u(rng);
    }
    std::vector<double> y = ir::evaluate(full, [&](const ir::Input& in) {
      const auto k = static_cast<std::size_t>(in.index);
      switch (in.kind) {
        case ir::InputKind::kQ: return q[k];
        case ir::InputKind::kQd: return qd[k];
        case ir::InputKind::kQdd: return qdd[k];
        case ir::InputKind::kParam: return defaults.at(in.name);
        default: return 0.0;
      }
    });
    for (int i = 0; i < n; ++i)
      for (std::size_t k = 0; k < P; ++k) W(s * n + i, static_cast<Eigen::Index>(k)) = y[static_cast<std::size_t>(i) * P + k];
  }
  // Greedy in the kept order: a column stays if its residual against the kept ones (modified
  // Gram–Schmidt on normalised columns) is not negligible.
  std::vector<int> kept;
  Eigen::MatrixXd Q(W.rows(), 0);
  for (std::size_t k = 0; k < P; ++k) {
    Eigen::VectorXd c = W.col(static_cast<Eigen::Index>(k));
    double norm = c.norm();
    if (!(norm > 0)) continue;
    c /= norm;
    for (Eigen::Index j = 0; j < Q.cols(); ++j) c -= Q.col(j).dot(c) * Q.col(j);
    for (Eigen::Index j = 0; j < Q.cols(); ++j) c -= Q.col(j).dot(c) * Q.col(j);  // re-orthogonalise
    if (c.norm() < kRankTol) continue;
    Q.conservativeResize(Eigen::NoChange, Q.cols() + 1);
    Q.col(Q.cols() - 1) = c / c.norm();
    kept.push_back(static_cast<int>(k));
  }
  r.base.base_columns = kept;
  const int rank = static_cast<int>(kept.size());
  // K: every full column as a combination of the kept ones (least squares, exact up to rounding).
  Eigen::MatrixXd B(W.rows(), rank);
  for (int b = 0; b < rank; ++b) B.col(b) = W.col(kept[static_cast<std::size_t>(b)]);
  Eigen::MatrixXd X = B.householderQr().solve(W);  // rank x P: W = B X
  r.base.K.assign(static_cast<std::size_t>(rank), std::vector<double>(P, 0.0));
  for (int b = 0; b < rank; ++b)
    for (std::size_t k = 0; k < P; ++k) {
      double v = X(b, static_cast<Eigen::Index>(k));
      double scale = std::max(1.0, X.col(static_cast<Eigen::Index>(k)).cwiseAbs().maxCoeff());
      if (std::abs(v) < kZero * scale) v = 0;
      // Coefficients are products of the nominal geometry, given to far fewer digits than the
      // least-squares noise (1e-16) would print; 12 significant digits keep them readable.
      if (v != 0) v = std::stod(fmt::format("{:.12g}", v));
      if (k == static_cast<std::size_t>(kept[static_cast<std::size_t>(b)])) v = 1;
      r.base.K[static_cast<std::size_t>(b)][k] = v;
    }
  // The kernels: the kept columns only.
  r.kernel.name = "regressor";
  r.kernel.graph = full.graph;
  r.passivity.name = "regressor_passivity";
  r.passivity.graph = full.graph;
  r.passivity_christoffel.name = "regressor_passivity";
  r.passivity_christoffel.graph = full.graph;
  for (std::size_t i = 0; i < un; ++i)
    for (int b = 0; b < rank; ++b) {
      const auto col = static_cast<std::size_t>(kept[static_cast<std::size_t>(b)]);
      r.kernel.outputs.push_back({"Y", static_cast<int>(i) * rank + b, cols[col][i]});
      r.passivity.outputs.push_back({"Y", static_cast<int>(i) * rank + b, sl_cols[col][i]});
      r.passivity_christoffel.outputs.push_back({"Y", static_cast<int>(i) * rank + b, cf_cols[col][i]});
    }
  return r;
}

}  // namespace gendyn::sym
