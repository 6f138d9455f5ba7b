// The simplified-PUMA report's controller comparison: PD, PD + gravity and inverse-dynamics
// (computed-torque) control on its quintic trajectory, same gains, same simulated arm (RK4,
// 1 kHz servo). Writes errors.csv (scripts/plot_examples.py plots it).
//
//   puma_controllers [OUTPUT_DIR]
// Exit status 0 only if the ranking the report finds holds: inverse dynamics beats PD + gravity,
// which beats PD, on the maximum tracking error.

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "puma3_simplified.hpp"
#include "runtime/control/servo.hpp"
#include "runtime/plant/sim_plant.hpp"
#include "runtime/traj/quintic.hpp"

namespace {

using Model = puma3_simplified::Kernels;
constexpr int kDof = Model::kDof;
using Vec = std::array<double, static_cast<std::size_t>(kDof)>;
constexpr double kDt = 1e-3, kDuration = 4.0;

struct Result {
  std::vector<double> err;
  double max_err = 0;
};

Result run(runtime::control::Law law) {
  // The move: from rest at q0 to rest at qf in 2 s (quintic: position, velocity and acceleration
  // given at both ends), then held for 2 s.
  const Vec q0{0.0, 0.3, -0.6}, qf{1.2, 1.0, 0.4};
  auto move = runtime::traj::make_joint_quintic<kDof>(q0, qf, 2.0);
  runtime::control::Servo<Model> servo(law, runtime::control::critically_damped<kDof>(20.0));
  runtime::plant::SimulatedPlant<Model> arm(runtime::plant::Integrator::kRk4);
  arm.reset(q0, Vec{});
  Result r;
  for (long k = 0; k <= std::lround(kDuration / kDt); ++k) {
    auto s = move.sample(k * kDt);
    runtime::control::Desired<kDof> d;
    d.q = s.q;
    d.qd = s.qd;
    d.qdd = s.qdd;
    double e = 0;
    for (std::size_t i = 0; i < static_cast<std::size_t>(kDof); ++i) e = std::max(e, std::abs(d.q[i] - arm.q()[i]));
    r.err.push_back(e);
    r.max_err = std::max(r.max_err, e);
    if (!arm.step(servo.torque(arm.q(), arm.qd(), d), kDt)) {
      r.max_err = INFINITY;
      break;
    }
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : "puma_controllers";
  std::filesystem::create_directories(dir);
  using runtime::control::Law;
  Result pd = run(Law::kPd), pdg = run(Law::kPdGravity), ff = run(Law::kPdFeedforward), ct = run(Law::kComputedTorque);
  std::vector<double> t;
  for (std::size_t k = 0; k < pd.err.size(); ++k) t.push_back(static_cast<double>(k) * kDt);
  std::FILE* f = std::fopen((dir / "errors.csv").c_str(), "w");
  if (!f) return 2;
  std::fprintf(f, "t,pd,pd_gravity,pd_feedforward,inverse_dynamics\n");
  for (std::size_t k = 0; k < t.size(); ++k) std::fprintf(f, "%.3f,%.9g,%.9g,%.9g,%.9g\n", t[k], pd.err[k], pdg.err[k], ff.err[k], ct.err[k]);
  std::fclose(f);
  std::printf("max error: PD %.3e, PD+G %.3e, PD+FF %.3e, inverse dynamics %.3e rad\n", pd.max_err, pdg.max_err, ff.max_err, ct.max_err);
  return ct.max_err < pdg.max_err && pdg.max_err < pd.max_err ? 0 : 1;
}
