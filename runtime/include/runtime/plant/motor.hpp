#pragma once
// The DC motor of the source report's one-link experiment: v = (R/K_T) τ + (L/K_T) τ̇ + K_E θ̇,
// for turning servo torques into voltage commands (with τ̇ by backward difference over the
// control period), and the inverse first-order electrical model for the simulated plant.

namespace runtime::plant {

struct MotorData {
  double resistance = 0;       // R, Ω
  double inductance = 0;       // L, H
  double torque_constant = 0;  // K_T, N·m/A
  double back_emf = 0;         // K_E, V·s/rad
  double gear_ratio = 1;       // N: joint torque = N · motor torque, motor speed = N · joint speed
};

// Converts joint torque commands to motor voltages, remembering the previous torque for τ̇.
class TorqueToVoltage {
 public:
  explicit TorqueToVoltage(MotorData m) : m_(m) {}
  // joint_torque at this cycle, joint_velocity measured, dt the control period (> 0).
  double voltage(double joint_torque, double joint_velocity, double dt) noexcept {
    const double tau_m = joint_torque / m_.gear_ratio;
    const double tau_dot = has_prev_ ? (tau_m - prev_) / dt : 0.0;
    prev_ = tau_m;
    has_prev_ = true;
    return m_.resistance / m_.torque_constant * tau_m + m_.inductance / m_.torque_constant * tau_dot +
           m_.back_emf * m_.gear_ratio * joint_velocity;
  }
  void reset() noexcept { has_prev_ = false; }

 private:
  MotorData m_;
  double prev_ = 0;
  bool has_prev_ = false;
};

// The motor's electrical state for simulation: L di/dt = v − R i − K_E ω_m, τ_joint = N K_T i.
// Integrated exactly over a step for constant v and ω (first-order system).
class MotorElectrics {
 public:
  explicit MotorElectrics(MotorData m) : m_(m) {}
  double current() const noexcept { return i_; }
  double joint_torque() const noexcept { return m_.gear_ratio * m_.torque_constant * i_; }
  void step(double voltage, double joint_velocity, double dt) noexcept;

 private:
  MotorData m_;
  double i_ = 0;
};

}  // namespace runtime::plant

#include <cmath>

inline void runtime::plant::MotorElectrics::step(double voltage, double joint_velocity, double dt) noexcept {
  const double drive = voltage - m_.back_emf * m_.gear_ratio * joint_velocity;
  if (m_.inductance <= 0) {  // purely resistive: the current follows the voltage at once
    i_ = drive / m_.resistance;
    return;
  }
  const double i_inf = drive / m_.resistance, decay = std::exp(-m_.resistance / m_.inductance * dt);
  i_ = i_inf + (i_ - i_inf) * decay;
}
