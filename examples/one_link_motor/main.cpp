// Off-line control of the one-link motor experiment (the source report's section 6): three
// desired-position sequences (each move takes 1 s, then the position is held for 1 s) are run
// through a computed-torque servo on the simulated link at 1000 Hz for 10 s; the torques are
// turned into motor voltages with v = (R/K_T)τ + (L/K_T)τ̇ + K_E θ̇ and written to a voltage file,
// as the report did. The voltage file is then played back open loop into the motor's electrical
// model driving the same link — what applying the file to the real motor would do with a perfect
// model — and the replayed motion is compared with the desired one.
//
//   one_link_motor [OUTPUT_DIR]   writes voltage.csv, motion.csv and one_link_motor.svg
// Exit status 0 only if the closed-loop simulation tracks (< 1e-3 rad) and the open-loop replay of
// the voltage file reproduces the motion (< 2e-2 rad).

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "common/svg_plot.hpp"
#include "gendyn/model/load.hpp"
#include "one_link_motor.hpp"
#include "runtime/control/servo.hpp"
#include "runtime/plant/motor.hpp"
#include "runtime/plant/sim_plant.hpp"
#include "runtime/traj/cubic.hpp"

namespace {

using Model = one_link_motor::Kernels;
using Vec = std::array<double, 1>;
constexpr double kDt = 1e-3, kDuration = 10.0;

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

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : "one_link_motor";
  std::filesystem::create_directories(dir);
  const auto model = gendyn::model::load_model(GENDYN_MODELS_DIR "/one_link_motor.yaml");
  const auto& mo = model.joints[0].motor;
  const runtime::plant::MotorData motor{mo.resistance.value, mo.inductance.value, mo.torque_constant.value, mo.back_emf.value,
                                        mo.gear_ratio.value};
  const long steps = std::lround(kDuration / kDt);
  std::vector<double> t;
  std::vector<double> qd_[3], q_sim[3], q_replay[3], v_[3], vel_des[3], vel_replay[3];
  double worst_sim = 0, worst_replay = 0, v_peak = 0;
  for (int s = 0; s < 3; ++s) {
    // 1. Closed loop on the simulated link: the torques the servo asks for, as voltages.
    runtime::control::Servo<Model> servo(runtime::control::Law::kComputedTorque, runtime::control::critically_damped<1>(30.0));
    runtime::plant::SimulatedPlant<Model> link(runtime::plant::Integrator::kRk4);
    runtime::plant::TorqueToVoltage to_volts(motor);
    std::vector<double> volts;
    for (long k = 0; k < steps; ++k) {
      const double tk = k * kDt;
      auto d = desired(s, tk);
      Vec tau = servo.torque(link.q(), link.qd(), d);
      volts.push_back(to_volts.voltage(tau[0], link.qd()[0], kDt));
      if (s == 0) t.push_back(tk);
      qd_[s].push_back(d.q[0]);
      vel_des[s].push_back(d.qd[0]);
      q_sim[s].push_back(link.q()[0]);
      worst_sim = std::max(worst_sim, std::abs(d.q[0] - link.q()[0]));
      v_peak = std::max(v_peak, std::abs(volts.back()));
      if (!link.step(tau, kDt)) return 2;
    }
    v_[s] = volts;
    // 2. Off-line: play the voltage file into the motor driving the link, no feedback. The
    //    electrics are integrated at 10 kHz so the 2.7 ms L/R time constant is resolved.
    runtime::plant::SimulatedPlant<Model> arm(runtime::plant::Integrator::kRk4);
    runtime::plant::MotorElectrics electrics(motor);
    constexpr int kSub = 10;
    for (long k = 0; k < steps; ++k) {
      q_replay[s].push_back(arm.q()[0]);
      vel_replay[s].push_back(arm.qd()[0]);
      worst_replay = std::max(worst_replay, std::abs(qd_[s][static_cast<std::size_t>(k)] - arm.q()[0]));
      for (int j = 0; j < kSub; ++j) {
        electrics.step(volts[static_cast<std::size_t>(k)], arm.qd()[0], kDt / kSub);
        if (!arm.step({electrics.joint_torque()}, kDt / kSub)) return 2;
      }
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
  std::vector<examples::Panel> panels;
  for (int s = 0; s < 3; ++s)
    panels.push_back({"sequence " + std::to_string(s + 1) + ": position", "rad", {{"desired", qd_[s]}, {"replayed voltages", q_replay[s]}}});
  panels.push_back({"voltage file", "V", {{"sequence 1", v_[0]}, {"sequence 2", v_[1]}, {"sequence 3", v_[2]}}});
  examples::write_svg((dir / "one_link_motor.svg").string(), "one-link motor, off-line control at 1000 Hz", t, panels);
  std::printf("closed-loop max error %.3e rad, open-loop replay max error %.3e rad, peak voltage %.2f V\n", worst_sim, worst_replay, v_peak);
  return worst_sim < 1e-3 && worst_replay < 2e-2 ? 0 : 1;
}
