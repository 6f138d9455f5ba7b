#pragma once
// Multi-segment joint-space path through via points.
//
//   * Point i is reached at arrival_time(i); the path may dwell there for dwell[i] seconds
//     (velocity zero) and then leaves at departure_time(i) along a cubic segment of
//     duration durations[i] to point i + 1.
//   * Via-point velocities (Craig's heuristic, per joint): with the slopes of the segments
//     before and after a via point, the velocity is their average when both have the same
//     sign and zero otherwise (or when the point has a dwell).  The first and last points of
//     a one-shot path are at rest.  Position and velocity are continuous everywhere;
//     acceleration is NOT continuous at via points (or at dwell edges).
//   * Repeat::kPeriodic: the path must be closed (last point equal to the first, to 1e-9
//     relative; the last point is then snapped onto the first).  The first/last point is
//     treated as a via point between the last and the first segments, so the wrap is C1, and
//     time wraps modulo period() (the repeating CRS lab trajectory).
//   * Repeat::kOnce: before t = 0 the start is held, after period() the end is held.
//
// Capacity is fixed at compile time (MaxPoints); nothing allocates and nothing throws: a
// bad input leaves the path invalid with error() saying why, and an invalid path samples as
// all-zero.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>

#include "runtime/traj/cubic.hpp"

namespace runtime::traj {

enum class PathError {
  kNone,
  kEmpty,           // default-constructed, never assigned
  kTooFewPoints,    // fewer than 2 points
  kTooManyPoints,   // more than MaxPoints
  kSizeMismatch,    // durations.size() != points - 1, or dwells not empty and != points
  kBadDuration,     // a segment duration <= 0 or not finite
  kBadDwell,        // a dwell < 0 or not finite
  kNotFinite,       // a point coordinate not finite
  kNotClosed,       // periodic, but the last point differs from the first
};

enum class Repeat { kOnce, kPeriodic };

template <int N, int MaxPoints>
class Path {
 public:
  static_assert(N > 0, "at least one joint");
  static_assert(MaxPoints >= 2, "a path needs room for two points");
  static constexpr int kJoints = N;
  static constexpr int kMaxPoints = MaxPoints;
  static constexpr int kMaxPieces = 2 * MaxPoints;  // segments plus dwells
  using Point = std::array<double, N>;

  // One piece of the timeline: a cubic per joint (a dwell is a constant cubic).
  struct Piece {
    double start = 0.0;     // absolute time
    double duration = 0.0;  // > 0
    std::array<std::array<double, 4>, N> c{};  // normalised-time coefficients per joint
  };

  Path() noexcept = default;

  Path(std::span<const Point> points, std::span<const double> durations,
       std::span<const double> dwells = {}, Repeat repeat = Repeat::kOnce) noexcept {
    assign(points, durations, dwells, repeat);
  }

  PathError assign(std::span<const Point> points, std::span<const double> durations,
                   std::span<const double> dwells = {}, Repeat repeat = Repeat::kOnce) noexcept {
    *this = Path();
    error_ = validate(points, durations, dwells, repeat);
    if (error_ != PathError::kNone) return error_;
    build(points, durations, dwells, repeat);
    return error_;
  }

  bool valid() const noexcept { return error_ == PathError::kNone; }
  PathError error() const noexcept { return error_; }
  Repeat repeat() const noexcept { return repeat_; }
  int num_points() const noexcept { return num_points_; }
  int num_segments() const noexcept { return num_points_ - 1; }
  // Length of one pass (segments plus all dwells); the period when periodic.
  double period() const noexcept { return period_; }
  double arrival_time(int i) const noexcept { return arrival_[static_cast<std::size_t>(i)]; }
  double departure_time(int i) const noexcept { return departure_[static_cast<std::size_t>(i)]; }
  const Point& point(int i) const noexcept { return points_[static_cast<std::size_t>(i)]; }
  // Velocity assigned to point i (zero at dwells and the ends of a one-shot path).
  const Point& via_velocity(int i) const noexcept { return via_qd_[static_cast<std::size_t>(i)]; }
  int num_pieces() const noexcept { return num_pieces_; }
  const Piece& piece(int i) const noexcept { return pieces_[static_cast<std::size_t>(i)]; }

  JointSample<N> sample(double t) const noexcept {
    JointSample<N> out;
    if (!valid()) return out;
    if (std::isnan(t)) t = 0.0;
    if (repeat_ == Repeat::kPeriodic) {
      t -= period_ * std::floor(t / period_);
      if (!(t < period_)) t = 0.0;  // rounding up to the period itself
      if (t < 0.0) t = 0.0;
    } else if (t <= 0.0 || t >= period_) {
      out.q = points_[t <= 0.0 ? 0 : static_cast<std::size_t>(num_points_ - 1)];
      if (t != 0.0 && t != period_) return out;  // hold, at rest
    }
    // Last piece whose start <= t.
    const auto* begin = pieces_.data();
    const auto* end = begin + num_pieces_;
    const auto* it = std::upper_bound(begin, end, t,
                                      [](double v, const Piece& p) { return v < p.start; });
    const Piece& p = (it == begin) ? *begin : *(it - 1);
    double s = (t - p.start) / p.duration;
    s = std::clamp(s, 0.0, 1.0);
    const double inv = 1.0 / p.duration;
    for (std::size_t j = 0; j < static_cast<std::size_t>(N); ++j) {
      const auto& c = p.c[j];
      out.q[j] = c[0] + s * (c[1] + s * (c[2] + s * c[3]));
      out.qd[j] = (c[1] + s * (2.0 * c[2] + s * 3.0 * c[3])) * inv;
      out.qdd[j] = (2.0 * c[2] + 6.0 * c[3] * s) * inv * inv;
    }
    return out;
  }

 private:
  static PathError validate(std::span<const Point> points, std::span<const double> durations,
                            std::span<const double> dwells, Repeat repeat) noexcept {
    if (points.size() < 2) return PathError::kTooFewPoints;
    if (points.size() > static_cast<std::size_t>(MaxPoints)) return PathError::kTooManyPoints;
    if (durations.size() != points.size() - 1) return PathError::kSizeMismatch;
    if (!dwells.empty() && dwells.size() != points.size()) return PathError::kSizeMismatch;
    for (double d : durations) {
      if (!(d > 0.0) || !std::isfinite(d)) return PathError::kBadDuration;
    }
    for (double d : dwells) {
      if (!(d >= 0.0) || !std::isfinite(d)) return PathError::kBadDwell;
    }
    for (const Point& p : points) {
      for (double v : p) {
        if (!std::isfinite(v)) return PathError::kNotFinite;
      }
    }
    if (repeat == Repeat::kPeriodic) {
      const Point& a = points.front();
      const Point& b = points.back();
      for (std::size_t j = 0; j < static_cast<std::size_t>(N); ++j) {
        if (std::fabs(a[j] - b[j]) > 1e-9 * (1.0 + std::fabs(a[j]))) return PathError::kNotClosed;
      }
    }
    return PathError::kNone;
  }

  static double heuristic_velocity(double slope_in, double slope_out) noexcept {
    return slope_in * slope_out > 0.0 ? 0.5 * (slope_in + slope_out) : 0.0;
  }

  void build(std::span<const Point> points, std::span<const double> durations,
             std::span<const double> dwells, Repeat repeat) noexcept {
    repeat_ = repeat;
    num_points_ = static_cast<int>(points.size());
    const std::size_t n = points.size();
    std::copy(points.begin(), points.end(), points_.begin());
    if (repeat == Repeat::kPeriodic) points_[n - 1] = points_[0];
    std::array<double, MaxPoints> dwell{};
    if (!dwells.empty()) std::copy(dwells.begin(), dwells.end(), dwell.begin());

    // Via-point velocities.
    for (std::size_t i = 0; i < n; ++i) {
      bool stop = dwell[i] > 0.0;
      std::size_t before = i - 1, after = i;  // segment indices around point i
      if (i == 0 || i == n - 1) {
        if (repeat == Repeat::kOnce) {
          stop = true;
        } else {
          before = n - 2;  // the closing segment arrives at the first/last point
          after = 0;
          stop = stop || dwell[0] > 0.0 || dwell[n - 1] > 0.0;
        }
      }
      for (std::size_t j = 0; j < static_cast<std::size_t>(N); ++j) {
        if (stop) {
          via_qd_[i][j] = 0.0;
          continue;
        }
        const double in = (points_[before + 1][j] - points_[before][j]) / durations[before];
        const double out = (points_[after + 1][j] - points_[after][j]) / durations[after];
        via_qd_[i][j] = heuristic_velocity(in, out);
      }
    }

    // Timeline.
    double t = 0.0;
    int k = 0;
    auto add_dwell = [&](std::size_t i) {
      if (!(dwell[i] > 0.0)) return;
      Piece& p = pieces_[static_cast<std::size_t>(k++)];
      p.start = t;
      p.duration = dwell[i];
      for (std::size_t j = 0; j < static_cast<std::size_t>(N); ++j) p.c[j] = {points_[i][j], 0.0, 0.0, 0.0};
      t += dwell[i];
    };
    for (std::size_t i = 0; i + 1 < n; ++i) {
      arrival_[i] = t;
      add_dwell(i);
      departure_[i] = t;
      Piece& p = pieces_[static_cast<std::size_t>(k++)];
      p.start = t;
      p.duration = durations[i];
      for (std::size_t j = 0; j < static_cast<std::size_t>(N); ++j) {
        const double h = points_[i + 1][j] - points_[i][j];
        const double v0 = via_qd_[i][j] * durations[i];
        const double vf = via_qd_[i + 1][j] * durations[i];
        p.c[j] = {points_[i][j], v0, 3.0 * h - 2.0 * v0 - vf, -2.0 * h + v0 + vf};
      }
      t += durations[i];
    }
    arrival_[n - 1] = t;
    add_dwell(n - 1);
    departure_[n - 1] = t;
    num_pieces_ = k;
    period_ = t;
  }

  std::array<Piece, kMaxPieces> pieces_{};
  std::array<Point, MaxPoints> points_{};
  std::array<Point, MaxPoints> via_qd_{};
  std::array<double, MaxPoints> arrival_{};
  std::array<double, MaxPoints> departure_{};
  int num_points_ = 0;
  int num_pieces_ = 0;
  double period_ = 0.0;
  Repeat repeat_ = Repeat::kOnce;
  PathError error_ = PathError::kEmpty;
};

// ---------------------------------------------------------------------------------------
// Limit checking.

template <int N>
struct JointLimits {
  std::array<double, N> q_min{};
  std::array<double, N> q_max{};
  std::array<double, N> qd_max{};   // |qd| <= qd_max
  std::array<double, N> qdd_max{};  // |qdd| <= qdd_max
};

enum class LimitKind { kNone, kPosition, kVelocity, kAcceleration, kInvalidPath };

struct LimitViolation {
  LimitKind kind = LimitKind::kNone;
  int joint = -1;
  double time = 0.0;   // where the offending extremum is
  double value = 0.0;  // the offending value
  double limit = 0.0;  // the bound it breaks
  bool violated() const noexcept { return kind != LimitKind::kNone; }
};

// Exact (no sampling): on each cubic piece the position extrema are at the ends or where
// qd = 0, the velocity extrema at the ends or where qdd = 0, and |qdd| (linear) peaks at an
// end.  Pieces are scanned in time order over one pass; within the first piece that
// violates anything, the violation whose extremum comes earliest is reported (ties: lowest
// joint, then position before velocity before acceleration).  A value equal to its limit
// passes.
template <int N, int MaxPoints>
LimitViolation check_limits(const Path<N, MaxPoints>& path, const JointLimits<N>& limits) noexcept {
  LimitViolation first;
  if (!path.valid()) {
    first.kind = LimitKind::kInvalidPath;
    return first;
  }
  for (int k = 0; k < path.num_pieces(); ++k) {
    const auto& p = path.piece(k);
    const double inv = 1.0 / p.duration;
    auto consider = [&](LimitKind kind, int joint, double s, double value, double limit) {
      const double t = p.start + s * p.duration;
      if (!first.violated() || t < first.time) first = LimitViolation{kind, joint, t, value, limit};
    };
    for (int j = 0; j < N; ++j) {
      const auto& c = p.c[static_cast<std::size_t>(j)];
      const auto ju = static_cast<std::size_t>(j);
      auto pos = [&](double s) { return c[0] + s * (c[1] + s * (c[2] + s * c[3])); };
      auto vel = [&](double s) { return (c[1] + s * (2.0 * c[2] + s * 3.0 * c[3])) * inv; };
      auto acc = [&](double s) { return (2.0 * c[2] + 6.0 * c[3] * s) * inv * inv; };

      std::array<double, 4> cand{0.0, 1.0, -1.0, -1.0};  // s values; < 0 unused
      // qd = 0: 3 c3 s^2 + 2 c2 s + c1 = 0.
      const double qa = 3.0 * c[3], qb = 2.0 * c[2], qc = c[1];
      if (qa != 0.0) {
        const double disc = qb * qb - 4.0 * qa * qc;
        if (disc >= 0.0) {
          const double r = std::sqrt(disc);
          cand[2] = (-qb - r) / (2.0 * qa);
          cand[3] = (-qb + r) / (2.0 * qa);
        }
      } else if (qb != 0.0) {
        cand[2] = -qc / qb;
      }
      std::sort(cand.begin(), cand.end());
      for (double s : cand) {
        if (s < 0.0 || s > 1.0) continue;
        const double q = pos(s);
        if (q > limits.q_max[ju]) consider(LimitKind::kPosition, j, s, q, limits.q_max[ju]);
        else if (q < limits.q_min[ju]) consider(LimitKind::kPosition, j, s, q, limits.q_min[ju]);
      }
      std::array<double, 3> vs{0.0, 1.0, -1.0};
      if (c[3] != 0.0) vs[2] = -c[2] / (3.0 * c[3]);  // qdd = 0
      std::sort(vs.begin(), vs.end());
      for (double s : vs) {
        if (s < 0.0 || s > 1.0) continue;
        const double v = vel(s);
        if (std::fabs(v) > limits.qd_max[ju]) {
          consider(LimitKind::kVelocity, j, s, v, v > 0.0 ? limits.qd_max[ju] : -limits.qd_max[ju]);
        }
      }
      for (double s : {0.0, 1.0}) {
        const double a = acc(s);
        if (std::fabs(a) > limits.qdd_max[ju]) {
          consider(LimitKind::kAcceleration, j, s, a, a > 0.0 ? limits.qdd_max[ju] : -limits.qdd_max[ju]);
        }
      }
    }
    if (first.violated()) return first;
  }
  return first;
}

}  // namespace runtime::traj
