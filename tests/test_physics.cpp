// Physical laws every generated model must obey, at many random states: a symmetric positive
// definite mass matrix, gravity as the gradient of potential energy, the power balance of the
// Coriolis terms (skew-symmetry of Mdot - 2C), kinetic energy, virtual work of tool wrenches and
// base accelerations, and rigid-body transforms.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "gendyn/model/load.hpp"
#include "reference/numeric_rnea.hpp"
#include "support/kernel_table.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
namespace ref = gendyn_test::ref;

constexpr int kStates = 200;
constexpr std::uint64_t kSeed = 0x70687973ULL;  // "phys"
constexpr double kFdStep = 1e-5;                // central differences: error ~ h^2 + eps/h
constexpr double kFdTol = 1e-6;                 // for finite-difference comparisons
constexpr double kExactTol = 1e-9;              // for identities that hold to rounding
constexpr double kRigidTol = 1e-12;             // orthonormality, det, symmetry
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

Vector3d vee(const Matrix3d& s) { return {s(2, 1), s(0, 2), s(1, 0)}; }

// Hand-written Cholesky and Jacobi eigenvalues: Eigen's LLT, SVD and SelfAdjointEigenSolver trip
// a GCC 12 -Wmaybe-uninitialized false positive inside Eigen at -O2 (unless Eigen is -isystem).

// Cholesky–Banachiewicz; fails at the first pivot that is not positive (or NaN).
bool cholesky_succeeds(const MatrixXd& a) {
  const Eigen::Index n = a.rows();
  MatrixXd l = MatrixXd::Zero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    double pivot = a(j, j);
    for (Eigen::Index k = 0; k < j; ++k) pivot -= l(j, k) * l(j, k);
    if (!(pivot > 0.0)) return false;
    l(j, j) = std::sqrt(pivot);
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double s = a(i, j);
      for (Eigen::Index k = 0; k < j; ++k) s -= l(i, k) * l(j, k);
      l(i, j) = s / l(j, j);
    }
  }
  return true;
}

// Smallest eigenvalue of a symmetric matrix by cyclic Jacobi rotations.
double min_eigenvalue(MatrixXd a) {
  const Eigen::Index n = a.rows();
  for (int sweep = 0; sweep < 100; ++sweep) {
    double off = 0.0, total = 0.0;
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) {
        total += a(i, j) * a(i, j);
        if (i != j) off += a(i, j) * a(i, j);
      }
    if (!(off > 1e-30 * total)) break;  // also stops on NaN
    for (Eigen::Index p = 0; p < n; ++p)
      for (Eigen::Index q = p + 1; q < n; ++q) {
        if (a(p, q) == 0.0) continue;
        // Rotation in the (p, q) plane that zeroes a(p, q).
        const double theta = (a(q, q) - a(p, p)) / (2.0 * a(p, q));
        const double t =
            (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (Eigen::Index k = 0; k < n; ++k) {
          const double akp = a(k, p), akq = a(k, q);
          a(k, p) = c * akp - s * akq;
          a(k, q) = s * akp + c * akq;
        }
        for (Eigen::Index k = 0; k < n; ++k) {
          const double apk = a(p, k), aqk = a(q, k);
          a(p, k) = c * apk - s * aqk;
          a(q, k) = s * apk + c * aqk;
        }
      }
  }
  double m = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) m = std::min(m, a(i, i));
  for (Eigen::Index i = 0; i < n; ++i)
    if (std::isnan(a(i, i))) return std::numeric_limits<double>::quiet_NaN();
  return m;
}

// Thin wrappers over the generated kernels (row-major buffers, NaN-initialised).
struct Kernels {
  const gendyn_test::KernelTable& kt;

  MatrixXd mass(const VectorXd& q) const {
    std::vector<double> m(static_cast<std::size_t>(kt.dof * kt.dof), kNan);
    kt.mass_matrix(q.data(), m.data());
    return ref::from_row_major(m.data(), kt.dof, kt.dof);
  }
  VectorXd gravity(const VectorXd& q) const {
    VectorXd g = VectorXd::Constant(kt.dof, kNan);
    kt.gravity(q.data(), g.data());
    return g;
  }
  // V and F from `dynamics` with the given inputs.
  void dynamics(const VectorXd& q, const VectorXd& qd, const Vector3d& base_acc,
                const Vector3d& f_ext, const Vector3d& m_ext, VectorXd& v, VectorXd& f) const {
    std::vector<double> m(static_cast<std::size_t>(kt.dof * kt.dof), kNan);
    VectorXd g = VectorXd::Constant(kt.dof, kNan);
    v = VectorXd::Constant(kt.dof, kNan);
    f = VectorXd::Constant(kt.dof, kNan);
    kt.dynamics(q.data(), qd.data(), base_acc.data(), f_ext.data(), m_ext.data(), m.data(),
                v.data(), g.data(), f.data());
  }
  std::vector<Matrix4d> transforms(const VectorXd& q) const {
    std::vector<double> t(static_cast<std::size_t>(16 * kt.frames), kNan);
    kt.transforms(q.data(), t.data());
    return ref::transforms_from_buffer(t.data(), kt.frames);
  }
};

struct Worst {
  double max = 0.0;
  std::string where;
  void add(double err, const VectorXd& q, const VectorXd& qd) {
    if (std::isnan(err)) err = std::numeric_limits<double>::infinity();
    if (err > max || where.empty()) {
      max = err;
      std::ostringstream os;
      const Eigen::IOFormat row(Eigen::FullPrecision, Eigen::DontAlignCols, ", ", ", ", "", "", "[",
                                "]");
      os << "q=" << q.transpose().format(row) << " qd=" << qd.transpose().format(row);
      where = os.str();
    }
  }
};

}  // namespace

TEST_CASE("generated kernels obey rigid-body physics", "[kernels][physics]") {
  const auto& models = gendyn_test::all_models();
  REQUIRE_FALSE(models.empty());
  for (const auto& table : models) {
    DYNAMIC_SECTION("model " << table.name) {
      REQUIRE(table.transforms != nullptr);
      REQUIRE(table.dynamics != nullptr);
      REQUIRE(table.mass_matrix != nullptr);
      REQUIRE(table.gravity != nullptr);
      const gendyn::model::RobotModel model = gendyn::model::load_model(table.yaml_path);
      const ref::RefArm arm(model);
      REQUIRE(table.dof == arm.dof);
      REQUIRE(table.frames == arm.dof + 1);
      const Kernels gen{table};
      const int n = arm.dof;
      const Vector3d zero3 = Vector3d::Zero();
      const VectorXd zero_n = VectorXd::Zero(n);
      ref::StateSampler sampler(arm, kSeed);

      Worst symmetry, gravity_grad, power, kinetic, wrench_work, base_work, kinematics, orthonormal,
          det;
      double min_eig = std::numeric_limits<double>::infinity();
      int not_pd = 0;

      for (int s = 0; s < kStates; ++s) {
        const VectorXd q = sampler.q(), qd = sampler.qd();
        const Vector3d base_acc = sampler.vec3(3.0), f_ext = sampler.vec3(3.0),
                       m_ext = sampler.vec3(3.0);

        // M symmetric and positive definite.
        const MatrixXd m = gen.mass(q);
        symmetry.add(ref::rel_error(m, m.transpose()), q, qd);
        const MatrixXd m_sym = 0.5 * (m + m.transpose());
        const bool llt_ok = cholesky_succeeds(m_sym);
        const double eig = min_eigenvalue(m_sym);
        min_eig =
            std::min(min_eig, std::isnan(eig) ? -std::numeric_limits<double>::infinity() : eig);
        if (!llt_ok || !(eig > 0.0)) ++not_pd;

        // G = dP/dq of the reference potential energy; base-acceleration term = gradient of the
        // pseudo-potential of an inertial field -base_acc; tool wrench term = J^T w by virtual
        // work on the generated tool pose.
        ref::RefArm pseudo = arm;
        pseudo.gravity = -base_acc;
        const auto t_gen = gen.transforms(q);
        const Matrix3d r_tool = t_gen.back().topLeftCorner<3, 3>();
        const Vector3d f_base = r_tool * f_ext, m_base = r_tool * m_ext;
        VectorXd g_fd(n), base_fd(n), wrench_fd(n);
        for (int i = 0; i < n; ++i) {
          const VectorXd e = VectorXd::Unit(n, i) * kFdStep;
          g_fd(i) = (ref::potential_energy(arm, q + e) - ref::potential_energy(arm, q - e)) /
                    (2 * kFdStep);
          base_fd(i) =
              (ref::potential_energy(pseudo, q + e) - ref::potential_energy(pseudo, q - e)) /
              (2 * kFdStep);
          const Matrix4d dt =
              (gen.transforms(q + e).back() - gen.transforms(q - e).back()) / (2 * kFdStep);
          wrench_fd(i) = f_base.dot(dt.topRightCorner<3, 1>()) +
                         m_base.dot(vee(dt.topLeftCorner<3, 3>() * r_tool.transpose()));
        }
        gravity_grad.add(ref::rel_error(gen.gravity(q), g_fd), q, qd);
        VectorXd v, f;
        gen.dynamics(q, zero_n, base_acc, zero3, zero3, v, f);
        base_work.add(ref::rel_error(f, base_fd), q, qd);
        gen.dynamics(q, zero_n, zero3, f_ext, m_ext, v, f);
        wrench_work.add(ref::rel_error(f, wrench_fd), q, qd);

        // Power balance qd^T V = 1/2 qd^T Mdot qd, Mdot by central differences along qd.
        gen.dynamics(q, qd, zero3, zero3, zero3, v, f);
        const MatrixXd mdot =
            (gen.mass(q + kFdStep * qd) - gen.mass(q - kFdStep * qd)) / (2 * kFdStep);
        const double lhs = qd.dot(v), rhs = 0.5 * qd.dot(mdot * qd);
        power.add(std::abs(lhs - rhs) / std::max(1.0, std::abs(rhs)), q, qd);

        // Kinetic energy from independently propagated link velocities.
        const double ke = ref::kinetic_energy(arm, q, qd);
        kinetic.add(std::abs(0.5 * qd.dot(m * qd) - ke) / std::max(1.0, std::abs(ke)), q, qd);

        // Transforms: products of the reference's numeric DH matrices; rotations in SO(3).
        Matrix4d acc = Matrix4d::Identity();
        double kin_err = 0.0, orth_err = 0.0, det_err = 0.0;
        for (int i = 0; i <= n; ++i) {
          acc = acc * (i < n ? ref::joint_transform(arm, i, q(i)) : arm.tool);
          const Matrix4d& t = t_gen[static_cast<std::size_t>(i)];
          kin_err = std::max(kin_err, ref::rel_error(t, acc));
          const Matrix3d r = t.topLeftCorner<3, 3>();
          orth_err = std::max(orth_err, ref::rel_error(r.transpose() * r, Matrix3d::Identity()));
          det_err = std::max(det_err, std::abs(r.determinant() - 1.0));
          if (std::isnan(det_err)) det_err = std::numeric_limits<double>::infinity();
        }
        kinematics.add(kin_err, q, qd);
        orthonormal.add(orth_err, q, qd);
        det.add(det_err, q, qd);
      }

      std::cout << "[physics] " << table.name << " (dof " << n << ", " << kStates << " states):"
                << " asym=" << symmetry.max << " min_eig(M)=" << min_eig
                << " G-dP/dq=" << gravity_grad.max << " power=" << power.max
                << " KE=" << kinetic.max << " wrench=" << wrench_work.max
                << " base_acc=" << base_work.max << " T=" << kinematics.max
                << " RtR-I=" << orthonormal.max << " det-1=" << det.max << std::endl;

      const auto check = [&](const char* what, const Worst& w, double tol) {
        INFO(table.name << ": " << what << " = " << w.max << " (tol " << tol << ") worst at "
                        << w.where);
        CHECK(w.max <= tol);
      };
      check("M asymmetry", symmetry, kRigidTol);
      {
        INFO(table.name << ": M not positive definite at " << not_pd << " of " << kStates
                        << " states");
        CHECK(not_pd == 0);
        CHECK(min_eig > 0.0);
      }
      check("G vs dP/dq", gravity_grad, kFdTol);
      check("base_acc F vs gradient of pseudo-potential", base_work, kFdTol);
      check("wrench F vs virtual work", wrench_work, kFdTol);
      check("power balance qd'V - qd'Mdot qd/2", power, kFdTol);
      check("qd'M qd/2 vs kinetic energy", kinetic, kExactTol);
      check("transforms vs DH products", kinematics, kExactTol);
      check("rotation orthonormality", orthonormal, kRigidTol);
      check("rotation det - 1", det, kRigidTol);
    }
  }
}
