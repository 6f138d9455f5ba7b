// Every shipped model's generated kernels against the independent numeric reference
// (tests/reference/numeric_rnea.*), at many random states. The generator derives its kernels
// symbolically; the reference runs the textbook Newton–Euler recursion numerically, so
// agreement to rounding level checks both.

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

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
namespace ref = gendyn_test::ref;

constexpr int kStates = 250;
constexpr std::uint64_t kSeed = 0x67656e64796eULL;  // "gendyn"
constexpr double kTol = 1e-9;                       // max|a-b| / max(1, max|b|)
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::string describe(const VectorXd& q, const VectorXd& qd, const VectorXd& qdd,
                     const Vector3d& base_acc, const Vector3d& f, const Vector3d& m) {
  const Eigen::IOFormat row(Eigen::FullPrecision, Eigen::DontAlignCols, ", ", ", ", "", "", "[",
                            "]");
  std::ostringstream os;
  os << "q=" << q.transpose().format(row) << " qd=" << qd.transpose().format(row)
     << " qdd=" << qdd.transpose().format(row) << " base_acc=" << base_acc.transpose().format(row)
     << " f_ext=" << f.transpose().format(row) << " m_ext=" << m.transpose().format(row);
  return os.str();
}

// Largest error seen for one compared quantity, and where.
struct ErrorStat {
  std::string name;
  double max = 0.0;
  int count = 0;
  std::string worst_state;
};

class Stats {
 public:
  // `state` is only rendered when it becomes the worst, to keep the loop cheap.
  template <class Describe>
  void add(const std::string& name, double err, const Describe& state) {
    auto it = std::find_if(stats_.begin(), stats_.end(),
                           [&](const ErrorStat& s) { return s.name == name; });
    if (it == stats_.end()) {
      stats_.push_back({name, 0.0, 0, {}});
      it = stats_.end() - 1;
    }
    ++it->count;
    if (std::isnan(err)) err = std::numeric_limits<double>::infinity();  // NaN must not hide
    if (err > it->max || it->count == 1) {
      it->max = err;
      it->worst_state = state();
    }
  }
  const std::vector<ErrorStat>& all() const { return stats_; }

 private:
  std::vector<ErrorStat> stats_;
};

// Calls the generated `dynamics` and returns its four outputs; buffers start as NaN so an output
// the kernel forgets to write fails the comparison.
struct DynamicsOut {
  MatrixXd m;
  VectorXd v, g, f;
};

DynamicsOut call_dynamics(const gendyn_test::KernelTable& kt, const VectorXd& q, const VectorXd& qd,
                          const Vector3d& base_acc, const Vector3d& f_ext, const Vector3d& m_ext) {
  const auto n = static_cast<std::size_t>(kt.dof);
  std::vector<double> m(n * n, kNan), v(n, kNan), g(n, kNan), f(n, kNan);
  kt.dynamics(q.data(), qd.data(), base_acc.data(), f_ext.data(), m_ext.data(), m.data(), v.data(),
              g.data(), f.data());
  return {ref::from_row_major(m.data(), kt.dof, kt.dof), Eigen::Map<VectorXd>(v.data(), kt.dof),
          Eigen::Map<VectorXd>(g.data(), kt.dof), Eigen::Map<VectorXd>(f.data(), kt.dof)};
}

}  // namespace

TEST_CASE("generated kernels agree with the numeric Newton-Euler reference",
          "[kernels][reference]") {
  const auto& models = gendyn_test::all_models();
  REQUIRE_FALSE(models.empty());
  for (const auto& kt : models) {
    DYNAMIC_SECTION("model " << kt.name) {
      REQUIRE(kt.transforms != nullptr);
      REQUIRE(kt.dynamics != nullptr);
      REQUIRE(kt.inverse_dynamics != nullptr);
      REQUIRE(kt.mass_matrix != nullptr);
      REQUIRE(kt.gravity != nullptr);
      const gendyn::model::RobotModel model = gendyn::model::load_model(kt.yaml_path);
      const ref::RefArm arm(model);
      REQUIRE(kt.dof == arm.dof);
      REQUIRE(kt.frames == arm.dof + 1);

      const int n = arm.dof;
      const auto un = static_cast<std::size_t>(n);
      const VectorXd zero_n = VectorXd::Zero(n);
      const Vector3d zero3 = Vector3d::Zero();
      ref::StateSampler sampler(arm, kSeed);
      Stats stats;

      for (int s = 0; s < kStates; ++s) {
        const VectorXd q = sampler.q(), qd = sampler.qd(), qdd = sampler.qdd();
        const Vector3d base_acc = sampler.vec3(3.0), f_ext = sampler.vec3(3.0),
                       m_ext = sampler.vec3(3.0);
        const auto state = [&] { return describe(q, qd, qdd, base_acc, f_ext, m_ext); };

        // Reference pieces at this state.
        const MatrixXd m_ref = ref::mass_matrix(arm, q);
        const VectorXd g_ref = ref::gravity(arm, q);
        const VectorXd v_ref = ref::coriolis(arm, q, qd);
        const VectorXd fric_ref = ref::friction(arm, qd);
        const VectorXd wrench_ref = ref::wrench_term(arm, q, f_ext, m_ext);
        const VectorXd base_ref = ref::base_acc_term(arm, q, base_acc);

        {  // inverse_dynamics
          std::vector<double> tau(un, kNan);
          kt.inverse_dynamics(q.data(), qd.data(), qdd.data(), tau.data());
          stats.add("tau",
                    ref::rel_error(Eigen::Map<VectorXd>(tau.data(), n),
                                   ref::inverse_dynamics(arm, q, qd, qdd)),
                    state);
        }
        if (kt.has("bias")) {  // the bias: V + G + friction, the reference's tau at qdd = 0
          std::vector<double> h(un, kNan);
          kt["bias"](q.data(), qd.data(), h.data());
          stats.add("bias", ref::rel_error(Eigen::Map<VectorXd>(h.data(), n), ref::inverse_dynamics(arm, q, qd, zero_n)), state);
        }
        {  // mass_matrix
          std::vector<double> m(un * un, kNan);
          kt.mass_matrix(q.data(), m.data());
          stats.add("M", ref::rel_error(ref::from_row_major(m.data(), n, n), m_ref), state);
        }
        {  // gravity
          std::vector<double> g(un, kNan);
          kt.gravity(q.data(), g.data());
          stats.add("G", ref::rel_error(Eigen::Map<VectorXd>(g.data(), n), g_ref), state);
        }
        {  // transforms
          std::vector<double> t(un * 16 + 16, kNan);
          kt.transforms(q.data(), t.data());
          const auto t_gen = ref::transforms_from_buffer(t.data(), kt.frames);
          const auto t_ref = ref::transforms(arm, q);
          double err = 0.0;
          for (std::size_t k = 0; k < t_ref.size(); ++k)
            err = std::max(err, ref::rel_error(t_gen[k], t_ref[k]));
          stats.add("T", err, state);
        }
        // dynamics, (a) friction only: F = friction(qd); M, V, G must also match.
        {
          const DynamicsOut d = call_dynamics(kt, q, qd, zero3, zero3, zero3);
          stats.add("M(dyn)", ref::rel_error(d.m, m_ref), state);
          stats.add("G(dyn)", ref::rel_error(d.g, g_ref), state);
          stats.add("V", ref::rel_error(d.v, v_ref), state);
          stats.add("F(friction)", ref::rel_error(d.f, fric_ref), state);
        }
        // (b) tool wrench only, at rest: F = J^T [f; m], V = 0.
        {
          const DynamicsOut d = call_dynamics(kt, q, zero_n, zero3, f_ext, m_ext);
          stats.add("V(rest)", ref::rel_error(d.v, zero_n), state);
          stats.add("F(wrench)", ref::rel_error(d.f, wrench_ref), state);
          stats.add("M(dyn)", ref::rel_error(d.m, m_ref), state);
          stats.add("G(dyn)", ref::rel_error(d.g, g_ref), state);
        }
        // (c) base acceleration only, at rest.
        {
          const DynamicsOut d = call_dynamics(kt, q, zero_n, base_acc, zero3, zero3);
          stats.add("F(base_acc)", ref::rel_error(d.f, base_ref), state);
          stats.add("V(rest)", ref::rel_error(d.v, zero_n), state);
        }
        // (d) everything at once: the parts must superpose.
        {
          const DynamicsOut d = call_dynamics(kt, q, qd, base_acc, f_ext, m_ext);
          stats.add("F(all)", ref::rel_error(d.f, fric_ref + wrench_ref + base_ref), state);
          stats.add("V", ref::rel_error(d.v, v_ref), state);
          stats.add("M(dyn)", ref::rel_error(d.m, m_ref), state);
          stats.add("G(dyn)", ref::rel_error(d.g, g_ref), state);
        }
      }

      std::ostringstream summary;
      summary << "[kernels vs reference] " << kt.name << " (dof " << n << ", " << kStates
              << " states): max rel err";
      double overall = 0.0;
      for (const auto& st : stats.all()) {
        summary << ' ' << st.name << '=' << st.max;
        overall = std::max(overall, st.max);
      }
      summary << " | overall=" << overall << " (tol " << kTol << ")";
      std::cout << summary.str() << std::endl;

      for (const auto& st : stats.all()) {
        INFO(kt.name << ": " << st.name << " worst at " << st.worst_state);
        CHECK(st.max <= kTol);
      }
    }
  }
}
