#pragma once
// SimulatedDaq<Model>: a DaqBackend whose "card" is the generated forward dynamics
// (plant::SimulatedPlant, Euler / semi-implicit Euler / RK4) behind quantising converters.
//
//   A/D channel j        joint j's position,  reading = scale·q_j  + noise, in the channel's unit
//   A/D channel kDof+j   joint j's velocity (if `velocities`), reading = scale·q̇_j + noise
//   D/A channel j        joint j's drive: torque τ_j = scale·value (Drive::kTorque), or the
//                        voltage scale·value into joint j's motor model (Drive::kVoltage)
//
// Noise is Gaussian with the configured standard deviation (in the channel's unit), from a
// seeded xoshiro256** generator: deterministic per seed, no allocation. Readings are then
// quantised by to_counts, so the card's resolution and saturation are those of the descriptor.
// The D/A holds its last value, as a real one does, until the next write. step(dt) advances
// the arm (and motors) by dt under the held commands; the cycle calls read, write, then step.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <utility>

#include "runtime/io/daq.hpp"
#include "runtime/plant/motor.hpp"
#include "runtime/plant/sim_plant.hpp"

namespace runtime::io {

// The source report's card: sixteen 12-bit A/D inputs and two 12-bit D/A outputs, all ±10 V.
struct CardDescriptors {
  std::array<ChannelDescriptor, 16> ad;
  std::array<ChannelDescriptor, 2> da;
};
inline constexpr ChannelDescriptor kReportCardChannel{12, -10.0, 10.0, "V"};
inline constexpr CardDescriptors kReportCard = [] {
  CardDescriptors c{};
  c.ad.fill(kReportCardChannel);
  c.da.fill(kReportCardChannel);
  return c;
}();

// Standard normal deviates: xoshiro256** seeded through splitmix64, Box–Muller in pairs.
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) noexcept {
    for (auto& w : s_) {  // splitmix64, so that nearby seeds give unrelated streams
      seed += 0x9e3779b97f4a7c15ULL;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      w = z ^ (z >> 31);
    }
  }

  std::uint64_t next_u64() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9, t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  double operator()() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    constexpr double kTwoPi = 6.283185307179586476925286766559;
    const double u1 = (static_cast<double>(next_u64() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]: log is finite
    const double u2 = static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(kTwoPi * u2);
    has_spare_ = true;
    return r * std::cos(kTwoPi * u2);
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> s_{};
  double spare_ = 0;
  bool has_spare_ = false;
};

struct SimSensor {
  ChannelDescriptor channel{};  // default: the report's card channel
  double scale = 1;             // channel units per rad (or per rad/s)
  double noise_sd = 0;          // standard deviation, channel units
};

struct SimDrive {
  ChannelDescriptor channel{};
  double scale = 1;  // N·m (or V at the motor) per channel unit
};

enum class Drive : std::uint8_t { kTorque, kVoltage };

template <int kDof>
struct SimDaqConfig {
  std::array<SimSensor, kDof> position{};
  bool velocities = false;
  std::array<SimSensor, kDof> velocity{};
  std::array<SimDrive, kDof> drive{};
  Drive drive_kind = Drive::kTorque;
  std::array<plant::MotorData, kDof> motor{};  // used with Drive::kVoltage
  std::uint64_t seed = 1;
};

template <class Model>
class SimulatedDaq {
 public:
  static constexpr int kDof = Model::kDof;
  static constexpr auto kN = static_cast<std::size_t>(kDof);
  using Plant = plant::SimulatedPlant<Model>;
  using Vec = typename Plant::Vec;
  using Config = SimDaqConfig<kDof>;

  // Throws std::invalid_argument for a descriptor or motor that cannot be simulated.
  explicit SimulatedDaq(const Config& config = {}, plant::Integrator integrator = plant::Integrator::kRk4,
                        typename Model::Params params = {})
      : config_(config),
        plant_(integrator, params),
        motors_(make_motors(config.motor, std::make_index_sequence<kN>{})),
        noise_(config.seed) {
    n_in_ = config.velocities ? 2 * kN : kN;
    for (std::size_t j = 0; j < kN; ++j) {
      in_[j] = config.position[j].channel;
      in_[kN + j] = config.velocity[j].channel;
      out_[j] = config.drive[j].channel;
    }
    for (std::size_t i = 0; i < n_in_; ++i) check(in_[i]);
    for (const auto& c : out_) check(c);
    if (config.drive_kind == Drive::kVoltage)
      for (const auto& m : config.motor)
        if (!(m.resistance > 0) || m.torque_constant == 0)
          throw std::invalid_argument("SimulatedDaq: voltage drive needs each motor's resistance > 0 and torque constant != 0");
  }

  std::span<const ChannelDescriptor> channels_in() const noexcept { return {in_.data(), n_in_}; }
  std::span<const ChannelDescriptor> channels_out() const noexcept { return out_; }
  const char* error() const noexcept { return error_; }

  bool read(std::span<Counts> in) noexcept {
    if (in.size() != n_in_) return fail("SimulatedDaq::read: span size differs from channels_in()");
    for (std::size_t i = 0; i < n_in_; ++i) {
      const bool velocity = i >= kN;
      const std::size_t j = velocity ? i - kN : i;
      const SimSensor& s = velocity ? config_.velocity[j] : config_.position[j];
      double v = s.scale * (velocity ? plant_.qd()[j] : plant_.q()[j]);
      if (s.noise_sd > 0) v += s.noise_sd * noise_();
      in[i] = diverged_ ? Counts{0, SampleStatus::kError} : to_counts(in_[i], v);
    }
    if (diverged_) return fail("SimulatedDaq: the simulated dynamics could not be solved");
    return true;
  }

  // Codes outside the converter's range are clamped (and flagged kSaturated in last_write());
  // a kError sample drives its joint with zero, and the call returns false.
  bool write(std::span<const Counts> out) noexcept {
    if (out.size() != kN) return fail("SimulatedDaq::write: span size differs from channels_out()");
    bool ok = true;
    for (std::size_t j = 0; j < kN; ++j) {
      Counts c = out[j];
      const std::int32_t top = out_[j].max_count();
      if (c.counts < 0 || c.counts > top) c = {c.counts < 0 ? 0 : top, worst(c.status, SampleStatus::kSaturated)};
      const Value v = from_counts(out_[j], c);
      held_[j] = c.status == SampleStatus::kError ? Counts{c.counts, SampleStatus::kError} : Counts{c.counts, v.status};
      command_[j] = c.status == SampleStatus::kError ? 0.0 : config_.drive[j].scale * v.value;
      ok = ok && c.status != SampleStatus::kError;
    }
    return ok ? true : fail("SimulatedDaq::write: a D/A sample is in error; its joint is driven with zero");
  }

  // Advances the plant by dt under the held D/A commands. False (and every later read in error)
  // if the dynamics could not be solved.
  bool step(double dt) noexcept {
    for (std::size_t j = 0; j < kN; ++j) {
      if (config_.drive_kind == Drive::kVoltage) {
        motors_[j].step(command_[j], plant_.qd()[j], dt);
        tau_[j] = motors_[j].joint_torque();
      } else {
        tau_[j] = command_[j];
      }
    }
    if (!plant_.step(tau_, dt)) diverged_ = true;
    return !diverged_;
  }

  // Puts the arm at (q, q̇) with the D/A at zero and the motors without current.
  void reset(const Vec& q, const Vec& qd) noexcept {
    plant_.reset(q, qd);
    motors_ = make_motors(config_.motor, std::make_index_sequence<kN>{});
    command_ = {};
    tau_ = {};
    held_ = {};
    diverged_ = false;
    error_ = "";
  }

  const Plant& plant() const noexcept { return plant_; }
  const Vec& applied_torque() const noexcept { return tau_; }       // joint torques of the last step
  std::span<const Counts> last_write() const noexcept { return held_; }  // what the D/A holds

 private:
  Config config_;
  Plant plant_;
  std::array<plant::MotorElectrics, kN> motors_;
  GaussianNoise noise_;
  std::array<ChannelDescriptor, 2 * kN> in_{};
  std::array<ChannelDescriptor, kN> out_{};
  std::size_t n_in_ = 0;
  std::array<Counts, kN> held_{};
  Vec command_{}, tau_{};
  bool diverged_ = false;
  const char* error_ = "";

  bool fail(const char* why) noexcept {
    error_ = why;
    return false;
  }
  static void check(const ChannelDescriptor& c) {
    if (c.bits < 1 || c.bits > 30 || !(c.max > c.min))
      throw std::invalid_argument("SimulatedDaq: a channel needs 1..30 bits and max > min");
  }
  template <std::size_t... I>
  static std::array<plant::MotorElectrics, kN> make_motors(const std::array<plant::MotorData, kN>& m,
                                                           std::index_sequence<I...>) noexcept {
    return {plant::MotorElectrics(m[I])...};
  }
};

}  // namespace runtime::io
