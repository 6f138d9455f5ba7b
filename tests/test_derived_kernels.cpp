// The kernels beyond M, V, G, F, checked at random states of every shipped model against
// quantities they do not share a derivation with: Jacobians against finite differences of the
// generated transforms, J̇ along a trajectory, the Coriolis matrix against the numeric reference's
// V and against Ṁ (skew-symmetry of Ṁ − 2C), forward dynamics against the numeric reference's
// inverse dynamics (both formulations: the emitted one and the articulated-body one it was
// compared with), and every derivative kernel against finite differences of the kernel it
// differentiates.

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "gendyn/model/load.hpp"
#include "gendyn/passes/pipeline.hpp"
#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/lower.hpp"
#include "reference/numeric_rnea.hpp"
#include "support/kernel_table.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
namespace ref = gendyn_test::ref;

constexpr int kStates = 60;
constexpr std::uint64_t kSeed = 0x6465726976ULL;  // "deriv"
constexpr double kStep = 1e-6;   // central differences: error ~ h² + ε/h
constexpr double kFdTol = 1e-6;  // relative (ref::rel_error) for finite-difference checks
constexpr double kTol = 1e-9;    // relative, for identities that hold to rounding
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

struct Gen {
  const gendyn_test::KernelTable& kt;
  int n() const { return kt.dof; }
  std::vector<double> buf(int size) const { return std::vector<double>(static_cast<std::size_t>(size), kNan); }
  Matrix4d tool(const VectorXd& q) const {
    auto t = buf(16 * kt.frames);
    kt.transforms(q.data(), t.data());
    return ref::transforms_from_buffer(t.data(), kt.frames).back();
  }
  MatrixXd jacobian(const VectorXd& q, bool in_tool = false) const {
    auto j = buf(6 * n());
    kt[in_tool ? "jacobian_tool" : "jacobian"](q.data(), j.data());
    return ref::from_row_major(j.data(), 6, n());
  }
  MatrixXd mass(const VectorXd& q) const {
    auto m = buf(n() * n());
    kt.mass_matrix(q.data(), m.data());
    return ref::from_row_major(m.data(), n(), n());
  }
  MatrixXd coriolis(const VectorXd& q, const VectorXd& qd) const {
    auto c = buf(n() * n());
    kt["coriolis"](q.data(), qd.data(), c.data());
    return ref::from_row_major(c.data(), n(), n());
  }
  VectorXd id(const VectorXd& q, const VectorXd& qd, const VectorXd& qdd) const {
    VectorXd tau = VectorXd::Constant(n(), kNan);
    kt.inverse_dynamics(q.data(), qd.data(), qdd.data(), tau.data());
    return tau;
  }
  VectorXd fd(const VectorXd& q, const VectorXd& qd, const VectorXd& tau) const {
    VectorXd qdd = VectorXd::Constant(n(), kNan);
    kt["forward_dynamics"](q.data(), qd.data(), tau.data(), qdd.data());
    return qdd;
  }
};

// Joint velocities at least `gap` away from every friction kink (0 and the band edges), so that
// a central difference in q̇ never straddles one.
VectorXd smooth_qd(const ref::RefArm& arm, ref::StateSampler& s, double gap) {
  for (;;) {
    VectorXd qd = s.qd();
    bool ok = true;
    for (int i = 0; i < arm.dof; ++i) {
      const ref::RefFriction& f = arm.joints[static_cast<std::size_t>(i)].friction;
      double x = std::abs(qd(i));
      if (f.present && (x < gap || (f.has_band && std::abs(x - f.band_velocity) < gap))) ok = false;
    }
    if (ok) return qd;
  }
}

}  // namespace

TEST_CASE("Jacobian kernels match finite differences of the transform list", "[kernels][jacobian]") {
  for (const auto& table : gendyn_test::all_models()) {
    DYNAMIC_SECTION("model " << table.name) {
      REQUIRE(table.has("jacobian"));
      const auto model = gendyn::model::load_model(table.yaml_path);
      const ref::RefArm arm(model);
      const Gen gen{table};
      const int n = arm.dof;
      ref::StateSampler sampler(arm, kSeed);
      double worst_j = 0, worst_tool = 0, worst_jd = 0, worst_jdqd = 0;
      for (int s = 0; s < kStates; ++s) {
        const VectorXd q = sampler.q(), qd = sampler.qd();
        const MatrixXd J = gen.jacobian(q);
        // Column i: d p_tool / d q_i and the angular velocity of R_tool for q̇ = e_i.
        MatrixXd J_fd(6, n);
        for (int i = 0; i < n; ++i) {
          const VectorXd e = VectorXd::Unit(n, i) * kStep;
          const Matrix4d tp = gen.tool(q + e), tm = gen.tool(q - e), t0 = gen.tool(q);
          J_fd.block<3, 1>(0, i) = (tp.block<3, 1>(0, 3) - tm.block<3, 1>(0, 3)) / (2 * kStep);
          const Matrix3d w = (tp.topLeftCorner<3, 3>() - tm.topLeftCorner<3, 3>()) / (2 * kStep) *
                             t0.topLeftCorner<3, 3>().transpose();
          J_fd.block<3, 1>(3, i) = Vector3d(w(2, 1) - w(1, 2), w(0, 2) - w(2, 0), w(1, 0) - w(0, 1)) / 2;
        }
        worst_j = std::max(worst_j, ref::rel_error(J, J_fd));
        // Every frame's origin (link frames, the tool): frame_jacobians against differences of transforms()[k].
        std::vector<double> fj(static_cast<std::size_t>(table.frames * 6 * n), kNan), tp(static_cast<std::size_t>(16 * table.frames)), tm(tp), t0(tp);
        table["frame_jacobians"](q.data(), fj.data());
        std::vector<double> fl(fj.size(), kNan);
        table["frame_jacobians_local"](q.data(), fl.data());
        table.transforms(q.data(), t0.data());
        const auto T0 = ref::transforms_from_buffer(t0.data(), table.frames);
        for (int k = 0; k < table.frames; ++k) {
          MatrixXd Jk_fd(6, n);
          for (int i = 0; i < n; ++i) {
            const VectorXd e = VectorXd::Unit(n, i) * kStep;
            table.transforms(VectorXd(q + e).data(), tp.data());
            table.transforms(VectorXd(q - e).data(), tm.data());
            const Matrix4d a = ref::transforms_from_buffer(tp.data(), table.frames)[static_cast<std::size_t>(k)];
            const Matrix4d b = ref::transforms_from_buffer(tm.data(), table.frames)[static_cast<std::size_t>(k)];
            Jk_fd.block<3, 1>(0, i) = (a.block<3, 1>(0, 3) - b.block<3, 1>(0, 3)) / (2 * kStep);
            const Matrix3d w = (a.topLeftCorner<3, 3>() - b.topLeftCorner<3, 3>()) / (2 * kStep) *
                               T0[static_cast<std::size_t>(k)].topLeftCorner<3, 3>().transpose();
            Jk_fd.block<3, 1>(3, i) = Vector3d(w(2, 1) - w(1, 2), w(0, 2) - w(2, 0), w(1, 0) - w(0, 1)) / 2;
          }
          worst_j = std::max(worst_j, ref::rel_error(ref::from_row_major(fj.data() + 6 * n * k, 6, n), Jk_fd));
          // In frame k's own axes: the differences rotated by R_kᵀ.
          const Matrix3d Rk_t = T0[static_cast<std::size_t>(k)].topLeftCorner<3, 3>().transpose();
          MatrixXd Jk_local(6, n);
          Jk_local.topRows(3) = Rk_t * Jk_fd.topRows(3);
          Jk_local.bottomRows(3) = Rk_t * Jk_fd.bottomRows(3);
          worst_j = std::max(worst_j, ref::rel_error(ref::from_row_major(fl.data() + 6 * n * k, 6, n), Jk_local));
        }
        // Tool-frame Jacobian = blockdiag(Rᵀ, Rᵀ) J.
        const Matrix3d Rt = gen.tool(q).topLeftCorner<3, 3>().transpose();
        MatrixXd J_tool(6, n);
        J_tool.topRows(3) = Rt * J.topRows(3);
        J_tool.bottomRows(3) = Rt * J.bottomRows(3);
        worst_tool = std::max(worst_tool, ref::rel_error(gen.jacobian(q, true), J_tool));
        // J̇ along the trajectory q + t q̇, and J̇ q̇.
        std::vector<double> jd(static_cast<std::size_t>(6 * n), kNan), jdqd(6, kNan);
        table["jacobian_dot"](q.data(), qd.data(), jd.data(), jdqd.data());
        const MatrixXd Jd = ref::from_row_major(jd.data(), 6, n);
        const MatrixXd Jd_fd = (gen.jacobian(q + kStep * qd) - gen.jacobian(q - kStep * qd)) / (2 * kStep);
        worst_jd = std::max(worst_jd, ref::rel_error(Jd, Jd_fd));
        worst_jdqd = std::max(worst_jdqd, ref::rel_error(Eigen::Map<const VectorXd>(jdqd.data(), 6), Jd_fd * qd));
      }
      INFO("worst J " << worst_j << ", J_tool " << worst_tool << ", Jd " << worst_jd << ", Jd qd " << worst_jdqd);
      CHECK(worst_j < kFdTol);
      CHECK(worst_tool < kTol);
      CHECK(worst_jd < kFdTol);
      CHECK(worst_jdqd < kFdTol);
    }
  }
}

TEST_CASE("Coriolis matrix: V = C qd and Mdot - 2C is skew-symmetric", "[kernels][coriolis]") {
  for (const auto& table : gendyn_test::all_models()) {
    DYNAMIC_SECTION("model " << table.name) {
      REQUIRE(table.has("coriolis"));
      const auto model = gendyn::model::load_model(table.yaml_path);
      const ref::RefArm arm(model);
      const Gen gen{table};
      ref::StateSampler sampler(arm, kSeed + 1);
      double worst_v = 0, worst_skew = 0, worst_lin = 0;
      for (int s = 0; s < kStates; ++s) {
        const VectorXd q = sampler.q(), qd = sampler.qd(), qd2 = sampler.qd();
        const MatrixXd C = gen.coriolis(q, qd);
        // The independent numeric Newton–Euler's V.
        worst_v = std::max(worst_v, ref::rel_error(C * qd, ref::coriolis(arm, q, qd)));
        const MatrixXd Md = (gen.mass(q + kStep * qd) - gen.mass(q - kStep * qd)) / (2 * kStep);
        const MatrixXd N = Md - 2 * C;
        worst_skew = std::max(worst_skew, ref::rel_error(N + N.transpose(), MatrixXd::Zero(arm.dof, arm.dof)) /
                                              std::max(1.0, Md.cwiseAbs().maxCoeff()));
        // C is linear in q̇ (it must not be a matrix that merely satisfies C q̇ = V at one q̇).
        worst_lin = std::max(worst_lin, ref::rel_error(gen.coriolis(q, qd + qd2), C + gen.coriolis(q, qd2)));
      }
      INFO("worst V " << worst_v << ", skew " << worst_skew << ", linearity " << worst_lin);
      CHECK(worst_v < kTol);
      CHECK(worst_skew < kFdTol);
      CHECK(worst_lin < kTol);
    }
  }
}

TEST_CASE("Forward dynamics inverts the reference inverse dynamics", "[kernels][forward_dynamics]") {
  for (const auto& table : gendyn_test::all_models()) {
    DYNAMIC_SECTION("model " << table.name) {
      REQUIRE(table.has("forward_dynamics"));
      const auto model = gendyn::model::load_model(table.yaml_path);
      const ref::RefArm arm(model);
      const Gen gen{table};
      ref::StateSampler sampler(arm, kSeed + 2);
      double worst = 0, worst_minv = 0;
      for (int s = 0; s < kStates; ++s) {
        const VectorXd q = sampler.q(), qd = sampler.qd(), qdd = sampler.qdd();
        const VectorXd tau = ref::inverse_dynamics(arm, q, qd, qdd);
        worst = std::max(worst, ref::rel_error(gen.fd(q, qd, tau), qdd));
        // The derivative kernel's own q̈ and M⁻¹.
        const int n = arm.dof;
        std::vector<double> qdd2(static_cast<std::size_t>(n), kNan), a(static_cast<std::size_t>(n * n), kNan), b(a), minv(a);
        table["forward_dynamics_derivatives"](q.data(), qd.data(), tau.data(), qdd2.data(), a.data(), b.data(), minv.data());
        worst = std::max(worst, ref::rel_error(Eigen::Map<const VectorXd>(qdd2.data(), n), qdd));
        const MatrixXd Minv = ref::from_row_major(minv.data(), n, n);
        worst_minv = std::max(worst_minv, ref::rel_error(Minv * ref::mass_matrix(arm, q), MatrixXd::Identity(n, n)));
      }
      INFO("worst qdd " << worst << ", Minv M - I " << worst_minv);
      CHECK(worst < kTol);
      CHECK(worst_minv < kTol);
    }
  }
}

TEST_CASE("Derivative kernels match finite differences", "[kernels][derivatives]") {
  for (const auto& table : gendyn_test::all_models()) {
    DYNAMIC_SECTION("model " << table.name) {
      REQUIRE(table.has("inverse_dynamics_derivatives"));
      REQUIRE(table.has("forward_dynamics_derivatives"));
      const auto model = gendyn::model::load_model(table.yaml_path);
      const ref::RefArm arm(model);
      const Gen gen{table};
      const int n = arm.dof;
      ref::StateSampler sampler(arm, kSeed + 3);
      double w_tq = 0, w_tqd = 0, w_aq = 0, w_aqd = 0;
      for (int s = 0; s < kStates; ++s) {
        const VectorXd q = sampler.q(), qd = smooth_qd(arm, sampler, 1e-3), qdd = sampler.qdd();
        std::vector<double> a(static_cast<std::size_t>(n * n), kNan), b(a);
        table["inverse_dynamics_derivatives"](q.data(), qd.data(), qdd.data(), a.data(), b.data());
        const MatrixXd dtau_dq = ref::from_row_major(a.data(), n, n), dtau_dqd = ref::from_row_major(b.data(), n, n);
        const VectorXd tau = gen.id(q, qd, qdd);
        std::vector<double> qdd_out(static_cast<std::size_t>(n), kNan), c(a), e(a), minv(a);
        table["forward_dynamics_derivatives"](q.data(), qd.data(), tau.data(), qdd_out.data(), c.data(), e.data(), minv.data());
        const MatrixXd dqdd_dq = ref::from_row_major(c.data(), n, n), dqdd_dqd = ref::from_row_major(e.data(), n, n);
        MatrixXd fq(n, n), fqd(n, n), gq(n, n), gqd(n, n);
        for (int j = 0; j < n; ++j) {
          const VectorXd h = VectorXd::Unit(n, j) * kStep;
          fq.col(j) = (gen.id(q + h, qd, qdd) - gen.id(q - h, qd, qdd)) / (2 * kStep);
          fqd.col(j) = (gen.id(q, qd + h, qdd) - gen.id(q, qd - h, qdd)) / (2 * kStep);
          gq.col(j) = (gen.fd(q + h, qd, tau) - gen.fd(q - h, qd, tau)) / (2 * kStep);
          gqd.col(j) = (gen.fd(q, qd + h, tau) - gen.fd(q, qd - h, tau)) / (2 * kStep);
        }
        w_tq = std::max(w_tq, ref::rel_error(dtau_dq, fq));
        w_tqd = std::max(w_tqd, ref::rel_error(dtau_dqd, fqd));
        w_aq = std::max(w_aq, ref::rel_error(dqdd_dq, gq));
        w_aqd = std::max(w_aqd, ref::rel_error(dqdd_dqd, gqd));
      }
      INFO("worst dtau/dq " << w_tq << ", dtau/dqd " << w_tqd << ", dqdd/dq " << w_aq << ", dqdd/dqd " << w_aqd);
      CHECK(w_tq < kFdTol);
      CHECK(w_tqd < kFdTol);
      CHECK(w_aq < kFdTol);
      CHECK(w_aqd < kFdTol);
    }
  }
}

TEST_CASE("the articulated-body forward dynamics (the formulation not chosen) inverts the reference too",
          "[kernels][forward_dynamics][aba]") {
  for (const auto& table : gendyn_test::all_models()) {
    DYNAMIC_SECTION("model " << table.name) {
      const auto model = gendyn::model::load_model(table.yaml_path);
      const ref::RefArm arm(model);
      for (bool regroup : {false, true}) {
        gendyn::sym::DeriveOptions opt;
        opt.regroup = regroup;
        const gendyn::sym::Derivation d = gendyn::sym::derive(model, opt);
        const gendyn::kernels::KernelSet ks = gendyn::sym::lower(d);
        const gendyn::ir::Kernel& lowered = ks["forward_dynamics_aba"];
        REQUIRE(lowered.name == "forward_dynamics_aba");
        const gendyn::ir::Kernel optimised =
            gendyn::passes::run_pipeline(lowered, gendyn::passes::parse_pipeline(gendyn::passes::kDefaultPipeline));
        std::map<std::string, double> params(d.params.begin(), d.params.end());
        ref::StateSampler sampler(arm, kSeed + 4);
        double worst = 0;
        for (int s = 0; s < kStates; ++s) {
          const VectorXd q = sampler.q(), qd = sampler.qd(), qdd = sampler.qdd();
          const VectorXd tau = ref::inverse_dynamics(arm, q, qd, qdd);
          auto value = [&](const gendyn::ir::Input& in) {
            const auto i = static_cast<Eigen::Index>(in.index);
            switch (in.kind) {
              case gendyn::ir::InputKind::kQ: return q(i);
              case gendyn::ir::InputKind::kQd: return qd(i);
              case gendyn::ir::InputKind::kTau: return tau(i);
              case gendyn::ir::InputKind::kParam: return params.at(in.name);
              default: return kNan;
            }
          };
          for (const gendyn::ir::Kernel* k : {&lowered, &optimised}) {
            const std::vector<double> out = gendyn::ir::evaluate(*k, value);
            worst = std::max(worst, ref::rel_error(Eigen::Map<const VectorXd>(out.data(), arm.dof), qdd));
          }
        }
        INFO("regroup " << regroup << ": worst qdd " << worst);
        CHECK(worst < kTol);
      }
    }
  }
}

TEST_CASE("closed-form IK: every shipped model named in the issue has one, and its candidates hold the true configuration",
          "[kernels][ik]") {
  // Checked against the reference's own forward kinematics (tests/reference), not the generated
  // transforms: at random configurations within the limits, the pose is the target; one candidate
  // must be that configuration (revolute joints modulo whole turns), and every candidate that
  // reaches the target must reach it exactly (the others are spurious or clamped).
  const std::set<std::string> required = {"report_rrr", "report_rrp_parallel", "report_rrp_perpendicular", "scara_ts80",
                                          "crs_arm", "crs_arm_heavy", "puma3_simplified", "ur3", "one_link_motor"};
  for (const auto& table : gendyn_test::all_models()) {
    DYNAMIC_SECTION("model " << table.name) {
      if (required.count(table.name)) REQUIRE(table.has("inverse_kinematics"));
      if (!table.has("inverse_kinematics")) continue;
      const auto model = gendyn::model::load_model(table.yaml_path);
      const ref::RefArm arm(model);
      const int n = arm.dof;
      ref::StateSampler sampler(arm, kSeed);
      int found = 0, reaching = 0;
      const int states = 200;
      for (int s = 0; s < states; ++s) {
        const VectorXd truth = sampler.q();
        const Matrix4d pose = ref::transforms(arm, truth).back();
        double target[16];
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) target[r * 4 + c] = pose(r, c);
        std::vector<double> sol(static_cast<std::size_t>(table.ik_solutions * n), kNan),
            reach(static_cast<std::size_t>(table.ik_solutions), kNan);
        table["inverse_kinematics"](target, sol.data(), reach.data());
        bool hit = false;
        for (int k = 0; k < table.ik_solutions; ++k) {
          const VectorXd q = Eigen::Map<const VectorXd>(sol.data() + k * n, n);
          REQUIRE(q.allFinite());
          const Matrix4d reached = ref::transforms(arm, q).back();
          const double pos_err = (reached.block<3, 1>(0, 3) - pose.block<3, 1>(0, 3)).norm();
          const double rot_err = table.ik_position_only ? 0.0 : (reached.block<3, 3>(0, 0) - pose.block<3, 3>(0, 0)).cwiseAbs().maxCoeff();
          if (std::max(pos_err, rot_err) < 1e-6) {
            ++reaching;
            CHECK(std::max(pos_err, rot_err) < 1e-9);
            CHECK(reach[static_cast<std::size_t>(k)] > -1e-9);  // a branch that reaches says so
          }
          double d = 0;
          for (int j = 0; j < n; ++j) {
            double e = q(j) - truth(j);
            if (!table.prismatic[j]) e = std::remainder(e, 2 * M_PI);
            d = std::max(d, std::abs(e));
          }
          if (d < 1e-7) {
            hit = true;
            CHECK(reach[static_cast<std::size_t>(k)] > -1e-9);
          }
        }
        found += hit;
      }
      INFO(found << " of " << states << " configurations recovered, " << reaching << " reaching candidates");
      // Only a (measure-zero) singular configuration may be missed by the closed form itself.
      CHECK(found >= states - 2);
    }
  }
}
