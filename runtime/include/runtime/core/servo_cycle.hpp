#pragma once
// ServoCycle<Daq, Controller, Clock>: one control cycle — read the card, update the controller,
// write the card — with the safety sequence around it, as one component, so that no cycle has
// to write that sequence again (and get it subtly wrong). It is what ros2_control's controller
// manager does each period (read hardware → update controllers → write hardware), with
// SafetyMonitor (safety.hpp) deciding between the controller's command and the safe state.
//
// Per cycle, step(cycle, release) runs, in this order:
//   read    daq.read() and decode (the DAQ's own decode() when it has one, e.g. the NaN/Inf of
//           FaultInjectingDaq, else decode_frame), then the monitor's input: q = A/D channels
//           0..N-1, q̇ = channels N..2N-1; per joint, the worst sample status of its two channels
//           (kError, or a failed read, → sensor_error; kStale; kSaturated); the sample counter
//           (the DAQ's sequence() if it has one, else one counted per successful read: a frozen
//           card that still answers is then not seen — StaleDetector finds it); the E-stop (the
//           DAQ's estop() if it has one, or'd with set_estop()); whether the last write failed.
//   update  the controller, only on a usable frame (read ok, every sample kOk and finite) while
//           nothing is latched: a stateful law (integral action, adaptation) must not integrate
//           a NaN or a flagged sample, nor a torque the monitor replaced by zero. Otherwise τ = 0.
//           (A frame repeated with kOk statuses does reach it; the check then latches on the
//           stuck counter and the command is replaced.)
//           Then the late-command guard (a command computed after release + period is late now,
//           not at the next check), the check, and apply (zero torque while latched).
//   write   encode and write. A write that fails latches kActuatorFault at once (trip) and the
//           zero command is written once more, so a transient drop is cured within the cycle; a
//           retry that fails too reaches the next check as actuator_failed.
// The three are public for a cycle that does work between them (a simulated plant, a log of the
// measurement); step() is the unit, and each needs the one before it in the same cycle.
//
// Reporting: the first fault latches the safe state (SafetyMonitor: first fault wins, clear()
// only once the condition is gone). report() says what the last cycle did; latched_now is set
// exactly once per latch — in the cycle that latched, or for a latch that on_fault() tripped
// between cycles, in the next one — so a cycle that logs safety().fault() when latched_now
// logs every SafetyEvent once.
//
// FixedRateLoop: ServoCycle is a LoopCycle itself (step, on_overrun → the next check's missed
// deadline, on_fault → trip kDeadlineMissed), or the inner part of one.
//
// Real-time: read/update/write never allocate, throw or lock (fixed arrays only); the only
// blocking calls are the DAQ's I/O. The constructor (outside the loop) throws
// std::invalid_argument if the DAQ's channels do not match the layout above. Daq, controller
// and clock are referenced, not owned. Single-threaded, like the monitor.

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>

#include "runtime/core/clock.hpp"
#include "runtime/core/loop.hpp"
#include "runtime/core/safety.hpp"
#include "runtime/io/daq.hpp"

namespace runtime::core {

// A controller in the cycle: its joint count and τ = update(cycle, release, q, q̇). The servo laws
// (control/) take a desired point instead; a controller couples one with its trajectory.
template <class C>
concept CycleController = requires(C& c, std::uint64_t cycle, TimeNs release,
                                   const std::array<double, static_cast<std::size_t>(C::kDof)>& x) {
  { c.update(cycle, release, x, x) } noexcept -> std::same_as<std::array<double, static_cast<std::size_t>(C::kDof)>>;
};

// What the last cycle did.
struct CycleReport {
  std::uint64_t cycle = 0;
  bool read_ok = false;         // read() delivered a frame
  bool controller_ran = false;  // the frame was usable and nothing was latched
  bool late = false;            // the check saw a missed deadline (guard or the loop's overrun)
  bool write_ok = false;        // the cycle's last write was delivered
  bool write_retried = false;   // the first write failed; the zero command was written again
  SafetyFault found = SafetyFault::kNone;  // this cycle's condition (the check's, or the failed write's)
  bool latched = false;         // the safe state is latched after this cycle
  bool latched_now = false;     // a latch not reported before: safety().fault() is its event
};

template <io::DaqBackend Daq, CycleController Controller, LoopClock Clock = MonotonicClock>
class ServoCycle {
 public:
  static constexpr std::size_t kN = static_cast<std::size_t>(Controller::kDof);
  using Vec = std::array<double, kN>;

  ServoCycle(Daq& daq, Controller& controller, Clock& clock, const SafetyLimits<kN>& limits,
             TimeNs period_ns = kDefaultPeriodNs)
      : daq_(daq), controller_(controller), clock_(clock), safety_(limits), period_ns_(period_ns) {
    if (daq.channels_in().size() != 2 * kN || daq.channels_out().size() != kN)
      throw std::invalid_argument("ServoCycle: the DAQ needs 2 x kDof A/D channels (q, then qd) and kDof D/A channels");
  }

  void step(std::uint64_t cycle, TimeNs release) noexcept {
    read(cycle);
    update(cycle, release);
    write(cycle);
  }

  void read(std::uint64_t cycle) noexcept {
    report_ = {};
    report_.cycle = cycle;
    const bool ok = daq_.read(raw_in_);
    if constexpr (requires { daq_.decode(raw_in_, samples_); }) {
      daq_.decode(raw_in_, samples_);
    } else {
      io::decode_frame(daq_.channels_in(), raw_in_, samples_);
    }
    input_ = {};
    usable_ = ok;
    for (std::size_t j = 0; j < kN; ++j) {
      const io::Value& p = samples_[j];
      const io::Value& v = samples_[kN + j];
      input_.q[j] = p.value;
      input_.qd[j] = v.value;
      const io::SampleStatus worst = io::worst(p.status, v.status);
      input_.sensor_error[j] = !ok || worst == io::SampleStatus::kError;
      input_.sensor_stale[j] = worst == io::SampleStatus::kStale;
      input_.sensor_saturated[j] = worst == io::SampleStatus::kSaturated;
      usable_ = usable_ && worst == io::SampleStatus::kOk && std::isfinite(p.value) && std::isfinite(v.value);
    }
    if constexpr (requires { daq_.sequence(); }) {
      input_.sequence = daq_.sequence();
    } else {
      if (ok) ++sequence_;
      input_.sequence = sequence_;
    }
    bool estop = estop_;
    if constexpr (requires { daq_.estop(); }) estop = estop || daq_.estop();
    input_.estop = estop;
    input_.actuator_failed = write_failed_;
    report_.read_ok = ok;
  }

  void update(std::uint64_t cycle, TimeNs release) noexcept {
    tau_ = {};
    if (usable_ && !safety_.latched()) {
      tau_ = controller_.update(cycle, release, input_.q, input_.qd);
      report_.controller_ran = true;
    }
    input_.tau = tau_;
    input_.deadline_missed = overran_ || clock_.now_ns() > release + period_ns_;
    overran_ = false;
    report_.late = input_.deadline_missed;
    report_.found = safety_.check(cycle, input_);
    safety_.apply(tau_);
  }

  void write(std::uint64_t cycle) noexcept {
    io::encode_frame(daq_.channels_out(), tau_, raw_out_);
    bool wrote = daq_.write(raw_out_);
    if (!wrote) {
      report_.write_retried = true;
      if (report_.found == SafetyFault::kNone) report_.found = SafetyFault::kActuatorFault;
      safety_.trip(cycle, SafetyFault::kActuatorFault);
      safety_.apply(tau_);
      io::encode_frame(daq_.channels_out(), tau_, raw_out_);
      wrote = daq_.write(raw_out_);
    }
    write_failed_ = !wrote;
    report_.write_ok = wrote;
    report_.latched = safety_.latched();
    report_.latched_now = report_.latched && !latch_reported_;
    latch_reported_ = report_.latched;
  }

  // The loop's overrun reaches the next check; its overrun fault latches at once.
  void on_overrun(std::uint64_t, std::uint32_t) noexcept { overran_ = true; }
  void on_fault(const LoopFault& fault) noexcept { safety_.trip(fault.cycle_index, SafetyFault::kDeadlineMissed); }

  // An E-stop input read outside the DAQ (a digital input, an operator panel), from the next read on.
  void set_estop(bool asserted) noexcept { estop_ = asserted; }
  // SafetyMonitor::clear(): refused while the last check found a condition.
  bool clear() noexcept {
    const bool cleared = safety_.clear();
    if (cleared) latch_reported_ = false;
    return cleared;
  }

  [[nodiscard]] const CycleReport& report() const noexcept { return report_; }
  [[nodiscard]] const SafetyMonitor<kN>& safety() const noexcept { return safety_; }
  [[nodiscard]] bool latched() const noexcept { return safety_.latched(); }
  // The command of the last cycle, after the monitor: what was written.
  [[nodiscard]] const Vec& command() const noexcept { return tau_; }
  // The last check's input: q, q̇, per-joint statuses, and τ as the controller gave it.
  [[nodiscard]] const SafetyInput<kN>& input() const noexcept { return input_; }
  // The last A/D frame decoded, and the D/A codes of the last write.
  [[nodiscard]] std::span<const io::Value> samples() const noexcept { return samples_; }
  [[nodiscard]] std::span<const io::Counts> written() const noexcept { return raw_out_; }

 private:
  Daq& daq_;
  Controller& controller_;
  Clock& clock_;
  SafetyMonitor<kN> safety_;
  TimeNs period_ns_;
  std::array<io::Counts, 2 * kN> raw_in_{};
  std::array<io::Value, 2 * kN> samples_{};
  std::array<io::Counts, kN> raw_out_{};
  SafetyInput<kN> input_{};
  Vec tau_{};
  CycleReport report_{};
  std::uint64_t sequence_ = 0;  // without the DAQ's own counter: successful reads
  bool usable_ = false;
  bool overran_ = false;
  bool write_failed_ = false;
  bool estop_ = false;
  bool latch_reported_ = false;
};

}  // namespace runtime::core
