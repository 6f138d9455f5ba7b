// Sampling-based model-predictive control of the UR3 (models/ur3.yaml): MPPI, the information-
// theoretic model-predictive path integral controller of Williams et al. (ICRA 2017), torque-
// controlled, tracking a joint-space reference. The point is the batch: each control cycle
// advances K = 512 rollouts over H = 30 steps, and every step of all K is ONE call of the batched
// forward dynamics ur3::batch::forward_dynamics(K, ...) (gendyn --batch), the rollouts' state
// arrays kept in its layout (entry j of rollout k at [j * padded(K) + k]).
//
// Plant: the single-state ur3::forward_dynamics, RK4 at 1 kHz, starting at rest 0.05 rad off the
// reference on every joint. Control at 100 Hz, the torque held between updates and clamped at the
// effort limits of models/ur3.yaml (330, 56, 28, 12, 12, 12 N m).
//
// MPPI, each cycle (the paper's Algorithm 2):
//   ε_k,t ~ N(0, Σ), Σ = diag(σ²), k < K, t < H; rollout k's torques clamp(u_t + ε_k,t), its ε then
//   taken as clamped (the perturbation the rollout really had);
//   the rollouts: semi-implicit Euler at the control period from the measured state;
//   S_k = Σ_t [ c(x_k,t+1) + γ (u_t − b_t)ᵀ Σ⁻¹ ε_k,t ] + φ(x_k,H): c the weighted squared position
//   and velocity errors to the reference, φ = c (the last state counts twice; φ = 10 c gave the
//   weight to fewer rollouts, an effective sample size of 17 instead of 55 at λ = 30, and up to
//   1.6x the error), γ = λ (1 − α) with α = 0.9 (Williams et al., T-RO 2018; α = 0 is the ICRA
//   paper's γ = λ);
//   w_k = exp(−(S_k − min S) / λ) / Σ w;  u_t ← clamp(u_t + Σ_k w_k ε_k,t);  apply u_0, shift u.
// b is the mean of the derivation's uncontrolled system, what the control cost measures the torque
// from. From b = 0 it penalises holding the arm up (measured: the arm sags 1.8 deg at the shoulder
// and elbow; with γ = λ every weight goes to one rollout and it sags 18 deg). With γ = λ the control
// term also swamps the tracking cost for b = G (one rollout takes the weight, 3–5 deg RMS): hence α.
// Two baselines are run, each checked:
//   gravity        b_t = G(q_ref(t)): MPPI finds every dynamic torque itself;
//   feedforward    b_t = the reference's inverse dynamics M q̈_ref + V + G: MPPI only corrects.
// In both the nominal sequence starts at the gravity torque G(q_ref) (so that the arm does not
// fall) and the new last entry after each shift repeats the one before it. σ_j is 1.5 rad/s² of
// acceleration through joint j's own inertia M_jj at the start (the wrist_3 needs 1/300 of the
// shoulder's torque for the same motion). The noise is Box–Muller on a seeded std::mt19937_64,
// whose output the standard fixes bit for bit (unlike std::normal_distribution's), with the
// model's sin_cos.
//
// The reference: hold, a minimum-jerk move between two configurations, sinusoids on four joints
// ramped in and out, then hold again; within the limits and away from singular poses.
//
// On a few cycles of the gravity run the same rollouts (same noise) are also computed one state
// at a time with the single-state ur3::forward_dynamics: every rollout state and cost must agree
// with the batched ones to 1e-12 (relative), which checks that the batch is called correctly, and
// both are timed.
//
//   mppi_ur3 [OUTPUT_DIR]   writes tracking.csv, cycles.csv and summary.csv (plotted by scripts/plot_examples.py)
// Exit status 0 only if, in both runs: no NaN; after the first 0.5 s the tracking error on every
// joint has RMS < 1 deg and max < 3 deg (gravity), < 0.3 and < 1 deg (feedforward); at the end,
// held still, < 0.4 deg; |τ|, |q̇| and q within the yaml limits; and the batched and single-state
// rollouts agree. Timing is printed, never checked.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "gendyn/model/load.hpp"
#include "ur3.hpp"

namespace {

constexpr std::size_t kN = ur3::kDof;
using Vec = std::array<double, kN>;
using Clock = std::chrono::steady_clock;

// Loop rates and length.
constexpr double kPlantDt = 1e-3;                    // s: RK4 plant step
constexpr int kSubsteps = 10;                        // plant steps per control period
constexpr double kControlDt = kPlantDt * kSubsteps;  // s: 100 Hz control, also the rollouts' step
constexpr int kCycles = 700;                         // 7 s
constexpr double kDuration = kCycles * kControlDt;
constexpr double kSettle = 0.5;  // s: the start's transient, left out of the statistics

// MPPI.
constexpr std::size_t kRollouts = 512;                          // K
constexpr std::size_t kHorizon = 30;                            // H steps of kControlDt: 0.3 s ahead
constexpr std::size_t kStride = ur3::batch::padded(kRollouts);  // the batch layout's row length (520)
constexpr std::size_t kRows = kN * kStride;                     // doubles in one batched array
constexpr double kSigmaAcc = 1.5;                               // rad/s²: σ_j = kSigmaAcc M_jj(q_start)
constexpr double kLambda = 25;                                  // temperature λ (cost units)
constexpr double kAlpha = 0.9;                                  // γ = λ (1 − α)
constexpr double kGamma = kLambda * (1 - kAlpha);
constexpr Vec kWq{4e3, 4e3, 4e3, 4e3, 4e3, 4e3};  // 1/rad²: position error weight (1 deg: 1.2 a step)
constexpr Vec kWqd{40, 40, 40, 40, 40, 40};       // s²/rad²: velocity error weight
constexpr double kTerminal = 1;                   // φ = kTerminal c(x_H): the last state counts twice
constexpr std::uint64_t kSeed = 20170529;

// Outcome limits (deg), per baseline: about twice the worst of six seeds (see examples/README.md).
struct Tolerances {
  double rms, max, final;
};
constexpr Tolerances kGravityTol{1.0, 3.0, 0.4}, kFeedforwardTol{0.3, 1.0, 0.4};
constexpr double kAgreeTol = 1e-12;  // batched vs single-state rollouts, relative

// The reference: hold at kA, a minimum-jerk move to kB, sinusoids about kB, hold at kB.
constexpr Vec kA{0.0, -1.3, 1.2, -1.4, -1.57, 0.0};
constexpr Vec kB{0.9, -1.7, 1.6, -1.0, -1.2, 0.6};
constexpr double kStartOffset = 0.05;  // rad: the start state's error on every joint (signs alternate)
constexpr double kMoveStart = 0.5, kMoveLength = 2.0;              // s
constexpr double kSineStart = 2.5, kSineLength = 3.5, kRamp = 1.0;  // s: the last second is held still
constexpr Vec kSineAmp{0.3, 0.2, 0.25, 0.0, 0.3, 0.0};  // rad
constexpr Vec kSineHz{0.4, 0.5, 0.3, 0.0, 0.6, 0.0};

struct State {
  Vec q{}, qd{};
};
struct Reference {
  Vec q{}, qd{}, qdd{};
};

// The quintic smoothstep over [0, 1] and its two derivatives (the minimum-jerk profile).
void smoothstep(double s, double& p, double& dp, double& ddp) {
  s = std::clamp(s, 0.0, 1.0);
  p = s * s * s * (10 - 15 * s + 6 * s * s);
  dp = 30 * s * s * (1 - s) * (1 - s);
  ddp = 60 * s * (1 - s) * (1 - 2 * s);
}

Reference reference(double t) {
  double p, dp, ddp;
  smoothstep((t - kMoveStart) / kMoveLength, p, dp, ddp);
  dp /= kMoveLength;
  ddp /= kMoveLength * kMoveLength;
  // The sinusoids' envelope e = rise(τ) · fall(length − τ), each a smoothstep over kRamp.
  const double tau = t - kSineStart;
  double a, da, dda, b, db, ddb;
  smoothstep(tau / kRamp, a, da, dda);
  smoothstep((kSineLength - tau) / kRamp, b, db, ddb);
  const double e = a * b, de = (da * b - a * db) / kRamp, dde = (dda * b - 2 * da * db + a * ddb) / (kRamp * kRamp);
  const double ts = std::clamp(tau, 0.0, kSineLength);
  Reference r;
  for (std::size_t j = 0; j < kN; ++j) {
    const double w = 2 * std::numbers::pi * kSineHz[j], s = std::sin(w * ts), c = std::cos(w * ts);
    const double d = kB[j] - kA[j], amp = kSineAmp[j];
    r.q[j] = kA[j] + d * p + amp * e * s;
    r.qd[j] = d * dp + amp * (de * s + e * w * c);
    r.qdd[j] = d * ddp + amp * (dde * s + 2 * de * w * c - e * w * w * s);
  }
  return r;
}

struct Limits {
  Vec q_lo{}, q_hi{}, qd{}, tau{};
};

// Every joint of models/ur3.yaml has position, velocity and effort limits; a missing one is an error.
Limits load_limits() {
  const auto model = gendyn::model::load_model(GENDYN_MODELS_DIR "/ur3.yaml");
  Limits l;
  for (std::size_t j = 0; j < kN; ++j) {
    const auto& lj = model.joints[j].limits;
    if (!lj.has_position || !lj.has_velocity || !lj.has_effort)
      throw std::runtime_error(std::string("models/ur3.yaml: joint ") + ur3::kJointNames[j] + " lacks a limit");
    l.q_lo[j] = lj.lower.value;
    l.q_hi[j] = lj.upper.value;
    l.qd[j] = lj.velocity.value;
    l.tau[j] = lj.effort.value;
  }
  return l;
}

// The plant: classical RK4 on the single-state forward dynamics, tau held over the step.
void rk4_step(State& x, const Vec& tau, double h) {
  Vec k1v, k2v, k3v, k4v, k2q, k3q, k4q;
  State s;
  auto stage = [&](const Vec& dq, const Vec& dv, double f, Vec& q_rate, Vec& v_rate) {
    for (std::size_t j = 0; j < kN; ++j) {
      s.q[j] = x.q[j] + f * dq[j];
      s.qd[j] = x.qd[j] + f * dv[j];
    }
    q_rate = s.qd;
    ur3::forward_dynamics(s.q.data(), s.qd.data(), tau.data(), v_rate.data());
  };
  ur3::forward_dynamics(x.q.data(), x.qd.data(), tau.data(), k1v.data());
  stage(x.qd, k1v, h / 2, k2q, k2v);
  stage(k2q, k2v, h / 2, k3q, k3v);
  stage(k3q, k3v, h, k4q, k4v);
  for (std::size_t j = 0; j < kN; ++j) {
    x.q[j] += h / 6 * (x.qd[j] + 2 * k2q[j] + 2 * k3q[j] + k4q[j]);
    x.qd[j] += h / 6 * (k1v[j] + 2 * k2v[j] + 2 * k3v[j] + k4v[j]);
  }
}

// Normal deviates of standard deviation sigma by Box–Muller from a seeded std::mt19937_64, two
// per pair of draws; n even.
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : rng_(seed) {}
  void fill(double* out, std::size_t n, double sigma) {
    for (std::size_t i = 0; i < n; i += 2) {
      const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * 0x1p-53;  // (0, 1]: the log is finite
      const double u2 = static_cast<double>(rng_() >> 11) * 0x1p-53;
      const double r = sigma * std::sqrt(-2.0 * std::log(u1));
      const ur3::SinCos a = ur3::sin_cos(2 * std::numbers::pi * u2);  // 2 ulp, half std::cos + std::sin's time
      out[i] = r * a.c;
      out[i + 1] = r * a.s;
    }
  }

 private:
  std::mt19937_64 rng_;
};
static_assert(kRollouts % 2 == 0);

enum class Baseline { kGravity, kFeedforward };

// The reference and the control cost's baseline at the control ticks, for the whole run and one
// horizon beyond: ref[c] at t = c kControlDt, base[c] the baseline there, grav[c] = G(q_ref).
struct RefTable {
  std::vector<Reference> ref;
  std::vector<Vec> base, grav;
  RefTable(std::size_t ticks, Baseline baseline) : ref(ticks), base(ticks), grav(ticks) {
    for (std::size_t c = 0; c < ticks; ++c) {
      const Reference& r = ref[c] = reference(static_cast<double>(c) * kControlDt);
      ur3::gravity(r.q.data(), grav[c].data());
      if (baseline == Baseline::kFeedforward) ur3::inverse_dynamics(r.q.data(), r.qd.data(), r.qdd.data(), base[c].data());
      else base[c] = grav[c];
    }
  }
};

// All the MPPI buffers, allocated once: the control cycle does not allocate.
struct Mppi {
  Vec tau_max{}, sigma{}, inv_var{};
  std::vector<Vec> u;                   // H: the nominal torque sequence
  std::vector<double> eps;              // H blocks of kRows: the perturbations, batch layout
  std::vector<double> q, qd, tau, qdd;  // kRows each: the rollouts' states and the FD's in/out
  std::vector<double> cost, weight;     // kStride
  std::vector<double> trace;            // H blocks of 2 kRows: (q, qd) after each step, when recorded
  Gaussian noise{kSeed};
  double ess = 0;  // effective sample size of the last weights, 1 / Σ w²

  Mppi(const Vec& limits, const Vec& sigma_)
      : tau_max(limits), sigma(sigma_), u(kHorizon), eps(kHorizon * kRows, 0.0), q(kRows, 0.0), qd(kRows, 0.0),
        tau(kRows, 0.0), qdd(kRows, 0.0), cost(kStride, 0.0), weight(kStride, 0.0), trace(kHorizon * 2 * kRows, 0.0) {
    for (std::size_t j = 0; j < kN; ++j) inv_var[j] = 1 / (sigma[j] * sigma[j]);
  }
};

// Running cost of one state (entry j at x[j * stride]) against the reference.
inline double state_cost(const double* q, const double* qd, std::size_t stride, const Reference& r, double scale) {
  double c = 0;
  for (std::size_t j = 0; j < kN; ++j) {
    const double e = q[j * stride] - r.q[j], ev = qd[j * stride] - r.qd[j];
    c += kWq[j] * e * e + kWqd[j] * ev * ev;
  }
  return scale * c;
}
// The last step's cost is also the terminal cost φ.
double step_scale(std::size_t t) { return t + 1 == kHorizon ? 1 + kTerminal : 1.0; }

// Draws the perturbations, clamps u + ε at the torque limits (ε becomes the clamped one) and
// zeroes them on the padding states (computed by the batch, never read).
void sample(Mppi& m) {
  for (std::size_t t = 0; t < kHorizon; ++t)
    for (std::size_t j = 0; j < kN; ++j) {
      double* row = m.eps.data() + t * kRows + j * kStride;
      m.noise.fill(row, kRollouts, m.sigma[j]);
      const double u = m.u[t][j], lim = m.tau_max[j];
      for (std::size_t k = 0; k < kRollouts; ++k) row[k] = std::clamp(u + row[k], -lim, lim) - u;
      std::fill(row + kRollouts, row + kStride, 0.0);
    }
}

// The K rollouts from x, each step of all of them one batched FD call, semi-implicit Euler.
// Fills m.cost; with record, m.trace gets every step's states.
void rollouts_batched(Mppi& m, const State& x, const RefTable& rt, std::size_t c, bool record) {
  for (std::size_t j = 0; j < kN; ++j) {
    std::fill_n(m.q.begin() + static_cast<std::ptrdiff_t>(j * kStride), kStride, x.q[j]);
    std::fill_n(m.qd.begin() + static_cast<std::ptrdiff_t>(j * kStride), kStride, x.qd[j]);
  }
  std::fill(m.cost.begin(), m.cost.end(), 0.0);
  for (std::size_t t = 0; t < kHorizon; ++t) {
    const double* e = m.eps.data() + t * kRows;
    for (std::size_t j = 0; j < kN; ++j)
      for (std::size_t k = 0; k < kStride; ++k) m.tau[j * kStride + k] = m.u[t][j] + e[j * kStride + k];
    ur3::batch::forward_dynamics(kRollouts, m.q.data(), m.qd.data(), m.tau.data(), m.qdd.data());
    for (std::size_t i = 0; i < kRows; ++i) {
      m.qd[i] += kControlDt * m.qdd[i];
      m.q[i] += kControlDt * m.qd[i];
    }
    const Reference& r = rt.ref[c + t + 1];
    for (std::size_t k = 0; k < kStride; ++k) m.cost[k] += state_cost(&m.q[k], &m.qd[k], kStride, r, step_scale(t));
    for (std::size_t j = 0; j < kN; ++j) {
      const double g = kGamma * (m.u[t][j] - rt.base[c + t][j]) * m.inv_var[j];
      for (std::size_t k = 0; k < kStride; ++k) m.cost[k] += g * e[j * kStride + k];
    }
    if (record) {
      std::copy(m.q.begin(), m.q.end(), m.trace.begin() + static_cast<std::ptrdiff_t>(t * 2 * kRows));
      std::copy(m.qd.begin(), m.qd.end(), m.trace.begin() + static_cast<std::ptrdiff_t>(t * 2 * kRows + kRows));
    }
  }
}

// The same rollouts one state at a time with the single-state FD, the same arithmetic in the same
// order; the largest relative differences from the batched states (m.trace) and costs (m.cost),
// relative to the quantity's size but at least 1 (rad, rad/s, cost units).
struct Agreement {
  double state = 0, cost = 0;
};
Agreement rollouts_single(const Mppi& m, const State& x, const RefTable& rt, std::size_t c) {
  Agreement a;
  auto rel = [](double batched, double single) { return std::abs(batched - single) / std::max(std::abs(single), 1.0); };
  for (std::size_t k = 0; k < kRollouts; ++k) {
    State s = x;
    double cost = 0;
    for (std::size_t t = 0; t < kHorizon; ++t) {
      const double* e = m.eps.data() + t * kRows;
      Vec tau, qdd;
      for (std::size_t j = 0; j < kN; ++j) tau[j] = m.u[t][j] + e[j * kStride + k];
      ur3::forward_dynamics(s.q.data(), s.qd.data(), tau.data(), qdd.data());
      for (std::size_t j = 0; j < kN; ++j) {
        s.qd[j] += kControlDt * qdd[j];
        s.q[j] += kControlDt * s.qd[j];
      }
      cost += state_cost(s.q.data(), s.qd.data(), 1, rt.ref[c + t + 1], step_scale(t));
      for (std::size_t j = 0; j < kN; ++j)
        cost += kGamma * (m.u[t][j] - rt.base[c + t][j]) * m.inv_var[j] * e[j * kStride + k];
      const double* bq = m.trace.data() + t * 2 * kRows;
      for (std::size_t j = 0; j < kN; ++j)
        a.state = std::max({a.state, rel(bq[j * kStride + k], s.q[j]), rel(bq[kRows + j * kStride + k], s.qd[j])});
    }
    a.cost = std::max(a.cost, rel(m.cost[k], cost));
  }
  return a;
}

// The weights and the nominal sequence's update; false if no rollout had a finite cost.
bool update(Mppi& m) {
  double s_min = INFINITY;
  for (std::size_t k = 0; k < kRollouts; ++k)
    if (std::isfinite(m.cost[k])) s_min = std::min(s_min, m.cost[k]);
  if (!std::isfinite(s_min)) return false;
  double sum = 0;
  for (std::size_t k = 0; k < kRollouts; ++k) {
    m.weight[k] = std::isfinite(m.cost[k]) ? std::exp(-(m.cost[k] - s_min) / kLambda) : 0.0;
    sum += m.weight[k];
  }
  double sq = 0;
  for (std::size_t k = 0; k < kRollouts; ++k) {
    m.weight[k] /= sum;
    sq += m.weight[k] * m.weight[k];
  }
  m.ess = 1 / sq;
  for (std::size_t t = 0; t < kHorizon; ++t)
    for (std::size_t j = 0; j < kN; ++j) {
      const double* row = m.eps.data() + t * kRows + j * kStride;
      double du = 0;
      for (std::size_t k = 0; k < kRollouts; ++k) du += m.weight[k] * row[k];
      m.u[t][j] = std::clamp(m.u[t][j] + du, -m.tau_max[j], m.tau_max[j]);
    }
  return true;
}

// After u_0 has been applied: the sequence moves one step on, its last entry repeated.
void shift(Mppi& m) {
  std::rotate(m.u.begin(), m.u.begin() + 1, m.u.end());
  m.u[kHorizon - 1] = m.u[kHorizon - 2];
}

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
double deg(double rad) { return rad * 180 / std::numbers::pi; }

// One closed-loop run and what it measured.
struct Run {
  bool finite = true;
  Vec rms{}, max_err{}, final_err{}, peak_tau{}, peak_qd{}, q_min{}, q_max{};
  long saturated = 0;  // joint-cycles with the torque command at its limit
  std::vector<Vec> q, tau;                  // per plant step, for tracking.csv
  std::vector<double> compute_s, ess;       // per control cycle
  double t_sample = 0, t_rollouts = 0, t_update = 0;  // s: the compute's parts, summed over the run
  int checks = 0;                           // cycles also rolled out one state at a time
  Agreement agree;
  double t_batched = 0, t_single = 0;       // s: the rollouts of those cycles, both ways
};

// The cycles on which the rollouts are also computed one state at a time: every 25th, through the
// hold, the move, the sinusoids and the final hold (enough for a steady timing, 2.5 ms each).
constexpr int kCheckEvery = 25;

Run simulate(Baseline baseline, const Limits& lim, const Vec& sigma, bool compare) {
  const RefTable rt(kCycles + kHorizon + 1, baseline);
  Mppi m(lim.tau, sigma);
  for (std::size_t t = 0; t < kHorizon; ++t) m.u[t] = rt.grav[t];  // the gravity torque: the arm does not fall
  State x{rt.ref[0].q, {}};
  for (std::size_t j = 0; j < kN; ++j) x.q[j] += j % 2 ? -kStartOffset : kStartOffset;

  Run run;
  const auto steps = static_cast<std::size_t>(kCycles * kSubsteps);
  run.q.resize(steps + 1);
  run.tau.resize(steps + 1);
  run.compute_s.resize(kCycles);
  run.ess.resize(kCycles);
  run.q_min.fill(INFINITY);
  run.q_max.fill(-INFINITY);
  Vec sum_sq{};
  long n_stats = 0;
  auto measure = [&](std::size_t step) {
    const double t = static_cast<double>(step) * kPlantDt;
    const Reference r = reference(t);
    run.q[step] = x.q;
    for (std::size_t j = 0; j < kN; ++j) {
      run.finite = run.finite && std::isfinite(x.q[j]) && std::isfinite(x.qd[j]);
      run.peak_qd[j] = std::max(run.peak_qd[j], std::abs(x.qd[j]));
      run.q_min[j] = std::min(run.q_min[j], x.q[j]);
      run.q_max[j] = std::max(run.q_max[j], x.q[j]);
      const double e = std::abs(x.q[j] - r.q[j]);
      run.final_err[j] = e;
      if (t < kSettle - 1e-9) continue;
      sum_sq[j] += e * e;
      run.max_err[j] = std::max(run.max_err[j], e);
    }
    n_stats += t >= kSettle - 1e-9;
  };

  for (int c = 0; c < kCycles && run.finite; ++c) {
    const auto cu = static_cast<std::size_t>(c);
    const bool check = compare && c % kCheckEvery == 1;
    const Clock::time_point t0 = Clock::now();
    sample(m);
    const Clock::time_point t1 = Clock::now();
    rollouts_batched(m, x, rt, cu, false);
    const Clock::time_point t2 = Clock::now();
    if (check) {
      run.t_batched += seconds(t2 - t1);
      rollouts_batched(m, x, rt, cu, true);  // again, keeping every step's states (not timed)
      const Clock::time_point t3 = Clock::now();
      const Agreement a = rollouts_single(m, x, rt, cu);
      run.t_single += seconds(Clock::now() - t3);
      run.agree.state = std::max(run.agree.state, a.state);
      run.agree.cost = std::max(run.agree.cost, a.cost);
      ++run.checks;
    }
    const Clock::time_point t4 = Clock::now();
    run.finite = update(m);
    const Vec tau = m.u[0];
    shift(m);
    // The cycle's compute time: sampling, batched rollouts, update (not the check's extra work).
    const double t_upd = seconds(Clock::now() - t4);
    run.compute_s[cu] = seconds(t2 - t0) + t_upd;
    run.t_sample += seconds(t1 - t0);
    run.t_rollouts += seconds(t2 - t1);
    run.t_update += t_upd;
    run.ess[cu] = m.ess;

    for (std::size_t j = 0; j < kN; ++j) {
      run.saturated += std::abs(tau[j]) >= lim.tau[j];
      run.peak_tau[j] = std::max(run.peak_tau[j], std::abs(tau[j]));
    }
    for (int s = 0; s < kSubsteps; ++s) {
      const auto step = static_cast<std::size_t>(c * kSubsteps + s);
      measure(step);
      run.tau[step] = tau;
      rk4_step(x, tau, kPlantDt);
    }
  }
  measure(steps);
  run.tau[steps] = run.tau[steps - 1];
  for (std::size_t j = 0; j < kN; ++j) run.rms[j] = std::sqrt(sum_sq[j] / static_cast<double>(n_stats));
  return run;
}

// Prints a run's table, appends it to summary.csv; true if its outcome holds.
bool report(const char* name, const Run& run, const Tolerances& tol, const Limits& lim, std::FILE* sum) {
  bool ok = run.finite;
  std::printf("\n%s baseline:\n", name);
  std::printf("  %-14s %8s %8s %8s   %9s %6s %8s %6s\n", "joint", "RMS", "max", "final", "peak|tau|", "limit", "peak|qd|", "limit");
  std::printf("  %-14s %8s %8s %8s   %9s %6s %8s %6s\n", "", "deg", "deg", "deg", "N m", "N m", "rad/s", "rad/s");
  for (std::size_t j = 0; j < kN; ++j) {
    const double rms = deg(run.rms[j]), mx = deg(run.max_err[j]), fin = deg(run.final_err[j]);
    std::printf("  %-14s %8.3f %8.3f %8.4f   %9.3f %6.0f %8.3f %6.3f\n", ur3::kJointNames[j], rms, mx, fin, run.peak_tau[j],
                lim.tau[j], run.peak_qd[j], lim.qd[j]);
    std::fprintf(sum, "%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", name, ur3::kJointNames[j], rms, mx, fin, run.peak_tau[j], lim.tau[j],
                 run.peak_qd[j], lim.qd[j]);
    ok = ok && rms < tol.rms && mx < tol.max && fin < tol.final;
    ok = ok && run.peak_tau[j] <= lim.tau[j] && run.peak_qd[j] <= lim.qd[j] && run.q_min[j] >= lim.q_lo[j] &&
         run.q_max[j] <= lim.q_hi[j];
  }
  double ess = 0;
  for (double e : run.ess) ess += e;
  std::printf("  torque commands at a limit: %ld of %d joint-cycles; effective sample size %.0f of %zu on average\n",
              run.saturated, kCycles * static_cast<int>(kN), ess / kCycles, kRollouts);
  std::printf("  %s: RMS < %.1f deg, max < %.1f deg (after %.1f s), final < %.1f deg on every joint; |tau|, |qd|, q within the yaml limits%s\n",
              ok ? "ok" : "FAIL", tol.rms, tol.max, kSettle, tol.final, run.finite ? "" : "; NaN or no finite rollout cost");
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : ".";
  std::filesystem::create_directories(dir);
  Limits lim;
  try {
    lim = load_limits();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  Vec sigma;
  {
    std::array<double, kN * kN> M;
    const Vec q0 = reference(0).q;
    ur3::mass_matrix(q0.data(), M.data());
    for (std::size_t j = 0; j < kN; ++j) sigma[j] = kSigmaAcc * M[j * kN + j];
  }
  std::printf("MPPI on the UR3: K = %zu rollouts x H = %zu steps of %.0f ms (%.2f s ahead), one batched FD call (padded(K) = %zu) per step\n",
              kRollouts, kHorizon, 1e3 * kControlDt, kHorizon * kControlDt, kStride);
  std::printf("lambda = %g, gamma = lambda (1 - %g), sigma = (", kLambda, kAlpha);
  for (std::size_t j = 0; j < kN; ++j) std::printf("%s%.3g", j ? ", " : "", sigma[j]);
  std::printf(") N m; plant RK4 %.0f Hz, control %.0f Hz, %.1f s\n", 1 / kPlantDt, 1 / kControlDt, kDuration);

  const Run grav = simulate(Baseline::kGravity, lim, sigma, true);
  const Run ff = simulate(Baseline::kFeedforward, lim, sigma, false);

  std::FILE* sum = std::fopen((dir / "summary.csv").c_str(), "w");
  if (!sum) return 2;
  std::fprintf(sum, "baseline,joint,rms_deg,max_deg,final_deg,peak_tau,limit_tau,peak_qd,limit_qd\n");
  bool ok = report("gravity", grav, kGravityTol, lim, sum);
  ok = report("feedforward", ff, kFeedforwardTol, lim, sum) && ok;
  std::fclose(sum);

  // Batched vs single-state rollouts.
  const bool agree = grav.checks > 0 && grav.agree.state <= kAgreeTol && grav.agree.cost <= kAgreeTol;
  std::printf("\nbatched vs single-state rollouts on %d cycles (%zu x %zu steps each): largest relative difference of the states %.1e, "
              "of the costs %.1e (tol %.0e): %s\n",
              grav.checks, kRollouts, kHorizon, grav.agree.state, grav.agree.cost, kAgreeTol, agree ? "ok" : "FAIL");
  ok = ok && agree;

  // Timing: printed, never checked (the machine may be loaded).
  auto stats = [](const std::vector<double>& v, double& mean, double& worst) {
    mean = worst = 0;
    for (double s : v) {
      mean += s;
      worst = std::max(worst, s);
    }
    mean /= static_cast<double>(v.size());
  };
  double mean_g, worst_g, mean_f, worst_f;
  stats(grav.compute_s, mean_g, worst_g);
  stats(ff.compute_s, mean_f, worst_f);
  const double n_fd = static_cast<double>(grav.checks) * kRollouts * kHorizon;
  std::printf("\ntiming (printed, not checked), batch lanes %zu:\n", ur3::batch::kLanes);
  std::printf("  MPPI compute per control cycle (sampling + batched rollouts + update), against the %.0f ms period:\n", 1e3 * kControlDt);
  std::printf("    gravity run     mean %.3f ms, max %.3f ms (%.0f %% of the period on average): sampling %.3f, rollouts %.3f, update %.3f\n",
              1e3 * mean_g, 1e3 * worst_g, 100 * mean_g / kControlDt, 1e3 * grav.t_sample / kCycles, 1e3 * grav.t_rollouts / kCycles,
              1e3 * grav.t_update / kCycles);
  std::printf("    feedforward run mean %.3f ms, max %.3f ms\n", 1e3 * mean_f, 1e3 * worst_f);
  std::printf("  the rollouts alone (%zu FD steps, integration and cost) on the %d check cycles:\n", kRollouts * kHorizon, grav.checks);
  std::printf("    batched      %.3f ms a cycle (%.1f ns per state-step)\n", 1e3 * grav.t_batched / grav.checks, 1e9 * grav.t_batched / n_fd);
  std::printf("    single-state %.3f ms a cycle (%.1f ns per state-step): %.2fx the batched\n", 1e3 * grav.t_single / grav.checks,
              1e9 * grav.t_single / n_fd, grav.t_single / grav.t_batched);

  // The time series: the reference and both runs at 1 kHz; the cycles' compute time.
  std::FILE* csv = std::fopen((dir / "tracking.csv").c_str(), "w");
  std::FILE* cyc = std::fopen((dir / "cycles.csv").c_str(), "w");
  if (!csv || !cyc) return 2;
  std::fprintf(csv, "t");
  for (const char* p : {"q_ref", "q", "tau", "q_ff", "tau_ff"})
    for (std::size_t j = 1; j <= kN; ++j) std::fprintf(csv, ",%s%zu", p, j);
  std::fprintf(csv, "\n");
  for (std::size_t i = 0; i < grav.q.size(); ++i) {
    const double t = static_cast<double>(i) * kPlantDt;
    const Vec q_ref = reference(t).q;
    std::fprintf(csv, "%.3f", t);
    for (const Vec* v : {&q_ref, &grav.q[i], &grav.tau[i], &ff.q[i], &ff.tau[i]})
      for (double val : *v) std::fprintf(csv, ",%.7g", val);
    std::fprintf(csv, "\n");
  }
  std::fclose(csv);
  std::fprintf(cyc, "t,compute_ms,ess,compute_ms_ff,ess_ff\n");
  for (std::size_t c = 0; c < static_cast<std::size_t>(kCycles); ++c)
    std::fprintf(cyc, "%.2f,%.4f,%.1f,%.4f,%.1f\n", static_cast<double>(c) * kControlDt, 1e3 * grav.compute_s[c], grav.ess[c],
                 1e3 * ff.compute_s[c], ff.ess[c]);
  std::fclose(cyc);

  std::printf("%s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}
