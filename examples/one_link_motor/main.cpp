// Off-line control of the one-link motor experiment (the source report's section 6): three
// desired-position sequences (each move takes 1 s, then the position is held for 1 s) are run
// through a computed-torque servo at 1000 Hz for 10 s each. The servo's torques are turned into
// motor voltages with v = (R/K_T)τ + (L/K_T)τ̇ + K_E θ̇ and sent through a simulated DAQ card
// (runtime/io/sim_daq.hpp) whose D/A drives the motor's electrical model, which drives the link;
// a RecordingDaq (runtime/io/file_daq.hpp) around the card records every cycle, and that
// recording is the voltage file, as the report wrote one. The voltage file is then played back
// open loop by a ReplayDaq into a fresh simulated arm and motor — what applying the file to the
// real motor would do with a perfect model — and the replayed motion is compared with the
// desired one.
//
// The card: 12-bit converters, as on the report's card. D/A over ±10 V (4.9 mV a code), volts at
// the motor; A/D, noise-free, joint angle over ±3.2 rad (1.6 mrad a code) and speed over
// ±10 rad/s (4.9 mrad/s a code), the servo's feedback. The closed loop steps the plant once per
// 1 ms period (the off-line simulation at the control rate); the replay integrates electrics and
// link at 10 kHz, so the 2.7 ms L/R time constant is resolved, under the D/A code held over each
// period. (Stepped at 10 kHz in the closed loop too, the replay reproduces it exactly.)
//
//   one_link_motor [OUTPUT_DIR]   writes voltage_daq.csv, voltage.csv, motion.csv (plotted by scripts/plot_examples.py)
//
//   voltage_daq.csv   the recording (format in file_daq.hpp): ai0 angle, ai1 speed, ao0 motor
//                     voltage, as codes; the three sequences one after another, 10 000 frames
//                     each (frame n is t = (n mod 10 000) ms of sequence n / 10 000 + 1), the arm
//                     back at rest between them. The replay reads this file.
//   voltage.csv       the same D/A voltages decoded to volts, t,v_seq1,v_seq2,v_seq3, for readers.
//
// Exit status 0 only if the closed loop tracks (< 1e-3 rad), no D/A code saturated, and the
// open-loop replay of the voltage file reproduces the motion (< 2e-2 rad); 2 on a failure to run.

#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <vector>

#include "gendyn/model/load.hpp"
#include "one_link_motor.hpp"
#include "runtime/control/servo.hpp"
#include "runtime/io/file_daq.hpp"
#include "runtime/io/sim_daq.hpp"
#include "runtime/plant/motor.hpp"
#include "runtime/traj/cubic.hpp"

namespace {

using Model = one_link_motor::Kernels;
using Vec = std::array<double, 1>;
using Daq = runtime::io::SimulatedDaq<Model>;
using runtime::io::Counts;
using runtime::io::Value;
constexpr double kDt = 1e-3, kDuration = 10.0;
constexpr int kReplaySub = 10;  // replay: electrics and link integrated at 10 kHz

// Sequence s: targets visited one per 2 s (1 s cubic move, 1 s hold).
double target(int sequence, int step) {
  static const double kTargets[3][5] = {{1.0, 0.0, 1.0, 0.0, 1.0}, {0.5, 1.0, 1.5, 1.0, 0.5}, {-1.0, 1.0, -0.5, 0.5, 0.0}};
  return kTargets[sequence][step];
}

runtime::control::Desired<1> desired(int sequence, double t) {
  const int step = std::min(4, static_cast<int>(t / 2.0));
  const double from = step == 0 ? 0.0 : target(sequence, step - 1), to = target(sequence, step);
  runtime::traj::Sample s = runtime::traj::make_cubic(from, to, 1.0).sample(t - 2.0 * step);
  runtime::control::Desired<1> d;
  d.q[0] = s.q;
  d.qd[0] = s.qd;
  d.qdd[0] = s.qdd;
  return d;
}

// A/D: angle then speed; D/A: the report's 12-bit ±10 V channel as motor volts.
Daq::Config card(const runtime::plant::MotorData& motor) {
  Daq::Config c;
  c.position[0] = {{12, -3.2, 3.2, "rad"}};
  c.velocities = true;
  c.velocity[0] = {{12, -10.0, 10.0, "rad/s"}};
  c.drive[0] = {runtime::io::kReportCardChannel, 1.0};
  c.drive_kind = runtime::io::Drive::kVoltage;
  c.motor[0] = motor;
  return c;
}

int run(const std::filesystem::path& dir) {
  const auto model = gendyn::model::load_model(GENDYN_MODELS_DIR "/one_link_motor.yaml");
  const auto& mo = model.joints[0].motor;
  const runtime::plant::MotorData motor{mo.resistance.value, mo.inductance.value, mo.torque_constant.value, mo.back_emf.value,
                                        mo.gear_ratio.value};
  const long steps = std::lround(kDuration / kDt);
  const auto n_steps = static_cast<std::size_t>(steps);
  std::vector<double> t;
  std::vector<double> qd_[3], q_sim[3], q_replay[3], v_[3], vel_des[3], vel_replay[3];
  double worst_sim = 0, worst_replay = 0, worst_vs_closed = 0, v_peak = 0;
  std::size_t saturated = 0;

  // 1. Closed loop through the card, recorded: the voltage file.
  Daq sim(card(motor), runtime::plant::Integrator::kRk4);
  runtime::io::RecordingDaq recorder(sim, 3 * n_steps);
  std::array<Counts, 2> raw_in{};
  std::array<Value, 2> in{};
  std::array<Counts, 1> raw_out{};
  for (int s = 0; s < 3; ++s) {
    sim.reset({0.0}, {0.0});
    runtime::control::Servo<Model> servo(runtime::control::Law::kComputedTorque, runtime::control::critically_damped<1>(30.0));
    runtime::plant::TorqueToVoltage to_volts(motor);
    for (long k = 0; k < steps; ++k) {
      const double tk = k * kDt;
      const auto d = desired(s, tk);
      if (!recorder.read(raw_in) || runtime::io::decode_frame(recorder.channels_in(), raw_in, in) != 0) {
        std::fprintf(stderr, "closed loop: bad A/D frame at sequence %d, t = %.3f s: %s\n", s + 1, tk, recorder.error());
        return 2;
      }
      const Vec q{in[0].value}, qd{in[1].value};
      const Vec tau = servo.torque(q, qd, d);
      const std::array<double, 1> volts{to_volts.voltage(tau[0], qd[0], kDt)};
      saturated += runtime::io::encode_frame(recorder.channels_out(), volts, raw_out);
      if (!recorder.write(raw_out)) return 2;
      if (s == 0) t.push_back(tk);
      qd_[s].push_back(d.q[0]);
      vel_des[s].push_back(d.qd[0]);
      q_sim[s].push_back(sim.plant().q()[0]);
      v_[s].push_back(runtime::io::from_counts(recorder.channels_out()[0], raw_out[0]).value);
      worst_sim = std::max(worst_sim, std::abs(d.q[0] - sim.plant().q()[0]));
      v_peak = std::max(v_peak, std::abs(v_[s].back()));
      if (!sim.step(kDt)) return 2;
    }
  }
  if (recorder.dropped() != 0) return 2;
  const std::string recording = (dir / "voltage_daq.csv").string();
  recorder.save(recording);

  // 2. Off-line: the recorded D/A frames into a fresh arm and motor, no feedback.
  runtime::io::ReplayDaq replay(recording, runtime::io::ReplayWrites::kIgnore);
  if (replay.frames() != 3 * n_steps) return 2;
  Daq arm(card(motor), runtime::plant::Integrator::kRk4);
  for (int s = 0; s < 3; ++s) {
    arm.reset({0.0}, {0.0});
    for (std::size_t k = 0; k < n_steps; ++k) {
      if (!replay.read(raw_in)) return 2;  // the recorded A/D frame: unused, the loop is open
      q_replay[s].push_back(arm.plant().q()[0]);
      vel_replay[s].push_back(arm.plant().qd()[0]);
      worst_replay = std::max(worst_replay, std::abs(qd_[s][k] - arm.plant().q()[0]));
      worst_vs_closed = std::max(worst_vs_closed, std::abs(q_sim[s][k] - arm.plant().q()[0]));
      if (!arm.write(replay.current_out())) return 2;
      for (int j = 0; j < kReplaySub; ++j)
        if (!arm.step(kDt / kReplaySub)) return 2;
    }
  }

  std::FILE* vf = std::fopen((dir / "voltage.csv").c_str(), "w");
  std::FILE* mf = std::fopen((dir / "motion.csv").c_str(), "w");
  if (!vf || !mf) return 2;
  std::fprintf(vf, "t,v_seq1,v_seq2,v_seq3\n");
  std::fprintf(mf, "t,seq,q_desired,q_closed_loop,q_replayed,qd_desired,qd_replayed\n");
  for (std::size_t k = 0; k < t.size(); ++k) {
    std::fprintf(vf, "%.3f,%.9g,%.9g,%.9g\n", t[k], v_[0][k], v_[1][k], v_[2][k]);
    for (int s = 0; s < 3; ++s)
      std::fprintf(mf, "%.3f,%d,%.9g,%.9g,%.9g,%.9g,%.9g\n", t[k], s + 1, qd_[s][k], q_sim[s][k], q_replay[s][k], vel_des[s][k], vel_replay[s][k]);
  }
  std::fclose(vf);
  std::fclose(mf);
  std::printf(
      "closed-loop max error %.3e rad, open-loop replay max error %.3e rad (%.3e rad from the closed loop), peak voltage "
      "%.2f V, %zu frames recorded (%zu D/A samples not ok)\n",
      worst_sim, worst_replay, worst_vs_closed, v_peak, recorder.frames(), saturated);
  return worst_sim < 1e-3 && worst_replay < 2e-2 && saturated == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : "one_link_motor";
  try {
    std::filesystem::create_directories(dir);
    return run(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "one_link_motor: %s\n", e.what());
    return 2;
  }
}
