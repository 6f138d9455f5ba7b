// Seed 002 — simplified PUMA (3-DOF articulated arm): the generated kernels of
// models/puma3_simplified.yaml against the closed forms printed in the source report
// (/work/shared/seeds/002_d29f3d1e240c139d.txt): forward kinematics (eqs. 1-3), the Jacobian
// (eq. 4), and the dynamic model M(q) q̈ + b(q, q̇) q̇ + f(q) = τ (eq. 14 with its printed m_ij,
// b_ij and f).
//
// Joint coordinates. The report's θ1 turns the arm clockwise seen from above (Px = ρ sin θ1,
// Py = ρ cos θ1), i.e. about -z; the model's joint 1 turns about the base's +z with a 90° offset
// so that its zero pose is the report's. Hence
//     θ1 = -q1,  θ2 = q2,  θ3 = q3,
// and with S = diag(-1, 1, 1):  θ = S q,  θ̇ = S q̇,  θ̈ = S q̈,  J_q = J_θ S,
// M_q = S M_θ S,  V_q = S V_θ,  G_q = S G_θ,  τ_q = S τ_θ.
//
// Every parameter value is read from the YAML model; none is repeated here.

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "gendyn/model/load.hpp"
#include "puma3_simplified.hpp"

namespace {

constexpr int kN = puma3_simplified::kDof;
constexpr double kPi = 3.14159265358979323846;
using Vec = std::array<double, kN>;
using Mat = std::array<double, kN * kN>;  // row-major
const Vec kS = {-1.0, 1.0, 1.0};          // θ = S q

struct PumaParams {
  double g, l1, l2, l3, m2, m3, r2, r3, I1, I2, I3;
};

double param(const gendyn::model::RobotModel& model, const char* name) {
  const auto* p = model.find_parameter(name);
  INFO("parameter " << name);
  REQUIRE(p != nullptr);
  return p->value;
}

PumaParams load_params() {
  const auto model = gendyn::model::load_model(GENDYN_MODELS_DIR "/puma3_simplified.yaml");
  REQUIRE(model.dof() == kN);
  PumaParams p{};
  p.g = param(model, "g");
  p.l1 = param(model, "l1");
  p.l2 = param(model, "l2");
  p.l3 = param(model, "l3");
  p.m2 = param(model, "m2");
  p.m3 = param(model, "m3");
  p.r2 = param(model, "r2");
  p.r3 = param(model, "r3");
  p.I1 = param(model, "I1");
  p.I2 = param(model, "I2");
  p.I3 = param(model, "I3");
  return p;
}

bool close(double a, double b, double tol = 1e-9) {
  return std::abs(a - b) <= tol * (1.0 + std::abs(b));
}

void check_vec(const double* got, const Vec& want, const char* what, double tol = 1e-9) {
  for (int i = 0; i < kN; ++i) {
    INFO(what << "[" << i << "]: got " << got[i] << ", want " << want[i]);
    CHECK(close(got[i], want[i], tol));
  }
}

void check_mat(const double* got, const Mat& want, const char* what, double tol = 1e-9) {
  for (int i = 0; i < kN * kN; ++i) {
    INFO(what << "(" << i / kN << "," << i % kN << "): got " << got[i] << ", want " << want[i]);
    CHECK(close(got[i], want[i], tol));
  }
}

struct State {
  Vec q, qd, qdd;
};

std::vector<State> random_states(int count) {
  std::mt19937_64 rng(0x9A3A0002u);
  std::uniform_real_distribution<double> angle(-kPi, kPi), rate(-2.0, 2.0), acc(-5.0, 5.0);
  std::vector<State> out;
  for (int s = 0; s < count; ++s) {
    State st{};
    for (int i = 0; i < kN; ++i) {
      st.q[i] = angle(rng);
      st.qd[i] = rate(rng);
      st.qdd[i] = acc(rng);
    }
    out.push_back(st);
  }
  return out;
}

constexpr int kStates = 64;

Vec to_doc(const Vec& v) { return {kS[0] * v[0], kS[1] * v[1], kS[2] * v[2]}; }

// ---- Eqs. 1-3 ----------------------------------------------------------------------------
//   Px = (l2 cos θ2 + l3 cos(θ2+θ3)) sin θ1
//   Py = (l2 cos θ2 + l3 cos(θ2+θ3)) cos θ1
//   Pz = l2 sin θ2 + l3 sin(θ2+θ3) + l1
std::array<double, 3> doc_position(const PumaParams& p, const Vec& th) {
  const double rho = p.l2 * std::cos(th[1]) + p.l3 * std::cos(th[1] + th[2]);
  return {rho * std::sin(th[0]), rho * std::cos(th[0]),
          p.l2 * std::sin(th[1]) + p.l3 * std::sin(th[1] + th[2]) + p.l1};
}

// ---- Eq. 4, ẋ = J θ̇ (row-major 3x3) ---------------------------------------------------------
//   [ C1(l3C23 + l2C2)   -S1(l3S23 + l2S2)   -l3 S23 S1 ]
//   [ -S1(l3C23 + l2C2)  -C1(l3S23 + l2S2)   -l3 S23 C1 ]
//   [ 0                   l3C23 + l2C2        l3 C23    ]
Mat doc_jacobian(const PumaParams& p, const Vec& th) {
  const double S1 = std::sin(th[0]), C1 = std::cos(th[0]);
  const double S2 = std::sin(th[1]), C2 = std::cos(th[1]);
  const double S23 = std::sin(th[1] + th[2]), C23 = std::cos(th[1] + th[2]);
  const double rho = p.l3 * C23 + p.l2 * C2, h = p.l3 * S23 + p.l2 * S2;
  return {C1 * rho,  -S1 * h, -p.l3 * S23 * S1,
          -S1 * rho, -C1 * h, -p.l3 * S23 * C1,
          0,         rho,     p.l3 * C23};
}

// ---- Eq. 14: M(q) q̈ + b(q, q̇) q̇ + f(q) = τ, as printed (in the report's θ) ----------------
//   a1 = m2 r2² + m3 l2²,  a2 = m3 r3²,  a3 = m3 r3 l2,  b1 = (m2 r2 + m3 l2) g,  b2 = m3 r3 g
//   m11 = a1 cos² q2 + a2 cos²(q2+q3) + 2 a3 cos q2 cos(q2+q3) + I1
//   m22 = a1 + a2 + 2 a3 cos q3 + I2,  m33 = a2 + I3,  m23 = m32 = a2 + a3 cos q3,
//   m12 = m21 = m13 = m31 = 0
//   b11 = -1/2 a1 q̇2 sin 2q2 - 1/2 a2 (q̇2+q̇3) sin(2q2+2q3) - a3 q̇2 sin(2q2+q3)
//         - a3 q̇3 cos q2 sin(q2+q3)
//   b12 = -1/2 a1 q̇1 sin 2q2 - 1/2 a2 q̇1 sin(2q2+2q3) - a3 q̇1 sin(2q2+q3)
//   b13 = -1/2 a2 q̇1 sin(2q2+2q3) - a3 q̇1 cos q2 sin(q2+q3)
//   b21 = -b12,  b22 = -a3 q̇3 sin q3,  b23 = -a3 (q̇2+q̇3) sin q3,
//   b31 = -b13,  b32 = a3 q̇2 sin q3,  b33 = 0
//   f = [0;  b1 cos q2 + b2 cos(q2+q3);  b2 cos(q2+q3)]
// All of these are legible and agree with a re-derivation for point masses at the COMs plus
// constant inertias I_i on the diagonal (b q̇ equals the Christoffel-symbol form of M; f = ∂P/∂q
// with gravity along -z), so nothing is corrected. The I_i are modelled in the YAML as rotor
// inertias (gear ratio 1), the only physical element that enters M on the diagonal alone.
// (The "Regressor Matrix" section is not tested: it is OCR-garbled and its G block, written with
// sin q2 · g/2, contradicts the printed f(q).)
struct Doc {
  double a1, a2, a3, b1, b2;
};

Doc doc_constants(const PumaParams& p) {
  return {p.m2 * p.r2 * p.r2 + p.m3 * p.l2 * p.l2, p.m3 * p.r3 * p.r3, p.m3 * p.r3 * p.l2,
          (p.m2 * p.r2 + p.m3 * p.l2) * p.g, p.m3 * p.r3 * p.g};
}

Mat doc_M(const PumaParams& p, const Vec& q) {
  const Doc d = doc_constants(p);
  const double c2 = std::cos(q[1]), c23 = std::cos(q[1] + q[2]), c3 = std::cos(q[2]);
  const double m11 = d.a1 * c2 * c2 + d.a2 * c23 * c23 + 2 * d.a3 * c2 * c23 + p.I1;
  const double m22 = d.a1 + d.a2 + 2 * d.a3 * c3 + p.I2;
  const double m33 = d.a2 + p.I3;
  const double m23 = d.a2 + d.a3 * c3;
  return {m11, 0, 0, 0, m22, m23, 0, m23, m33};
}

Mat doc_b(const PumaParams& p, const Vec& q, const Vec& qd) {
  const Doc d = doc_constants(p);
  const double q2 = q[1], q3 = q[2];
  const double s22 = std::sin(2 * q2), s2233 = std::sin(2 * q2 + 2 * q3);
  const double s223 = std::sin(2 * q2 + q3), c2s23 = std::cos(q2) * std::sin(q2 + q3);
  const double s3 = std::sin(q3);
  const double b11 = -0.5 * d.a1 * qd[1] * s22 - 0.5 * d.a2 * (qd[1] + qd[2]) * s2233 -
                     d.a3 * qd[1] * s223 - d.a3 * qd[2] * c2s23;
  const double b12 = -0.5 * d.a1 * qd[0] * s22 - 0.5 * d.a2 * qd[0] * s2233 - d.a3 * qd[0] * s223;
  const double b13 = -0.5 * d.a2 * qd[0] * s2233 - d.a3 * qd[0] * c2s23;
  const double b21 = -b12, b22 = -d.a3 * qd[2] * s3, b23 = -d.a3 * (qd[1] + qd[2]) * s3;
  const double b31 = -b13, b32 = d.a3 * qd[1] * s3, b33 = 0;
  return {b11, b12, b13, b21, b22, b23, b31, b32, b33};
}

Vec doc_f(const PumaParams& p, const Vec& q) {
  const Doc d = doc_constants(p);
  const double c2 = std::cos(q[1]), c23 = std::cos(q[1] + q[2]);
  return {0, d.b1 * c2 + d.b2 * c23, d.b2 * c23};
}

Vec mat_vec(const Mat& m, const Vec& v) {
  Vec r{};
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j) r[i] += m[kN * i + j] * v[j];
  return r;
}

// The model-coordinate closed forms: M_q = S M_θ S, V_q = S b(θ, θ̇) θ̇, G_q = S f(θ).
struct Closed {
  Mat M;
  Vec V, G;
};

Closed closed_form(const PumaParams& p, const Vec& q, const Vec& qd) {
  const Vec th = to_doc(q), thd = to_doc(qd);
  const Mat Mth = doc_M(p, th);
  const Vec Vth = mat_vec(doc_b(p, th, thd), thd);
  const Vec Gth = doc_f(p, th);
  Closed c{};
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) c.M[kN * i + j] = kS[i] * Mth[kN * i + j] * kS[j];
    c.V[i] = kS[i] * Vth[i];
    c.G[i] = kS[i] * Gth[i];
  }
  return c;
}

std::array<double, 3> tool_position(const Vec& q) {
  std::array<double, 16 * puma3_simplified::kFrames> T{};
  puma3_simplified::transforms(q.data(), T.data());
  const double* tool = &T[16 * (puma3_simplified::kFrames - 1)];
  return {tool[3], tool[7], tool[11]};
}

}  // namespace

TEST_CASE("puma3_simplified: transforms reproduce the report's eqs. 1-3",
          "[seeds][puma3_simplified][kinematics]") {
  const PumaParams p = load_params();
  STATIC_REQUIRE(puma3_simplified::kFrames == kN + 1);
  for (const State& s : random_states(kStates)) {
    INFO("q = " << s.q[0] << ", " << s.q[1] << ", " << s.q[2]);
    std::array<double, 16 * puma3_simplified::kFrames> T{};
    puma3_simplified::transforms(s.q.data(), T.data());
    const auto P = doc_position(p, to_doc(s.q));
    // Frame 3 is at the arm's tip and the tool transform is the identity: both are the point P.
    for (int f : {2, 3}) {
      const double* Tf = &T[16 * f];
      INFO("frame index " << f);
      CHECK(close(Tf[3], P[0]));
      CHECK(close(Tf[7], P[1]));
      CHECK(close(Tf[11], P[2]));
      // a proper homogeneous transform
      CHECK(close(Tf[12], 0.0));
      CHECK(close(Tf[13], 0.0));
      CHECK(close(Tf[14], 0.0));
      CHECK(close(Tf[15], 1.0));
    }
    // The shoulder (frame 1) sits on axis 1 at height l1 (eq. 3 at l2 = l3 = 0).
    CHECK(close(T[3], 0.0));
    CHECK(close(T[7], 0.0));
    CHECK(close(T[11], p.l1));
  }
}

TEST_CASE("puma3_simplified: the kernels' tool position has the report's Jacobian (eq. 4)",
          "[seeds][puma3_simplified][kinematics]") {
  const PumaParams p = load_params();
  const double h = 1e-6;
  for (const State& s : random_states(kStates)) {
    INFO("q = " << s.q[0] << ", " << s.q[1] << ", " << s.q[2]);
    const Mat Jth = doc_jacobian(p, to_doc(s.q));
    for (int j = 0; j < kN; ++j) {
      Vec qp = s.q, qm = s.q;
      qp[j] += h;
      qm[j] -= h;
      const auto pp = tool_position(qp), pm = tool_position(qm);
      for (int r = 0; r < 3; ++r) {
        const double numeric = (pp[r] - pm[r]) / (2 * h);  // ∂P_r/∂q_j = J_θ(r, j) S_j
        INFO("J(" << r << "," << j << "): finite difference " << numeric << ", eq. 4 "
                  << Jth[kN * r + j] * kS[j]);
        CHECK(std::abs(numeric - Jth[kN * r + j] * kS[j]) <= 1e-7);
      }
    }
  }
}

TEST_CASE("puma3_simplified: mass_matrix and gravity match the report's M(q) and f(q)",
          "[seeds][puma3_simplified][dynamics]") {
  const PumaParams p = load_params();
  for (const State& s : random_states(kStates)) {
    INFO("q = " << s.q[0] << ", " << s.q[1] << ", " << s.q[2]);
    const Closed want = closed_form(p, s.q, s.qd);
    Mat M{};
    Vec G{};
    puma3_simplified::mass_matrix(s.q.data(), M.data());
    puma3_simplified::gravity(s.q.data(), G.data());
    check_mat(M.data(), want.M, "M");
    check_vec(G.data(), want.G, "G");
  }
}

TEST_CASE("puma3_simplified: dynamics() returns the report's M, b q̇, f and F = 0 without loads",
          "[seeds][puma3_simplified][dynamics]") {
  const PumaParams p = load_params();
  const std::array<double, 3> zero3{0.0, 0.0, 0.0};
  for (const State& s : random_states(kStates)) {
    INFO("q = " << s.q[0] << ", " << s.q[1] << ", " << s.q[2] << "; qd = " << s.qd[0] << ", "
                << s.qd[1] << ", " << s.qd[2]);
    const Closed want = closed_form(p, s.q, s.qd);
    Mat M{};
    Vec V{}, G{}, F{};
    puma3_simplified::dynamics(s.q.data(), s.qd.data(), zero3.data(), zero3.data(), zero3.data(),
                               M.data(), V.data(), G.data(), F.data());
    check_mat(M.data(), want.M, "M");
    check_vec(V.data(), want.V, "V");
    check_vec(G.data(), want.G, "G");
    // No friction in the model; base acceleration and tool wrench are zero.
    check_vec(F.data(), {0.0, 0.0, 0.0}, "F");
  }
}

TEST_CASE("puma3_simplified: inverse_dynamics equals the report's τ = M q̈ + b q̇ + f",
          "[seeds][puma3_simplified][dynamics]") {
  const PumaParams p = load_params();
  for (const State& s : random_states(kStates)) {
    INFO("q = " << s.q[0] << ", " << s.q[1] << ", " << s.q[2]);
    const Vec th = to_doc(s.q), thd = to_doc(s.qd), thdd = to_doc(s.qdd);
    const Vec Mq = mat_vec(doc_M(p, th), thdd), bq = mat_vec(doc_b(p, th, thd), thd);
    const Vec f = doc_f(p, th);
    Vec want{};
    for (int i = 0; i < kN; ++i) want[i] = kS[i] * (Mq[i] + bq[i] + f[i]);  // τ_q = S τ_θ
    Vec tau{};
    puma3_simplified::inverse_dynamics(s.q.data(), s.qd.data(), s.qdd.data(), tau.data());
    check_vec(tau.data(), want, "tau");
  }
}

TEST_CASE("puma3_simplified: M(0) is the report's Mhat and G(0) its rounded Ghat",
          "[seeds][puma3_simplified][dynamics]") {
  // The report's robust inverse-dynamics controller uses Mhat = [3.5 0 0; 0 3.5 0.75;
  // 0 0.75 1.25] and Ghat = [0; 20; 5]: these are M and G at the zero pose for its nominal
  // parameters (theta = [a1; a2; a3; I1; I2; I3] = [1.25; 0.25; 0.5; 1; 1; 1]), Ghat rounded
  // (exactly [0; 2g; g/2]). This checks the YAML's nominal values against the report's numbers.
  const Vec q0{0.0, 0.0, 0.0};
  Mat M{};
  Vec G{};
  puma3_simplified::mass_matrix(q0.data(), M.data());
  puma3_simplified::gravity(q0.data(), G.data());
  check_mat(M.data(), {3.5, 0, 0, 0, 3.5, 0.75, 0, 0.75, 1.25}, "M(0) vs Mhat", 1e-12);
  CHECK(std::abs(G[0]) <= 1e-12);
  CHECK(G[1] == Approx(20.0).epsilon(0.025));
  CHECK(G[2] == Approx(5.0).epsilon(0.025));
}
