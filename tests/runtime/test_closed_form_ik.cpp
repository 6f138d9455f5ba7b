// Closed-form inverse kinematics derived by the generator, on every shipped model that has one:
// round trips FK(IK(x)) = x for every enumerated solution at random reachable poses, the true
// configuration among them, the classical number of solutions, the nearest one chosen, and
// unreachable, out-of-limits, singular and invalid targets reported (never NaN).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>

#include "alloc_count.hpp"
#include "crs_arm.hpp"
#include "crs_arm_heavy.hpp"
#include "one_link_motor.hpp"
#include "puma3_simplified.hpp"
#include "report_rrp_parallel.hpp"
#include "report_rrp_perpendicular.hpp"
#include "report_rrr.hpp"
#include "runtime/control/closed_form_ik.hpp"
#include "runtime/math/small_linalg.hpp"
#include "runtime/math/tool_kinematics.hpp"
#include "scara_ts80.hpp"
#include "ur3.hpp"

namespace {

using runtime::control::ClosedFormIk;
using runtime::control::ClosedFormStatus;
using runtime::control::IkTarget;

template <class Model>
using Vec = std::array<double, static_cast<std::size_t>(Model::kDof)>;

template <class Model>
Vec<Model> random_q(std::mt19937_64& rng) {
  Vec<Model> q;
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi), stroke(0.02, 0.12);
  for (std::size_t j = 0; j < q.size(); ++j) q[j] = Model::kPrismatic[j] ? stroke(rng) : angle(rng);
  return q;
}

template <class Model>
IkTarget pose_of(const Vec<Model>& q) {
  runtime::math::ToolKinematics<Model> kin;
  IkTarget t;
  kin.pose(q.data(), typename Model::Params{}, t.p, &t.R);
  return t;
}

// Joint-space distance with revolute joints compared modulo whole turns.
template <class Model>
double angle_distance(const Vec<Model>& a, const Vec<Model>& b) {
  double s = 0;
  for (std::size_t j = 0; j < a.size(); ++j) {
    double d = a[j] - b[j];
    if (!Model::kPrismatic[j]) d = std::remainder(d, 2 * std::numbers::pi);
    s += d * d;
  }
  return std::sqrt(s);
}

// `most`: the number of distinct solutions at a generic reachable pose, which every pose has when
// `always`; otherwise (UR3: the planar shoulder-elbow-wrist sub-chain of the other shoulder
// branch may not reach) some poses have fewer.
template <class Model>
void round_trips(const char* name, int most, bool always = true, typename ClosedFormIk<Model>::Options opt = {}) {
  INFO(name);
  ClosedFormIk<Model> ik(opt);
  std::mt19937_64 rng(42);
  int checked = 0, singular = 0, nearest_is_truth = 0, all_found = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Vec<Model> truth = random_q<Model>(rng);
    const IkTarget target = pose_of<Model>(truth);
    Vec<Model> start = truth;
    for (std::size_t j = 0; j < start.size(); ++j) start[j] += Model::kPrismatic[j] ? 1e-3 : 0.02;  // current: near the truth
    Vec<Model> q = start;
    const auto r = ik.solve(target, q);
    if (r.status == ClosedFormStatus::kSingular) {
      ++singular;
      continue;
    }
    REQUIRE(r.status == ClosedFormStatus::kOk);
    CHECK(r.residual < 1e-9);
    // The configuration the target came from is among the solutions, and the one chosen is the
    // nearest to the start (usually the truth itself; near a singularity another may be nearer).
    bool truth_found = false;
    for (const auto& s : ik.solutions()) {
      CHECK(ik.error(s, target) < 1e-8);
      truth_found = truth_found || angle_distance<Model>(s, truth) < 1e-6;
      CHECK(angle_distance<Model>(q, start) <= angle_distance<Model>(s, start) + 1e-12);
    }
    CHECK(truth_found);
    nearest_is_truth += angle_distance<Model>(q, truth) < 1e-6;
    if (always) {
      CHECK(r.solutions == most);
    } else {
      CHECK(r.solutions <= most);
    }
    all_found += r.solutions == most;
    ++checked;
  }
  CHECK(checked > 280);  // singular poses are rare at random
  CHECK(nearest_is_truth > checked * 9 / 10);
  CHECK(all_found > checked / 10);
  (void)singular;
}

}  // namespace

TEST_CASE("closed-form IK: every solution round-trips at random poses, with the classical count", "[ik][closed_form]") {
  // 3R elbow arms: waist ± 180° × elbow up/down; SCARA: elbow left/right; UR3: shoulder ×
  // wrist × elbow = 8; the 1-DOF arm: 1.
  round_trips<report_rrr::Kernels>("report_rrr", 4);
  round_trips<puma3_simplified::Kernels>("puma3_simplified", 4);
  round_trips<crs_arm::Kernels>("crs_arm", 4);
  round_trips<crs_arm_heavy::Kernels>("crs_arm_heavy", 4);
  round_trips<scara_ts80::Kernels>("scara_ts80", 2);
  round_trips<ur3::Kernels>("ur3", 8, false);
  round_trips<one_link_motor::Kernels>("one_link_motor", 1);
  // RRP: waist flip × the stroke's sign (4); within the stroke limits [0, 150 mm] the two with a
  // negative stroke go.
  round_trips<report_rrp_parallel::Kernels>("report_rrp_parallel", 4);
  round_trips<report_rrp_perpendicular::Kernels>("report_rrp_perpendicular", 4);
  ClosedFormIk<report_rrp_parallel::Kernels>::Options stroke;
  stroke.q_min[2] = 0.0;
  stroke.q_max[2] = 0.150;
  round_trips<report_rrp_parallel::Kernels>("report_rrp_parallel, stroke limits", 2, true, stroke);
  round_trips<report_rrp_perpendicular::Kernels>("report_rrp_perpendicular, stroke limits", 2, true, stroke);
}

TEST_CASE("closed-form IK: the solution nearest the current configuration is chosen", "[ik][closed_form]") {
  using Model = ur3::Kernels;
  ClosedFormIk<Model> ik;
  std::mt19937_64 rng(7);
  const Vec<Model> truth = random_q<Model>(rng);
  const IkTarget target = pose_of<Model>(truth);
  Vec<Model> q = truth;
  REQUIRE(ik.solve(target, q).status == ClosedFormStatus::kOk);
  REQUIRE(ik.solutions().size() == 8);
  const std::vector<Vec<Model>> all(ik.solutions().begin(), ik.solutions().end());
  // Starting next to each solution in turn picks that one, moved by whole turns toward the start.
  for (const auto& s : all) {
    Vec<Model> start = s;
    for (auto& v : start) v += 2 * std::numbers::pi + 0.01;
    REQUIRE(ik.solve(target, start).status == ClosedFormStatus::kOk);
    for (std::size_t j = 0; j < start.size(); ++j) CHECK(start[j] == Approx(s[j] + 2 * std::numbers::pi).margin(1e-7));
  }
}

TEST_CASE("closed-form IK: unreachable, out-of-limits, singular and invalid targets are errors", "[ik][closed_form]") {
  SECTION("outside the workspace") {
    using Model = report_rrr::Kernels;
    ClosedFormIk<Model> ik;
    IkTarget far;
    far.p = {2.0, 1.0, 0.5};  // the arm reaches 0.58 m
    Vec<Model> q{0.1, 0.2, 0.3};
    const Vec<Model> before = q;
    const auto r = ik.solve(far, q);
    CHECK(r.status == ClosedFormStatus::kUnreachable);
    CHECK(q == before);
    // So is a pose a 6-DOF arm can reach in position but not in that orientation... there is
    // none; a SCARA, though, cannot tilt its tool.
    using Scara = scara_ts80::Kernels;
    ClosedFormIk<Scara> sik;
    std::mt19937_64 rng(3);
    IkTarget tilted = pose_of<Scara>(random_q<Scara>(rng));
    const double c = std::cos(0.3), s = std::sin(0.3);  // rotate the target about x by 0.3 rad
    const auto R = tilted.R;
    for (int k = 0; k < 3; ++k) {
      tilted.R[3 + k] = c * R[3 + k] - s * R[6 + k];
      tilted.R[6 + k] = s * R[3 + k] + c * R[6 + k];
    }
    Vec<Scara> qs{};
    CHECK(sik.solve(tilted, qs).status == ClosedFormStatus::kUnreachable);
  }
  SECTION("reachable only outside the limits") {
    using Model = puma3_simplified::Kernels;
    ClosedFormIk<Model>::Options opt;
    opt.q_min = {-0.5, -0.5, -0.5};
    opt.q_max = {0.5, 0.5, 0.5};
    ClosedFormIk<Model> ik(opt);
    const IkTarget target = pose_of<Model>({2.5, 1.0, 1.2});
    Vec<Model> q{};
    CHECK(ik.solve(target, q).status == ClosedFormStatus::kOutOfLimits);
    CHECK(q == Vec<Model>{});
  }
  SECTION("singular: stretched elbow, aligned wrist") {
    {
      using Model = report_rrr::Kernels;  // T3 = 0: upper arm and forearm in line
      ClosedFormIk<Model> ik;
      const Vec<Model> truth{0.4, 0.7, 0.0};
      Vec<Model> q = truth;
      const auto r = ik.solve(pose_of<Model>(truth), q);
      CHECK(r.status == ClosedFormStatus::kSingular);
      CHECK(r.sigma_min < 1e-6);
      CHECK(angle_distance<Model>(q, truth) < 1e-6);
    }
    {
      using Model = ur3::Kernels;  // wrist_2 = 0: wrist_1 and wrist_3 axes parallel
      ClosedFormIk<Model> ik;
      const Vec<Model> truth{0.3, -1.0, 1.2, -0.4, 0.0, 0.8};
      Vec<Model> q = truth;
      const auto r = ik.solve(pose_of<Model>(truth), q);
      CHECK(r.status == ClosedFormStatus::kSingular);
      CHECK(r.polished > 0);  // the closed form leaves wrist_3 arbitrary there; Newton steps finish it
      for (double v : q) CHECK(std::isfinite(v));
      CHECK(ik.error(q, pose_of<Model>(truth)) < 1e-8);  // a solution (one of a continuum)
    }
  }
  SECTION("non-finite target") {
    using Model = ur3::Kernels;
    ClosedFormIk<Model> ik;
    IkTarget t;
    t.p = {0.2, NAN, 0.1};
    Vec<Model> q{};
    CHECK(ik.solve(t, q).status == ClosedFormStatus::kInvalid);
  }
}

TEST_CASE("closed-form IK: no allocation per solve", "[ik][closed_form]") {
  using Model = ur3::Kernels;
  ClosedFormIk<Model> ik;
  std::mt19937_64 rng(11);
  const IkTarget target = pose_of<Model>(random_q<Model>(rng));
  Vec<Model> q{};
  test_support::CountAllocations allocs;
  for (int i = 0; i < 100; ++i) (void)ik.solve(target, q);
  CHECK(allocs.count() == 0);
}

TEST_CASE("min_eigenvalue_psd: exact near singular matrices, an upper bound elsewhere", "[ik][linalg]") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    // A = Jᵀ J for a random 6x6 J whose last column is nearly a combination of the others.
    Eigen::Matrix<double, 6, 6> J;
    for (int i = 0; i < 36; ++i) J(i / 6, i % 6) = u(rng);
    const double eps = trial % 2 ? std::pow(10.0, -2 - trial % 7) : 0.5;
    J.col(5) = 0.3 * J.col(0) - 0.7 * J.col(2) + eps * J.col(5);
    const Eigen::Matrix<double, 6, 6> A = J.transpose() * J;
    std::array<double, 36> a;
    for (int i = 0; i < 36; ++i) a[static_cast<std::size_t>(i)] = A(i / 6, i % 6);
    const double exact = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(A).eigenvalues()(0);
    const double est = runtime::math::min_eigenvalue_psd<6>(a);
    const double noise = 1e-14 * A.trace();  // eigenvalues below this are rounding noise of A
    CHECK(est >= exact * (1 - 1e-9) - noise);  // from above
    if (eps < 1e-2) CHECK(est == Approx(exact).epsilon(1e-6).margin(noise));
  }
}
