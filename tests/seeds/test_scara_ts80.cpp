// Seed 001 — Stäubli TS80 SCARA (R R P R): the generated kernels of models/scara_ts80.yaml against
// the closed forms printed in the source document ("Kinematic and Dynamic Model of Robot",
// /work/shared/seeds/001_da8ee49956e2811a.txt): the link transforms and end-effector pose of its
// Appendix A / section 4.1, and the mass matrix, velocity vector and gravity vector of its
// Appendix C ("Elements of Mass Matrix", "Elements of V", "Elements of G").
//
// Joint coordinates: the model uses the document's own (modified-DH) frames and joint variables,
// q = (θ1, θ2, d3, θ4), so no conversion is needed.
//
// Every parameter value is read from the YAML model; none is repeated here.

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "gendyn/model/load.hpp"
#include "scara_ts80.hpp"

namespace {

constexpr int kN = scara_ts80::kDof;
constexpr double kPi = 3.14159265358979323846;
using Mat4 = std::array<double, 16>;  // row-major homogeneous transform

struct Ts80Params {
  double g, h1, l1, l2, stroke;
  double m1, m2, m3, m4;          // inner arm, outer arm, quill, flange + load
  double I1zz, I2zz, I3zz, I4zz;  // inertia about the vertical axis through each COM
};

double param(const gendyn::model::RobotModel& model, const char* name) {
  const auto* p = model.find_parameter(name);
  INFO("parameter " << name);
  REQUIRE(p != nullptr);
  return p->value;
}

Ts80Params load_params() {
  const auto model = gendyn::model::load_model(GENDYN_MODELS_DIR "/scara_ts80.yaml");
  REQUIRE(model.dof() == kN);
  Ts80Params p{};
  p.g = param(model, "g");
  p.h1 = param(model, "h1");
  p.l1 = param(model, "l1");
  p.l2 = param(model, "l2");
  p.stroke = param(model, "stroke");
  p.m1 = param(model, "m1");
  p.m2 = param(model, "m2");
  p.m3 = param(model, "m3");
  p.m4 = param(model, "m4");
  p.I1zz = param(model, "I1zz");
  p.I2zz = param(model, "I2zz");
  p.I3zz = param(model, "I3zz");
  p.I4zz = param(model, "I4zz");
  return p;
}

bool close(double a, double b, double tol = 1e-9) {
  return std::abs(a - b) <= tol * (1.0 + std::abs(b));
}

Mat4 mul(const Mat4& a, const Mat4& b) {
  Mat4 c{};
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 4; ++j) c[4 * r + j] += a[4 * r + k] * b[4 * k + j];
  return c;
}

void check_mat4(const double* got, const Mat4& want, const char* what) {
  for (int i = 0; i < 16; ++i) {
    INFO(what << " entry (" << i / 4 << "," << i % 4 << "): got " << got[i] << ", want "
              << want[i]);
    CHECK(close(got[i], want[i]));
  }
}

struct State {
  std::array<double, kN> q, qd, qdd;
};

// Random states: θ1, θ2, θ4 in [-π, π], d3 within the stroke, rates in [-2, 2], accelerations in
// [-5, 5]. Fixed seed: reproducible.
std::vector<State> random_states(const Ts80Params& p, int count) {
  std::mt19937_64 rng(0x5CA7A001u);
  std::uniform_real_distribution<double> angle(-kPi, kPi), stroke(0.0, p.stroke),
      rate(-2.0, 2.0), acc(-5.0, 5.0);
  std::vector<State> out;
  for (int s = 0; s < count; ++s) {
    State st{};
    for (int i = 0; i < kN; ++i) {
      st.q[i] = (i == 2) ? stroke(rng) : angle(rng);
      st.qd[i] = rate(rng);
      st.qdd[i] = acc(rng);
    }
    out.push_back(st);
  }
  return out;
}

constexpr int kStates = 64;

// ---- Appendix A: the document's link transforms, printed and legible -------------------------
//   T01 = {{c1,-s1,0,0},{s1,c1,0,0},{0,0,1,h1},{0,0,0,1}}
//   T12 = {{c2,-s2,0,l1},{s2,c2,0,0},{0,0,1,0},{0,0,0,1}}
//   T23 = {{1,0,0,l2},{0,-1,0,0},{0,0,-1,-d3},{0,0,0,1}}
//   T34 = {{c4,-s4,0,0},{s4,c4,0,0},{0,0,1,0},{0,0,0,1}}
Mat4 doc_T01(const Ts80Params& p, double t1) {
  return {std::cos(t1), -std::sin(t1), 0, 0, std::sin(t1), std::cos(t1), 0, 0,
          0, 0, 1, p.h1, 0, 0, 0, 1};
}
Mat4 doc_T12(const Ts80Params& p, double t2) {
  return {std::cos(t2), -std::sin(t2), 0, p.l1, std::sin(t2), std::cos(t2), 0, 0,
          0, 0, 1, 0, 0, 0, 0, 1};
}
Mat4 doc_T23(const Ts80Params& p, double d3) {
  return {1, 0, 0, p.l2, 0, -1, 0, 0, 0, 0, -1, -d3, 0, 0, 0, 1};
}
Mat4 doc_T34(double t4) {
  return {std::cos(t4), -std::sin(t4), 0, 0, std::sin(t4), std::cos(t4), 0, 0,
          0, 0, 1, 0, 0, 0, 0, 1};
}
// Section 4.1 / Appendix A, TS04 in closed form:
//   r11 = cos(θ1+θ2-θ4), r12 = sin(θ1+θ2-θ4), r21 = sin(θ1+θ2-θ4), r22 = -cos(θ1+θ2-θ4),
//   r33 = -1, r13 = r23 = r31 = r32 = 0,
//   px = l1 cos θ1 + l2 cos(θ1+θ2), py = l1 sin θ1 + l2 sin(θ1+θ2), pz = -d3 + h1.
Mat4 doc_TS04(const Ts80Params& p, const std::array<double, kN>& q) {
  const double t1 = q[0], t2 = q[1], d3 = q[2], t4 = q[3];
  const double a = t1 + t2 - t4;
  return {std::cos(a), std::sin(a),  0,  p.l1 * std::cos(t1) + p.l2 * std::cos(t1 + t2),
          std::sin(a), -std::cos(a), 0,  p.l1 * std::sin(t1) + p.l2 * std::sin(t1 + t2),
          0,           0,            -1, -d3 + p.h1,
          0,           0,            0,  1};
}

// ---- Appendix C: M, V, G ---------------------------------------------------------------------
// Printed (the document's masses: m2 = inner arm of length L1, m3 = outer arm of length L2):
//   m11 = 9/4 L2² m3 + L1² (5/4 m2 + m3) + L1 (L1 m2 + 3 L2 m3) cos θ2
//   m12 = m21 = 1/4 (L1² m2 + 9 L2² m3 + 2 L1 (L1 m2 + 3 L2 m3) cos θ2)
//   m22 = 1/4 (L1² m2 + 9 L2² m3),  m33 = m3,  m13 = m23 = m31 = m32 = 0
//   v1 = -1/2 L1 (L1 m2 + 3 L2 m3) sin θ2 θ̇2 (2 θ̇1 + θ̇2),  v2 = 1/2 L1 (L1 m2 + 3 L2 m3) sin θ2 θ̇1²,
//   v3 = 0;   g1 = g2 = 0,  g3 = g m3;   τ4 = 0.
// That is M11 = α + 2β cos θ2, M12 = δ + β cos θ2, M22 = δ, V1 = -β sin θ2 θ̇2 (2θ̇1 + θ̇2),
// V2 = β sin θ2 θ̇1², with the printed α, β, δ. The structure is right; four things are corrected
// here (each follows from re-deriving the physics, and the scratch cross-check confirmed the
// corrected form against a numeric Newton–Euler / energy computation of the YAML model):
//  1. COM placement. The document's COM vectors (P2c2 = (L1/2,0,0), P3c3 = (L2/2,0,0)) are the
//     midpoints of the segments ENDING at frames 2 and 3 but are attached to frames 2 and 3,
//     i.e. half a link too far out: that is where the 5/4 L1² and 9/4 L2² come from. With each
//     arm's COM at its own middle (model: inner arm in frame 1 at l1/2, outer arm in frame 2 at
//     l2/2): β = l1 l2 (m2/2 + m34), α = m1 l1²/4 + m2 (l1² + l2²/4) + m34 (l1² + l2²) + ΣIzz,
//     δ = m2 l2²/4 + m34 l2² + I2zz + I3zz + I4zz   (model masses, m34 = m3 + m4).
//  2. The mass beyond the elbow. The document's inward recursion starts from f44 = n44 = 0
//     without adding link 4's own F44, N44, so the quill/tool mass appears nowhere (and its
//     m33 = m3 is only the document's "link 3"). Here the quill (m3) and flange + load (m4) both
//     ride on axis 3: they add m34 l2² etc. above and M33 = m34.
//  3. Gravity sign. The document includes gravity with v̇0 = (0,0,-g); Craig's trick needs the
//     base accelerated UP, v̇0 = (0,0,+g). Gravity pulls the quill along +d3 (downwards, since
//     pz = h1 - d3), so the force that holds it is G3 = ∂P/∂d3 = -(m3 + m4) g, not +g m3.
//  4. Inertia. The document uses zero inertia tensors; the model's links have full tensors, so
//     each Izz about the vertical adds to α and δ, and the flange's spin about z4 (which points
//     down: ω4z = θ̇1 + θ̇2 - θ̇4, the document's ω44 = (0,0,-θ̇1-θ̇2+θ̇4)) gives
//     M44 = I4zz, M14 = M24 = -I4zz; τ4 = 0 only because the document's I4 = 0.
// V3 = V4 = 0, G1 = G2 = G4 = 0 and M13 = M23 = M34 = 0 hold as printed.
struct Closed {
  std::array<double, kN * kN> M;
  std::array<double, kN> V, G;
};

Closed closed_form(const Ts80Params& p, const std::array<double, kN>& q,
                   const std::array<double, kN>& qd) {
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  const double m34 = p.m3 + p.m4;
  const double Ioz = p.I2zz + p.I3zz + p.I4zz;  // everything turned by joint 2
  const double alpha = p.m1 * p.l1 * p.l1 / 4 + p.m2 * (p.l1 * p.l1 + p.l2 * p.l2 / 4) +
                       m34 * (p.l1 * p.l1 + p.l2 * p.l2) + p.I1zz + Ioz;
  const double beta = p.l1 * p.l2 * (p.m2 / 2 + m34);
  const double delta = p.m2 * p.l2 * p.l2 / 4 + m34 * p.l2 * p.l2 + Ioz;
  Closed c{};
  c.M = {alpha + 2 * beta * c2, delta + beta * c2, 0,   -p.I4zz,
         delta + beta * c2,     delta,             0,   -p.I4zz,
         0,                     0,                 m34, 0,
         -p.I4zz,               -p.I4zz,           0,   p.I4zz};
  c.V = {-beta * s2 * qd[1] * (2 * qd[0] + qd[1]), beta * s2 * qd[0] * qd[0], 0, 0};
  c.G = {0, 0, -m34 * p.g, 0};
  return c;
}

void check_vec(const double* got, const std::array<double, kN>& want, const char* what) {
  for (int i = 0; i < kN; ++i) {
    INFO(what << "[" << i << "]: got " << got[i] << ", want " << want[i]);
    CHECK(close(got[i], want[i]));
  }
}

void check_mat(const double* got, const std::array<double, kN * kN>& want, const char* what) {
  for (int i = 0; i < kN * kN; ++i) {
    INFO(what << "(" << i / kN << "," << i % kN << "): got " << got[i] << ", want " << want[i]);
    CHECK(close(got[i], want[i]));
  }
}

}  // namespace

TEST_CASE("scara_ts80: transforms reproduce the document's T01, T02, T03 and TS04",
          "[seeds][scara_ts80][kinematics]") {
  const Ts80Params p = load_params();
  STATIC_REQUIRE(scara_ts80::kFrames == kN + 1);
  for (const State& s : random_states(p, kStates)) {
    INFO("q = " << s.q[0] << ", " << s.q[1] << ", " << s.q[2] << ", " << s.q[3]);
    std::array<double, 16 * scara_ts80::kFrames> T{};
    scara_ts80::transforms(s.q.data(), T.data());
    const Mat4 T01 = doc_T01(p, s.q[0]);
    const Mat4 T02 = mul(T01, doc_T12(p, s.q[1]));
    const Mat4 T03 = mul(T02, doc_T23(p, s.q[2]));
    const Mat4 T04 = mul(T03, doc_T34(s.q[3]));
    check_mat4(&T[0], T01, "frame 1 vs T01");
    check_mat4(&T[16], T02, "frame 2 vs T01.T12");
    check_mat4(&T[32], T03, "frame 3 vs T01.T12.T23");
    check_mat4(&T[48], T04, "frame 4 vs T01.T12.T23.T34");
    // The printed closed form of TS04; the model's tool transform is the identity, so the tool
    // frame is the document's end-effector frame 4.
    check_mat4(&T[48], doc_TS04(p, s.q), "frame 4 vs TS04");
    check_mat4(&T[64], doc_TS04(p, s.q), "tool vs TS04");
  }
}

TEST_CASE("scara_ts80: mass_matrix and gravity match the (corrected) closed-form M and G",
          "[seeds][scara_ts80][dynamics]") {
  const Ts80Params p = load_params();
  for (const State& s : random_states(p, kStates)) {
    INFO("q = " << s.q[0] << ", " << s.q[1] << ", " << s.q[2] << ", " << s.q[3]);
    const Closed want = closed_form(p, s.q, s.qd);
    std::array<double, kN * kN> M{};
    std::array<double, kN> G{};
    scara_ts80::mass_matrix(s.q.data(), M.data());
    scara_ts80::gravity(s.q.data(), G.data());
    check_mat(M.data(), want.M, "M");
    check_vec(G.data(), want.G, "G");
  }
}

TEST_CASE("scara_ts80: dynamics() returns the closed-form M, V, G and F = 0 without loads",
          "[seeds][scara_ts80][dynamics]") {
  const Ts80Params p = load_params();
  const std::array<double, 3> zero3{0.0, 0.0, 0.0};
  for (const State& s : random_states(p, kStates)) {
    INFO("q = " << s.q[0] << ", " << s.q[1] << ", " << s.q[2] << ", " << s.q[3]
                << "; qd = " << s.qd[0] << ", " << s.qd[1] << ", " << s.qd[2] << ", "
                << s.qd[3]);
    const Closed want = closed_form(p, s.q, s.qd);
    std::array<double, kN * kN> M{};
    std::array<double, kN> V{}, G{}, F{};
    scara_ts80::dynamics(s.q.data(), s.qd.data(), zero3.data(), zero3.data(), zero3.data(),
                         M.data(), V.data(), G.data(), F.data());
    check_mat(M.data(), want.M, "M");
    check_vec(V.data(), want.V, "V");
    check_vec(G.data(), want.G, "G");
    // The model has no friction, and base acceleration and tool wrench are zero.
    check_vec(F.data(), {0.0, 0.0, 0.0, 0.0}, "F");
  }
}

TEST_CASE("scara_ts80: inverse_dynamics equals the closed-form M qdd + V + G",
          "[seeds][scara_ts80][dynamics]") {
  const Ts80Params p = load_params();
  for (const State& s : random_states(p, kStates)) {
    INFO("q = " << s.q[0] << ", " << s.q[1] << ", " << s.q[2] << ", " << s.q[3]);
    const Closed c = closed_form(p, s.q, s.qd);
    std::array<double, kN> want{};
    for (int i = 0; i < kN; ++i) {
      want[i] = c.V[i] + c.G[i];
      for (int j = 0; j < kN; ++j) want[i] += c.M[kN * i + j] * s.qdd[j];
    }
    std::array<double, kN> tau{};
    scara_ts80::inverse_dynamics(s.q.data(), s.qd.data(), s.qdd.data(), tau.data());
    check_vec(tau.data(), want, "tau");
  }
}
