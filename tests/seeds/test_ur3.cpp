// Seed 004 — UR3-class 6-DOF arm of the can-picking simulation
// (/work/shared/seeds/004_3782f9921bb59d14.txt): the generated kernels of models/ur3.yaml against
// the document's DH table (standard DH, A_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)), multiplied out
// here, and the gravity load computed here from the model's masses and centres of mass.
//
// The DH table is the document's (the numbers below); the inertial data are read from the YAML.

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "gendyn/model/load.hpp"
#include "ur3.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kN = 6;
constexpr int kStates = 60;

using Mat4 = std::array<double, 16>;  // row-major homogeneous transform
using Vec3 = std::array<double, 3>;
using Vec6 = std::array<double, kN>;

// The document's DH table ("DH Parameters"): theta = q_i, d, a, alpha.
constexpr double kD[kN] = {0.1519, 0, 0, 0.11235, 0.08535, 0.0819};
constexpr double kA[kN] = {0, -0.2436, -0.2132, 0, 0, 0};
constexpr double kAlpha[kN] = {kPi / 2, 0, 0, kPi / 2, -kPi / 2, 0};

bool close(double a, double b, double tol = 1e-10) {
  return std::abs(a - b) <= tol * std::max(1.0, std::abs(b));
}

Mat4 mul(const Mat4& a, const Mat4& b) {
  Mat4 c{};
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 4; ++j) c[4 * r + j] += a[4 * r + k] * b[4 * k + j];
  return c;
}

Mat4 identity() {
  Mat4 t{};
  t[0] = t[5] = t[10] = t[15] = 1.0;
  return t;
}

// Standard DH link transform Rz(theta) Tz(d) Tx(a) Rx(alpha), multiplied out.
Mat4 dh(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  return {ct, -st * ca, st * sa,  a * ct,  //
          st, ct * ca,  -ct * sa, a * st,  //
          0,  sa,       ca,       d,       //
          0,  0,        0,        1};
}

// URDF xyz/rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
Mat4 xyz_rpy(const Vec3& p, const Vec3& rpy) {
  const double cr = std::cos(rpy[0]), sr = std::sin(rpy[0]);
  const double cp = std::cos(rpy[1]), sp = std::sin(rpy[1]);
  const double cy = std::cos(rpy[2]), sy = std::sin(rpy[2]);
  return {cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, p[0],  //
          sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr, p[1],  //
          -sp,     cp * sr,                cp * cr,                p[2],  //
          0,       0,                      0,                      1};
}

// Base -> frame i, i = 0..6.
std::array<Mat4, kN + 1> seed_frames(const Vec6& q) {
  std::array<Mat4, kN + 1> t{};
  t[0] = identity();
  for (int i = 0; i < kN; ++i) t[i + 1] = mul(t[i], dh(q[i], kD[i], kA[i], kAlpha[i]));
  return t;
}

struct Inertial {
  double mass[kN];
  Vec3 com[kN];
  Vec3 g;
  Mat4 tool;
};

Inertial load_inertial() {
  const auto model = gendyn::model::load_model(GENDYN_MODELS_DIR "/ur3.yaml");
  REQUIRE(model.dof() == kN);
  REQUIRE(model.convention == gendyn::model::Convention::kDh);
  Inertial in{};
  for (int i = 0; i < kN; ++i) {
    const auto& l = model.links[static_cast<std::size_t>(i)];
    in.mass[i] = l.mass.value;
    in.com[i] = {l.com[0].value, l.com[1].value, l.com[2].value};
  }
  in.g = {model.gravity[0].value, model.gravity[1].value, model.gravity[2].value};
  in.tool = xyz_rpy({model.tool.xyz[0].value, model.tool.xyz[1].value, model.tool.xyz[2].value},
                    {model.tool.rpy[0].value, model.tool.rpy[1].value, model.tool.rpy[2].value});
  return in;
}

// G_j = dP/dq_j with P = -sum_i m_i g . p_ci:  G_j = -sum_{i >= j} m_i g . (z_{j-1} x (p_ci - o_{j-1})).
Vec6 seed_gravity(const Inertial& in, const Vec6& q) {
  const auto t = seed_frames(q);
  std::array<Vec3, kN> pc{};
  for (int i = 0; i < kN; ++i) {
    const Mat4& f = t[i + 1];
    for (int r = 0; r < 3; ++r)
      pc[i][r] = f[4 * r + 0] * in.com[i][0] + f[4 * r + 1] * in.com[i][1] +
                 f[4 * r + 2] * in.com[i][2] + f[4 * r + 3];
  }
  Vec6 g{};
  for (int j = 0; j < kN; ++j) {
    const Mat4& f = t[j];
    const Vec3 z{f[2], f[6], f[10]}, o{f[3], f[7], f[11]};
    for (int i = j; i < kN; ++i) {
      const Vec3 r{pc[i][0] - o[0], pc[i][1] - o[1], pc[i][2] - o[2]};
      const Vec3 zxr{z[1] * r[2] - z[2] * r[1], z[2] * r[0] - z[0] * r[2], z[0] * r[1] - z[1] * r[0]};
      g[j] -= in.mass[i] * (in.g[0] * zxr[0] + in.g[1] * zxr[1] + in.g[2] * zxr[2]);
    }
  }
  return g;
}

std::string show(const Vec6& q) {
  std::ostringstream s;
  s.precision(17);
  s << "q = (";
  for (int i = 0; i < kN; ++i) s << (i ? ", " : "") << q[i];
  s << ")";
  return s.str();
}

void check_frames(const Vec6& q, const Inertial& in) {
  INFO(show(q));
  std::array<double, 16 * (kN + 1)> T{};
  ur3::transforms(q.data(), T.data());
  const auto want = seed_frames(q);
  for (int i = 1; i <= kN; ++i)
    for (int e = 0; e < 16; ++e) {
      INFO("frame " << i << ", entry " << e);
      CHECK(close(T[16 * (i - 1) + e], want[i][e], 1e-12));
    }
  const Mat4 tool = mul(want[kN], in.tool);
  for (int e = 0; e < 16; ++e) {
    INFO("tool frame, entry " << e);
    CHECK(close(T[16 * kN + e], tool[e], 1e-12));
  }
}

std::vector<Vec6> random_states(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  std::vector<Vec6> out(kStates);
  for (auto& q : out)
    for (auto& v : q) v = ang(rng);
  return out;
}

}  // namespace

TEST_CASE("ur3: API shape", "[seed][ur3]") {
  STATIC_REQUIRE(ur3::kDof == kN);
  STATIC_REQUIRE(ur3::kFrames == kN + 1);
}

TEST_CASE("ur3: transforms are the document's DH product", "[seed][ur3]") {
  const Inertial in = load_inertial();
  SECTION("home pose, closed form") {
    // All angles zero: the arm stretched along -x; tool at (a2 + a3, -(d4 + d6), d1 - d5) with
    // x6 = x0, y6 = z0, z6 = -y0.
    const Vec6 q{};
    std::array<double, 16 * (kN + 1)> T{};
    ur3::transforms(q.data(), T.data());
    const double* t6 = T.data() + 16 * (kN - 1);
    const double want[16] = {1, 0, 0,  kA[1] + kA[2],    //
                             0, 0, -1, -(kD[3] + kD[5]),  //
                             0, 1, 0,  kD[0] - kD[4],     //
                             0, 0, 0,  1};
    for (int e = 0; e < 16; ++e) {
      INFO("entry " << e);
      CHECK(std::abs(t6[e] - want[e]) < 1e-12);
    }
    check_frames(q, in);
  }
  SECTION("the document's configurations") {
    // Pick pose Theta_f of the path-generation slide and the controller's target_positions.
    check_frames(Vec6{0, -1.88, -2.14, -2.38, -1.51, 0}, in);
    check_frames(Vec6{1.57, -1.88, -2.14, -2.38, -1.51, 0.5}, in);
    check_frames(Vec6{0, -0.0102, 0.0370, -0.0268, 0, 0}, in);
  }
  SECTION("random configurations") {
    for (const auto& q : random_states(404)) check_frames(q, in);
  }
}

TEST_CASE("ur3: gravity from the model's masses and centres of mass", "[seed][ur3]") {
  const Inertial in = load_inertial();
  auto check = [&](const Vec6& q) {
    INFO(show(q));
    const Vec6 want = seed_gravity(in, q);
    Vec6 g{}, tau{};
    ur3::gravity(q.data(), g.data());
    const Vec6 zero{};
    ur3::inverse_dynamics(q.data(), zero.data(), zero.data(), tau.data());
    const double z3[6] = {0, 0, 0, 0, 0, 0};
    std::array<double, kN * kN> M{};
    Vec6 V{}, G{}, F{};
    ur3::dynamics(q.data(), zero.data(), z3, z3, z3, M.data(), V.data(), G.data(), F.data());
    for (int j = 0; j < kN; ++j) {
      INFO("joint " << j + 1);
      CHECK(close(g[j], want[j], 1e-9));
      CHECK(close(G[j], want[j], 1e-9));
      CHECK(close(tau[j], want[j], 1e-9));  // at rest: tau = G (no friction in this model)
      CHECK(close(V[j], 0.0));
      CHECK(close(F[j], 0.0));
    }
  };
  SECTION("home pose") {
    const Vec6 q{};
    check(q);
    // Axis 1 is vertical, and at home axis 6 is horizontal with link 6's COM on it.
    Vec6 g{};
    ur3::gravity(q.data(), g.data());
    CHECK(std::abs(g[0]) < 1e-12);
    CHECK(std::abs(g[5]) < 1e-12);
    CHECK(g[1] < 0.0);  // dP/dq2 < 0: the stretched-out arm falls towards positive q2
  }
  SECTION("random configurations") {
    for (const auto& q : random_states(9)) check(q);
  }
}

TEST_CASE("ur3: mass matrix is symmetric positive definite", "[seed][ur3]") {
  for (const auto& q : random_states(33)) {
    INFO(show(q));
    std::array<double, kN * kN> M{};
    ur3::mass_matrix(q.data(), M.data());
    for (int r = 0; r < kN; ++r)
      for (int c = 0; c < r; ++c) CHECK(close(M[kN * r + c], M[kN * c + r]));
    // Cholesky succeeds iff M is positive definite.
    std::array<double, kN * kN> L{};
    bool pd = true;
    for (int j = 0; j < kN && pd; ++j) {
      double s = M[kN * j + j];
      for (int k = 0; k < j; ++k) s -= L[kN * j + k] * L[kN * j + k];
      if (s <= 0.0) {
        pd = false;
        break;
      }
      L[kN * j + j] = std::sqrt(s);
      for (int i = j + 1; i < kN; ++i) {
        double t = M[kN * i + j];
        for (int k = 0; k < j; ++k) t -= L[kN * i + k] * L[kN * j + k];
        L[kN * i + j] = t / L[kN * j + j];
      }
    }
    CHECK(pd);
  }
}
