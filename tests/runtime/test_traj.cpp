// Trajectory generators of runtime/traj: cubic, quintic, minimum snap, multi-segment path.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <functional>

#include "runtime/traj/cubic.hpp"
#include "runtime/traj/min_snap.hpp"
#include "runtime/traj/path.hpp"
#include "runtime/traj/quintic.hpp"

namespace tr = runtime::traj;

namespace {

constexpr double kExact = 1e-12;

// Central differences of q and qd against qd and qdd at interior times.
template <class Traj>
void check_finite_differences(const Traj& traj, double duration) {
  const double h = 1e-6 * duration;
  for (int i = 1; i < 20; ++i) {
    const double t = duration * i / 20.0;
    const tr::Sample a = traj.sample(t - h), b = traj.sample(t + h), m = traj.sample(t);
    const double scale_v = 1.0 + std::fabs(m.qd);
    const double scale_a = 1.0 + std::fabs(m.qdd);
    CHECK(std::fabs((b.q - a.q) / (2 * h) - m.qd) < 1e-6 * scale_v);
    CHECK(std::fabs((b.qd - a.qd) / (2 * h) - m.qdd) < 1e-5 * scale_a);
  }
}

void check_state(const tr::Sample& s, double q, double qd, double qdd) {
  CHECK(std::fabs(s.q - q) < kExact);
  CHECK(std::fabs(s.qd - qd) < kExact);
  CHECK(std::fabs(s.qdd - qdd) < kExact);
}

// Simpson's rule on [0, T] of f(t)^2.
double integral_of_square(const std::function<double(double)>& f, double duration) {
  constexpr int kSteps = 2000;  // even
  const double h = duration / kSteps;
  double sum = 0.0;
  for (int i = 0; i <= kSteps; ++i) {
    const double v = f(i * h);
    const double w = (i == 0 || i == kSteps) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * v * v;
  }
  return sum * h / 3.0;
}

}  // namespace

TEST_CASE("cubic rest-to-rest matches the report's coefficients and boundaries", "[traj]") {
  const double q0 = 0.3, qf = -1.1, tf = 1.7;
  const tr::Cubic c = tr::make_cubic(q0, qf, tf);
  REQUIRE(c.valid());
  const auto a = c.coefficients_in_time();
  CHECK(a[0] == q0);
  CHECK(a[1] == 0.0);
  CHECK(a[2] == Approx(3.0 / (tf * tf) * (qf - q0)).epsilon(1e-14));
  CHECK(a[3] == Approx(-2.0 / (tf * tf * tf) * (qf - q0)).epsilon(1e-14));
  check_state(c.sample(0.0), q0, 0.0, 6.0 / (tf * tf) * (qf - q0));
  CHECK(std::fabs(c.sample(tf).q - qf) < kExact);
  CHECK(std::fabs(c.sample(tf).qd) < kExact);
  // Hold outside [0, tf].
  check_state(c.sample(-0.5), q0, 0.0, 0.0);
  check_state(c.sample(tf + 3.0), qf, 0.0, 0.0);
  check_finite_differences(c, tf);
}

TEST_CASE("cubic with boundary velocities: boundaries, linear extension", "[traj]") {
  const double q0 = 1.0, qd0 = -0.4, qf = 2.5, qdf = 0.8, tf = 2.3;
  const tr::Cubic c = tr::make_cubic(q0, qd0, qf, qdf, tf);
  REQUIRE(c.valid());
  CHECK(std::fabs(c.sample(0.0).q - q0) < kExact);
  CHECK(std::fabs(c.sample(0.0).qd - qd0) < kExact);
  CHECK(std::fabs(c.sample(tf).q - qf) < kExact);
  CHECK(std::fabs(c.sample(tf).qd - qdf) < kExact);
  // Policy: after tf continue with the end velocity, before 0 with the start velocity.
  check_state(c.sample(tf + 0.5), qf + 0.5 * qdf, qdf, 0.0);
  check_state(c.sample(-0.25), q0 - 0.25 * qd0, qd0, 0.0);
  check_finite_differences(c, tf);
}

TEST_CASE("invalid durations give an invalid trajectory that holds the goal", "[traj]") {
  for (double tf : {0.0, -1.0, std::nan("")}) {
    const tr::Cubic c = tr::make_cubic(0.0, 2.0, tf);
    CHECK_FALSE(c.valid());
    check_state(c.sample(0.3), 2.0, 0.0, 0.0);
    CHECK_FALSE(tr::make_quintic(0.0, 2.0, tf).valid());
    CHECK_FALSE(tr::make_min_snap(0.0, 2.0, tf).valid());
  }
}

TEST_CASE("quintic meets position, velocity and acceleration at both ends", "[traj]") {
  const tr::Sample start{0.2, 1.5, -3.0}, end{1.0, -0.5, 2.0};
  const double tf = 1.3;
  const tr::Quintic q = tr::make_quintic(start, end, tf);
  REQUIRE(q.valid());
  check_state(q.sample(0.0), start.q, start.qd, start.qdd);
  check_state(q.sample(tf), end.q, end.qd, end.qdd);
  check_finite_differences(q, tf);
  const tr::Quintic rest = tr::make_quintic(-0.7, 0.4, 0.9);
  check_state(rest.sample(0.0), -0.7, 0.0, 0.0);
  check_state(rest.sample(0.9), 0.4, 0.0, 0.0);
  check_finite_differences(rest, 0.9);
}

TEST_CASE("min-snap meets q, qd, qdd and jerk at both ends", "[traj]") {
  const double tf = 2.0;
  SECTION("rest to rest: zero jerk at both ends") {
    const tr::MinSnap m = tr::make_min_snap(0.5, -1.5, tf);
    REQUIRE(m.valid());
    check_state(m.sample(0.0), 0.5, 0.0, 0.0);
    check_state(m.sample(tf), -1.5, 0.0, 0.0);
    CHECK(std::fabs(m.derivative(3, 0.0)) < kExact);
    CHECK(std::fabs(m.derivative(3, tf)) < kExact);
    check_finite_differences(m, tf);
  }
  SECTION("general boundaries") {
    const tr::SnapBoundary s{0.2, 1.5, -3.0, 4.0}, e{1.0, -0.5, 2.0, -1.0};
    const tr::MinSnap m = tr::make_min_snap(s, e, tf);
    REQUIRE(m.valid());
    check_state(m.sample(0.0), s.q, s.qd, s.qdd);
    check_state(m.sample(tf), e.q, e.qd, e.qdd);
    CHECK(std::fabs(m.derivative(3, 0.0) - s.qddd) < 1e-11);
    CHECK(std::fabs(m.derivative(3, tf) - e.qddd) < 1e-11);
    check_finite_differences(m, tf);
  }
}

TEST_CASE("min-snap minimises the snap integral (checked numerically)", "[traj]") {
  const double tf = 1.5;
  const tr::Sample start{0.2, 1.5, -3.0}, end{1.0, -0.5, 2.0};
  const tr::Quintic quintic = tr::make_quintic(start, end, tf);
  const auto snap_of = [](const auto& traj) {
    return [&traj](double t) { return traj.derivative(4, t); };
  };
  const double quintic_snap = integral_of_square(snap_of(quintic), tf);

  SECTION("free end jerk: below the quintic with the same q, qd, qdd ends") {
    const tr::MinSnap m = tr::make_min_snap_free_jerk(start, end, tf);
    check_state(m.sample(0.0), start.q, start.qd, start.qdd);
    check_state(m.sample(tf), end.q, end.qd, end.qdd);
    CHECK(std::fabs(m.derivative(4, 0.0)) < 1e-9);  // natural boundary condition
    CHECK(std::fabs(m.derivative(4, tf)) < 1e-9);
    const double free_snap = integral_of_square(snap_of(m), tf);
    CHECK(free_snap < quintic_snap);
    // ... and below the jerk-constrained minimiser too.
    const tr::MinSnap fixed = tr::make_min_snap({start.q, start.qd, start.qdd, 0.0},
                                                {end.q, end.qd, end.qdd, 0.0}, tf);
    CHECK(free_snap < integral_of_square(snap_of(fixed), tf));
  }
  SECTION("fixed jerk: given the quintic's end jerks, min-snap reproduces the quintic") {
    // A quintic is a degree-7 polynomial, so with all eight boundary conditions equal it is
    // the (unique) minimiser: no quintic can beat min-snap under the same conditions.
    const tr::MinSnap m = tr::make_min_snap(
        {start.q, start.qd, start.qdd, quintic.derivative(3, 0.0)},
        {end.q, end.qd, end.qdd, quintic.derivative(3, tf)}, tf);
    for (int i = 0; i <= 10; ++i) {
      const double t = tf * i / 10.0;
      CHECK(std::fabs(m.sample(t).q - quintic.sample(t).q) < 1e-11);
    }
  }
  SECTION("fixed jerk: perturbations that keep all boundary conditions raise the integral") {
    const tr::SnapBoundary s{start.q, start.qd, start.qdd, 0.7}, e{end.q, end.qd, end.qdd, -0.3};
    const tr::MinSnap m = tr::make_min_snap(s, e, tf);
    const double best = integral_of_square(snap_of(m), tf);
    for (double eps : {-1.0, -0.01, 0.01, 1.0}) {
      // s^4 (1 - s)^4 has zero value and first three derivatives at both ends.
      const auto perturbed_snap = [&](double t) {
        const double u = t / tf;
        // d^4/ds^4 of u^4 (1-u)^4 = 24 - 480u + 2160u^2 - 3360u^3 + 1680u^4
        const double bump = 24.0 - 480.0 * u + 2160.0 * u * u - 3360.0 * u * u * u +
                            1680.0 * u * u * u * u;
        return m.derivative(4, t) + eps * bump / std::pow(tf, 4);
      };
      CHECK(integral_of_square(perturbed_snap, tf) > best);
    }
  }
  SECTION("rest to rest: the analytic integrals (jerk fixed to zero costs snap)") {
    const double h = 1.0, T = 1.0;
    const double ms = integral_of_square(snap_of(tr::make_min_snap(0.0, h, T)), T);
    const double qs = integral_of_square(snap_of(tr::make_quintic(0.0, h, T)), T);
    CHECK(ms == Approx(100800.0).epsilon(1e-9));
    CHECK(qs == Approx(43200.0).epsilon(1e-9));
  }
}

TEST_CASE("joint trajectories sample each joint like the scalar ones", "[traj]") {
  const std::array<double, 3> q0{0.0, 1.0, -2.0}, qf{1.0, -1.0, 0.5};
  const auto jc = tr::make_joint_cubic<3>(q0, qf, 2.0);
  const auto jq = tr::make_joint_quintic<3>(q0, qf, 2.0);
  const auto jm = tr::make_joint_min_snap<3>(q0, qf, 2.0);
  REQUIRE(jc.valid());
  for (double t : {-1.0, 0.0, 0.3, 1.0, 1.9, 2.0, 5.0}) {
    const auto sc = jc.sample(t), sq = jq.sample(t), sm = jm.sample(t);
    for (std::size_t i = 0; i < 3; ++i) {
      const tr::Sample c = tr::make_cubic(q0[i], qf[i], 2.0).sample(t);
      const tr::Sample q = tr::make_quintic(q0[i], qf[i], 2.0).sample(t);
      const tr::Sample m = tr::make_min_snap(q0[i], qf[i], 2.0).sample(t);
      CHECK(sc.q[i] == c.q);
      CHECK(sc.qd[i] == c.qd);
      CHECK(sq.qdd[i] == q.qdd);
      CHECK(sm.q[i] == m.q);
    }
  }
}

namespace {

using Path3 = tr::Path<3, 8>;
using P3 = Path3::Point;

// Continuity of position and velocity at time t (left and right limits).
void check_c1_at(const Path3& path, double t) {
  constexpr double kEps = 1e-9;
  const auto l = path.sample(t - kEps), r = path.sample(t + kEps), m = path.sample(t);
  for (std::size_t j = 0; j < 3; ++j) {
    CHECK(std::fabs(l.q[j] - r.q[j]) < 1e-7);
    CHECK(std::fabs(l.qd[j] - r.qd[j]) < 1e-6);
    CHECK(std::fabs(m.q[j] - l.q[j]) < 1e-7);
  }
}

}  // namespace

TEST_CASE("path through via points: exact at points, C1 at every joint, FD-consistent", "[traj]") {
  const std::array<P3, 5> pts{P3{0.0, 0.0, 0.0}, P3{1.0, -0.5, 0.2}, P3{2.0, 0.5, 0.1},
                              P3{1.5, 0.5, -0.3}, P3{0.0, 1.0, 0.0}};
  const std::array<double, 4> dur{1.0, 0.5, 2.0, 1.2};
  const std::array<double, 5> dwell{0.0, 0.0, 0.4, 0.0, 0.3};
  const Path3 path(pts, dur, dwell);
  REQUIRE(path.valid());
  CHECK(path.period() == Approx(1.0 + 0.5 + 2.0 + 1.2 + 0.4 + 0.3));
  for (int i = 0; i < 5; ++i) {
    const auto a = path.sample(path.arrival_time(i));
    const auto d = path.sample(path.departure_time(i));
    for (std::size_t j = 0; j < 3; ++j) {
      CHECK(std::fabs(a.q[j] - pts[static_cast<std::size_t>(i)][j]) < kExact);
      CHECK(std::fabs(d.q[j] - pts[static_cast<std::size_t>(i)][j]) < kExact);
      CHECK(std::fabs(a.qd[j] - path.via_velocity(i)[j]) < kExact);
    }
    check_c1_at(path, path.arrival_time(i));
    check_c1_at(path, path.departure_time(i));
  }
  // Heuristic velocities: joint 0 at point 1 rises then rises (slopes 1 and 2): average.
  CHECK(path.via_velocity(1)[0] == Approx(1.5));
  // Joint 1 at point 1: falls then rises: zero.
  CHECK(path.via_velocity(1)[1] == 0.0);
  // Dwell at point 2: at rest during the dwell.
  const auto mid_dwell = path.sample(path.arrival_time(2) + 0.2);
  for (std::size_t j = 0; j < 3; ++j) {
    CHECK(mid_dwell.q[j] == pts[2][j]);
    CHECK(mid_dwell.qd[j] == 0.0);
  }
  // Finite differences inside every segment.
  for (int i = 0; i + 1 < 5; ++i) {
    const double t0 = path.departure_time(i), t1 = path.arrival_time(i + 1);
    for (int k = 1; k < 10; ++k) {
      const double t = t0 + (t1 - t0) * k / 10.0, h = 1e-6;
      const auto a = path.sample(t - h), b = path.sample(t + h), m = path.sample(t);
      for (std::size_t j = 0; j < 3; ++j) {
        CHECK(std::fabs((b.q[j] - a.q[j]) / (2 * h) - m.qd[j]) < 1e-6 * (1 + std::fabs(m.qd[j])));
        CHECK(std::fabs((b.qd[j] - a.qd[j]) / (2 * h) - m.qdd[j]) < 1e-5 * (1 + std::fabs(m.qdd[j])));
      }
    }
  }
  // One-shot: hold start before 0 and end after the end.
  const auto before = path.sample(-1.0), after = path.sample(path.period() + 10.0);
  for (std::size_t j = 0; j < 3; ++j) {
    CHECK(before.q[j] == pts[0][j]);
    CHECK(after.q[j] == pts[4][j]);
    CHECK(after.qd[j] == 0.0);
  }
}

TEST_CASE("periodic path repeats with the period and is C1 across the wrap", "[traj]") {
  // An 8 s repeating trajectory in the spirit of the CRS lab's.
  const std::array<P3, 5> pts{P3{0.0, 0.5, -0.5}, P3{0.8, 0.9, -0.2}, P3{0.0, 1.2, 0.4},
                              P3{-0.8, 0.9, -0.2}, P3{0.0, 0.5, -0.5}};
  const std::array<double, 4> dur{2.0, 2.0, 2.0, 2.0};
  const Path3 path(pts, dur, {}, tr::Repeat::kPeriodic);
  REQUIRE(path.valid());
  REQUIRE(path.period() == 8.0);
  for (double t : {0.0, 0.37, 1.99, 2.0, 4.5, 7.999}) {
    for (double k : {1.0, 3.0, -1.0, 100.0}) {
      const auto a = path.sample(t), b = path.sample(t + k * path.period());
      for (std::size_t j = 0; j < 3; ++j) {
        CHECK(std::fabs(a.q[j] - b.q[j]) < 1e-9);
        CHECK(std::fabs(a.qd[j] - b.qd[j]) < 1e-8);
        CHECK(std::fabs(a.qdd[j] - b.qdd[j]) < 1e-7);
      }
    }
  }
  // Across the wrap (t = 8 == t = 0): the first point is a via point.
  check_c1_at(path, 8.0);
  check_c1_at(path, 0.0);
  CHECK(path.via_velocity(0)[0] == Approx(0.4));  // slopes 0.4 in and 0.4 out
  for (int i = 1; i < 4; ++i) check_c1_at(path, path.arrival_time(i));
}

TEST_CASE("path construction reports bad input instead of throwing", "[traj]") {
  const std::array<P3, 3> pts{P3{0, 0, 0}, P3{1, 1, 1}, P3{0, 0, 0.5}};
  const std::array<double, 2> dur{1.0, 1.0};
  Path3 p;
  CHECK(p.error() == tr::PathError::kEmpty);
  CHECK(p.assign(std::span(pts).first(1), std::span(dur).first(0)) == tr::PathError::kTooFewPoints);
  CHECK(p.assign(pts, std::span(dur).first(1)) == tr::PathError::kSizeMismatch);
  const std::array<double, 2> bad_dur{1.0, 0.0};
  CHECK(p.assign(pts, bad_dur) == tr::PathError::kBadDuration);
  const std::array<double, 3> bad_dwell{0.0, -1.0, 0.0};
  CHECK(p.assign(pts, dur, bad_dwell) == tr::PathError::kBadDwell);
  CHECK(p.assign(pts, dur, {}, tr::Repeat::kPeriodic) == tr::PathError::kNotClosed);
  const std::array<P3, 9> many{};
  const std::array<double, 8> many_dur{1, 1, 1, 1, 1, 1, 1, 1};
  CHECK(p.assign(many, many_dur) == tr::PathError::kTooManyPoints);
  CHECK_FALSE(p.valid());
  const auto s = p.sample(0.5);  // invalid path: zeros, no throw
  CHECK(s.q[0] == 0.0);
  CHECK(p.assign(pts, dur) == tr::PathError::kNone);
  CHECK(p.valid());
  CHECK(tr::check_limits(Path3{}, tr::JointLimits<3>{}).kind == tr::LimitKind::kInvalidPath);
}

TEST_CASE("check_limits passes a slow path and catches a fast one", "[traj]") {
  const std::array<P3, 3> pts{P3{0.0, 0.0, 0.0}, P3{1.0, 0.5, -0.5}, P3{0.0, 1.0, 0.0}};
  tr::JointLimits<3> lim;
  lim.q_min = {-2.0, -2.0, -2.0};
  lim.q_max = {2.0, 2.0, 2.0};
  lim.qd_max = {1.0, 1.0, 1.0};
  lim.qdd_max = {2.0, 2.0, 2.0};

  const std::array<double, 2> slow{3.0, 3.0};
  const Path3 slow_path(pts, slow);
  REQUIRE(slow_path.valid());
  CHECK_FALSE(tr::check_limits(slow_path, lim).violated());

  // The reported extrema bound a dense sampling (they are exact).
  double max_qd = 0.0, max_qdd = 0.0;
  for (int i = 0; i <= 6000; ++i) {
    const auto s = slow_path.sample(slow_path.period() * i / 6000.0);
    for (std::size_t j = 0; j < 3; ++j) {
      max_qd = std::max(max_qd, std::fabs(s.qd[j]));
      max_qdd = std::max(max_qdd, std::fabs(s.qdd[j]));
    }
  }
  CHECK(max_qd <= 1.0);
  CHECK(max_qdd <= 2.0);

  SECTION("too fast: a velocity limit on joint 0 in the first segment") {
    const std::array<double, 2> fast{0.5, 3.0};
    tr::JointLimits<3> loose_acc = lim;
    loose_acc.qdd_max = {100.0, 100.0, 100.0};
    const auto v = tr::check_limits(Path3(pts, fast), loose_acc);
    REQUIRE(v.violated());
    CHECK(v.kind == tr::LimitKind::kVelocity);
    CHECK(v.joint == 0);
    CHECK(v.time < 0.5);
    CHECK(std::fabs(v.value) > 1.0);
    CHECK(std::fabs(v.value) == Approx(1.5 / 0.5));  // rest-to-rest cubic peak 1.5 h / T
  }
  SECTION("too fast: acceleration is caught first when it is the tighter limit") {
    const std::array<double, 2> fast{0.5, 3.0};
    const auto v = tr::check_limits(Path3(pts, fast), lim);
    REQUIRE(v.violated());
    CHECK(v.kind == tr::LimitKind::kAcceleration);
    CHECK(v.time == 0.0);
    CHECK(v.joint == 0);
  }
  SECTION("position limit: the overshoot between samples is found") {
    tr::JointLimits<3> tight = lim;
    tight.q_max = {0.9, 2.0, 2.0};
    const auto v = tr::check_limits(slow_path, tight);
    REQUIRE(v.violated());
    CHECK(v.kind == tr::LimitKind::kPosition);
    CHECK(v.joint == 0);
    CHECK(v.value == Approx(1.0));
    CHECK(v.time == Approx(3.0));
  }
}
