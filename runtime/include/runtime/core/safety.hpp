#pragma once
// SafetyMonitor<N>: a per-cycle check with a latch.
//
// Each cycle, check() tests, in this order (the first failing one is the one reported):
//   E-stop input; sensor error (the read failed, or a joint's A/D sample is in error); non-finite
//   values (q and qd of every joint); an invalid configuration (a floating base's quaternion not
//   of unit norm, or not finite: the kernels would take it as a rotation); non-finite commanded
//   tau; stale sensor (a sample flagged
//   stale, the sequence counter not advancing for `stale_cycles` consecutive checks, or sample
//   age above `max_sample_age_ns`); saturated sensor (a joint's A/D sample at its converter's
//   range end); missed deadline (reported by the loop or the cycle); actuator fault (the last D/A
//   write was not delivered); position limits; velocity limits; torque limits.
// The order puts causes before their symptoms: an operator's E-stop wins over everything; a
// converter that says its sample is bad explains the NaN decoded from it; measured values are
// checked before the command computed from them (a NaN q makes every joint's tau NaN, and the
// joint reported must be the sensor's); a stale or clipped reading makes the limit checks on it
// meaningless, so those come after.
// The first fault latches the safe state with its kind, joint (-1 when not joint-specific) and
// cycle. Later faults do not overwrite it. trip() latches a fault found outside check() (e.g. a
// D/A write that failed after this cycle's check) in the same way.
//
// Safe state: ZERO TORQUE. While latched, apply(tau) overwrites every command with 0 (the drive /
// brakes are expected to take over). Zero torque is chosen over "hold" because holding needs a
// trusted position sensor and a model, and several faults (non-finite or stale sensors) mean
// exactly that these are not available.
//
// The latch stays set until clear() is called explicitly; clear() succeeds only if the most
// recent check() found no failing condition at all (check() keeps evaluating while latched), and
// not after a trip() that no check() has followed yet.
//
// Single-threaded: call check / trip / apply / clear from the loop thread. No allocation, no
// exceptions.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "runtime/core/clock.hpp"

namespace runtime::core {

enum class SafetyFault : std::uint8_t {
  kNone,
  kEstop,
  kNonFinite,
  kStaleSensor,
  kDeadlineMissed,
  kPositionLimit,
  kVelocityLimit,
  kTorqueLimit,
  // Appended (not inserted) so that the numeric values logged by earlier code keep their meaning;
  // the check order is the one in the header comment, not the enumerator order.
  kSensorError,      // read() failed or an A/D sample is in error
  kSensorSaturated,  // an A/D sample at its converter's range end: the true value is unknown
  kActuatorFault,    // a D/A write was not delivered: the drive holds an older command
  kInvalidConfiguration,  // a floating base's quaternion is not of unit norm (or not finite)
};

[[nodiscard]] constexpr const char* to_string(SafetyFault kind) noexcept {
  switch (kind) {
    case SafetyFault::kNone: return "none";
    case SafetyFault::kEstop: return "estop";
    case SafetyFault::kNonFinite: return "non_finite";
    case SafetyFault::kStaleSensor: return "stale_sensor";
    case SafetyFault::kDeadlineMissed: return "deadline_missed";
    case SafetyFault::kPositionLimit: return "position_limit";
    case SafetyFault::kVelocityLimit: return "velocity_limit";
    case SafetyFault::kTorqueLimit: return "torque_limit";
    case SafetyFault::kSensorError: return "sensor_error";
    case SafetyFault::kSensorSaturated: return "sensor_saturated";
    case SafetyFault::kActuatorFault: return "actuator_fault";
    case SafetyFault::kInvalidConfiguration: return "invalid_configuration";
  }
  return "unknown";
}

template <std::size_t N>
struct SafetyLimits {
  std::array<double, N> q_min{};
  std::array<double, N> q_max{};
  std::array<double, N> qd_max{};   // |qd| <= qd_max
  std::array<double, N> tau_max{};  // |tau| <= tau_max
  std::uint32_t stale_cycles = 3;   // watchdog: sequence unchanged this many checks -> stale
  TimeNs max_sample_age_ns = 0;     // 0 = age not checked
  double quaternion_tolerance = 1e-9;  // |‖quat‖ − 1| allowed (math::kUnitQuaternionTolerance)
};

template <std::size_t N>
struct SafetyInput {
  std::array<double, N> q{};
  std::array<double, N> qd{};
  std::array<double, N> tau{};     // the controller's command, before apply()
  std::uint64_t sequence = 0;      // sensor sample counter; must advance
  TimeNs sample_age_ns = 0;        // now - sample time
  bool estop = false;              // E-stop input asserted
  bool deadline_missed = false;    // from the loop (e.g. Cycle::on_overrun) or the cycle itself
  // From the DAQ (all false by default, so a cycle without a DAQ status is checked as before):
  // per joint, whether any of its A/D samples (position, velocity) is in that condition.
  std::array<bool, N> sensor_error{};      // read() failed (all true) or a sample kError
  std::array<bool, N> sensor_stale{};      // a sample flagged kStale (backend, StaleDetector)
  std::array<bool, N> sensor_saturated{};  // a sample kSaturated (code at the range end)
  bool actuator_failed = false;            // the last D/A write was not delivered
  // A floating base: ‖quat‖ of the measured configuration (math::quaternion_norm), from the state
  // estimate; 1 (the default) on a fixed base.
  double quaternion_norm = 1.0;
};

struct SafetyEvent {
  SafetyFault kind = SafetyFault::kNone;
  int joint = -1;  // -1: not joint-specific
  std::uint64_t cycle = 0;
  double value = 0.0;  // the offending value (0 when not applicable)
};

template <std::size_t N>
class SafetyMonitor {
 public:
  explicit SafetyMonitor(const SafetyLimits<N>& limits) noexcept : limits_(limits) {}

  // Evaluates this cycle's input; latches on the first fault. Returns the condition found this
  // cycle (kNone if all fine) — which may differ from the latched fault.
  SafetyFault check(std::uint64_t cycle, const SafetyInput<N>& in) noexcept {
    update_watchdog(in.sequence);
    current_ = evaluate(cycle, in);
    if (current_.kind != SafetyFault::kNone && !latched_) {
      latched_ = true;
      fault_ = current_;
    }
    return current_.kind;
  }

  // Latches `kind` found outside check() — typically a D/A write that failed after this cycle's
  // check — exactly as check() would (first fault wins). Until the next check(), clear() refuses.
  // Returns the latched fault's kind.
  SafetyFault trip(std::uint64_t cycle, SafetyFault kind, int joint = -1, double value = 0.0) noexcept {
    if (kind == SafetyFault::kNone) return fault_.kind;
    current_ = {kind, joint, cycle, value};
    if (!latched_) {
      latched_ = true;
      fault_ = current_;
    }
    return fault_.kind;
  }

  // Overwrites the command with the safe torque (zero) while latched.
  void apply(std::array<double, N>& tau) const noexcept {
    if (latched_) tau.fill(0.0);
  }

  // Explicit reset: succeeds (and unlatches) only if the last check() found nothing wrong.
  bool clear() noexcept {
    if (!latched_) return true;
    if (!checked_ || current_.kind != SafetyFault::kNone) return false;
    latched_ = false;
    fault_ = {};
    return true;
  }

  [[nodiscard]] bool latched() const noexcept { return latched_; }
  [[nodiscard]] const SafetyEvent& fault() const noexcept { return fault_; }      // latched one
  [[nodiscard]] const SafetyEvent& current() const noexcept { return current_; }  // last check
  [[nodiscard]] const SafetyLimits<N>& limits() const noexcept { return limits_; }

 private:
  void update_watchdog(std::uint64_t sequence) noexcept {
    if (checked_ && sequence == last_sequence_) {
      if (unchanged_ < UINT32_MAX) ++unchanged_;
    } else {
      unchanged_ = 0;
    }
    last_sequence_ = sequence;
  }

  SafetyEvent evaluate(std::uint64_t cycle, const SafetyInput<N>& in) noexcept {
    checked_ = true;
    if (in.estop) return {SafetyFault::kEstop, -1, cycle, 0.0};
    for (std::size_t j = 0; j < N; ++j) {
      if (in.sensor_error[j]) return {SafetyFault::kSensorError, static_cast<int>(j), cycle, 0.0};
    }
    for (std::size_t j = 0; j < N; ++j) {
      const int jj = static_cast<int>(j);
      if (!std::isfinite(in.q[j])) return {SafetyFault::kNonFinite, jj, cycle, in.q[j]};
      if (!std::isfinite(in.qd[j])) return {SafetyFault::kNonFinite, jj, cycle, in.qd[j]};
    }
    if (!(std::fabs(in.quaternion_norm - 1.0) <= limits_.quaternion_tolerance))
      return {SafetyFault::kInvalidConfiguration, -1, cycle, in.quaternion_norm};
    for (std::size_t j = 0; j < N; ++j) {
      if (!std::isfinite(in.tau[j])) return {SafetyFault::kNonFinite, static_cast<int>(j), cycle, in.tau[j]};
    }
    for (std::size_t j = 0; j < N; ++j) {
      if (in.sensor_stale[j]) return {SafetyFault::kStaleSensor, static_cast<int>(j), cycle, 0.0};
    }
    if (limits_.stale_cycles != 0 && unchanged_ >= limits_.stale_cycles) {
      return {SafetyFault::kStaleSensor, -1, cycle, static_cast<double>(unchanged_)};
    }
    if (limits_.max_sample_age_ns > 0 && in.sample_age_ns > limits_.max_sample_age_ns) {
      return {SafetyFault::kStaleSensor, -1, cycle, static_cast<double>(in.sample_age_ns)};
    }
    for (std::size_t j = 0; j < N; ++j) {
      if (in.sensor_saturated[j]) return {SafetyFault::kSensorSaturated, static_cast<int>(j), cycle, 0.0};
    }
    if (in.deadline_missed) return {SafetyFault::kDeadlineMissed, -1, cycle, 0.0};
    if (in.actuator_failed) return {SafetyFault::kActuatorFault, -1, cycle, 0.0};
    for (std::size_t j = 0; j < N; ++j) {
      if (in.q[j] < limits_.q_min[j] || in.q[j] > limits_.q_max[j]) {
        return {SafetyFault::kPositionLimit, static_cast<int>(j), cycle, in.q[j]};
      }
    }
    for (std::size_t j = 0; j < N; ++j) {
      if (std::fabs(in.qd[j]) > limits_.qd_max[j]) {
        return {SafetyFault::kVelocityLimit, static_cast<int>(j), cycle, in.qd[j]};
      }
    }
    for (std::size_t j = 0; j < N; ++j) {
      if (std::fabs(in.tau[j]) > limits_.tau_max[j]) {
        return {SafetyFault::kTorqueLimit, static_cast<int>(j), cycle, in.tau[j]};
      }
    }
    return {SafetyFault::kNone, -1, cycle, 0.0};
  }

  SafetyLimits<N> limits_;
  SafetyEvent fault_{};
  SafetyEvent current_{};
  std::uint64_t last_sequence_ = 0;
  std::uint32_t unchanged_ = 0;
  bool checked_ = false;
  bool latched_ = false;
};

}  // namespace runtime::core
