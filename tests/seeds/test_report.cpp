// The report "Prototyping a Robotic Manipulator and Controller" prints gendyn's raw output for its
// three 3-link arms in Appendix A (transform lists dynNFrm, and M, V, G, F of dynNDyn) and the
// one-link motor model tau = Izz*theta_dd + f*theta_d in section 6. These tests check that the
// kernels generated from models/report_*.yaml and models/one_link_motor.yaml reproduce those
// closed forms.
//
// The closed forms below are the report's, written in its names (A2, C3, C4, L2, L3, M2, M3,
// IZZ, J.., K.., GRAVITY; T1, T2, D3 / T3), with the report's conventions: JXY etc. are products
// of inertia (the tensor entry is -JXY), gravity acts along -y of the base. Where the OCR'd
// appendix is garbled or drops terms (e.g. the (C3+D3) parts of model 1's M[0][0], M[1][1] and
// G), the physically correct completion is used; everything the appendix prints consistently
// (M[0][2], M[1][2], M[2][2], G[2], V[2], the external-wrench part of F, the transform lists) is
// asserted term for term. V is also checked in full against the Christoffel symbols of the
// closed-form M, with exact derivatives by complex-step differentiation.
//
// Every number comes from the YAML through gendyn::model::load_model, so editing a length or a
// mass in a model keeps these tests meaningful.

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <functional>
#include <random>
#include <string>

#include "gendyn/model/load.hpp"
#include "one_link_motor.hpp"
#include "report_rrp_parallel.hpp"
#include "report_rrp_perpendicular.hpp"
#include "report_rrr.hpp"

namespace {

using gendyn::model::JointType;
using gendyn::model::RobotModel;

constexpr int kStates = 64;
constexpr double kTol = 1e-11;
constexpr double kPi = 3.14159265358979323846;

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;     // row-major
using Frames = std::array<double, 64>;  // 4 frames of 4x4, row-major (3-DOF arms)

RobotModel load(const std::string& file) {
  return gendyn::model::load_model(std::string(GENDYN_MODELS_DIR) + "/" + file);
}

double par(const RobotModel& model, const char* name) {
  const auto* p = model.find_parameter(name);
  INFO("parameter " << name << " in " << model.name);
  REQUIRE(p != nullptr);
  return p->value;
}

Approx near(double want) { return Approx(want).epsilon(kTol).margin(kTol); }

void check_vec(const double* got, const Vec3& want, const char* what) {
  for (std::size_t i = 0; i < 3; ++i) {
    INFO(what << "[" << i << "]");
    CHECK(got[i] == near(want[i]));
  }
}

void check_mat(const double* got, const Mat3& want, const char* what) {
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t c = 0; c < 3; ++c) {
      INFO(what << "[" << r << "][" << c << "]");
      CHECK(got[3 * r + c] == near(want[3 * r + c]));
    }
}

void check_frames(const double* got, const Frames& want) {
  for (std::size_t k = 0; k < 4; ++k)
    for (std::size_t r = 0; r < 4; ++r)
      for (std::size_t c = 0; c < 4; ++c) {
        INFO("TransformList[" << k << "] T[" << r << "][" << c << "]");
        CHECK(got[16 * k + 4 * r + c] == near(want[16 * k + 4 * r + c]));
      }
}

// Writes one homogeneous transform (rotation R row-major, position p) into frame k of `T`.
void put_frame(Frames& T, std::size_t k, const Mat3& R, const Vec3& p) {
  double* t = T.data() + 16 * k;
  for (std::size_t r = 0; r < 3; ++r) {
    for (std::size_t c = 0; c < 3; ++c) t[4 * r + c] = R[3 * r + c];
    t[4 * r + 3] = p[r];
  }
  t[12] = t[13] = t[14] = 0.0;
  t[15] = 1.0;
}

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// A random arm state: joint positions within the model's limits, velocities at least 0.05 away
// from zero (clear of every friction band of the report models), wrench and base acceleration.
struct State {
  Vec3 q{}, qd{}, qdd{}, f{}, m{}, b{};
};

State random_state(std::mt19937_64& rng, const RobotModel& model) {
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  State s;
  for (std::size_t i = 0; i < static_cast<std::size_t>(model.dof()); ++i) {
    const auto& j = model.joints[i];
    double lo = j.type == JointType::kPrismatic ? 0.0 : -kPi;
    double hi = j.type == JointType::kPrismatic ? 0.15 : kPi;
    if (j.limits.has_position) {
      lo = j.limits.lower.value;
      hi = j.limits.upper.value;
    }
    s.q[i] = u(lo, hi);
    s.qd[i] = (u(0.0, 1.0) < 0.5 ? -1.0 : 1.0) * u(0.05, 2.0);
    s.qdd[i] = u(-5.0, 5.0);
  }
  for (std::size_t i = 0; i < 3; ++i) {
    s.f[i] = u(-5.0, 5.0);
    s.m[i] = u(-2.0, 2.0);
    s.b[i] = u(-5.0, 5.0);
  }
  return s;
}

// The CRS-lab friction of docs/model_format.md, for velocities outside the band (the band
// velocities of these models are all below the 0.05 the sampler keeps clear of).
double friction(const RobotModel& model, std::size_t i, double v) {
  const auto& fr = model.joints[i].friction;
  if (!fr.present || v == 0.0) return 0.0;
  return v > 0.0 ? fr.viscous_pos.value * v + fr.coulomb_pos.value
                 : fr.viscous_neg.value * v + fr.coulomb_neg.value;
}

// V_k = sum_ij (dM_kj/dq_i - 1/2 dM_ij/dq_k) qd_i qd_j for a closed-form M(q), the derivatives
// by complex-step differentiation (exact to rounding).
template <class MFun>
Vec3 christoffel(const MFun& mass, const Vec3& q, const Vec3& qd) {
  using C = std::complex<double>;
  constexpr double h = 1e-30;
  std::array<Mat3, 3> dM{};
  for (std::size_t k = 0; k < 3; ++k) {
    std::array<C, 3> qc{C(q[0]), C(q[1]), C(q[2])};
    qc[k] += C(0.0, h);
    const std::array<C, 9> Mc = mass(qc);
    for (std::size_t e = 0; e < 9; ++e) dM[k][e] = Mc[e].imag() / h;
  }
  Vec3 V{};
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = 0; j < 3; ++j)
        V[k] += (dM[i][3 * k + j] - 0.5 * dM[k][3 * i + j]) * qd[i] * qd[j];
  return V;
}

// Inertial data in the report's names, shared by the three arms.
struct Inertias {
  double IZZ, JXX, JYY, JZZ, JXY, JXZ, JYZ, KXX, KYY, KZZ, KXY, KXZ, KYZ;
  explicit Inertias(const RobotModel& m)
      : IZZ(par(m, "IZZ")), JXX(par(m, "JXX")), JYY(par(m, "JYY")), JZZ(par(m, "JZZ")),
        JXY(par(m, "JXY")), JXZ(par(m, "JXZ")), JYZ(par(m, "JYZ")), KXX(par(m, "KXX")),
        KYY(par(m, "KYY")), KZZ(par(m, "KZZ")), KXY(par(m, "KXY")), KXZ(par(m, "KXZ")),
        KYZ(par(m, "KYZ")) {}
};

// The arms of section 7 carry gravity along -y of the base: G[0] = ...GRAVITY*cosT1... .
double report_gravity(const RobotModel& model) {
  const double g = par(model, "GRAVITY");
  CHECK(model.gravity[0].value == 0.0);
  CHECK(model.gravity[1].value == near(-g));
  CHECK(model.gravity[2].value == 0.0);
  return g;
}

// ---- Model 1: RRP, slider parallel to link 2 (dyn1Frm / dyn1Dyn) ---------------------------
// Joint 2 carries a +90deg offset: the report's cosT2+90 / sinT2+90 are cos(T2+90), sin(T2+90).
struct Model1 {
  double A2, C3, C4, L2, L3, M2, M3, g;
  Inertias I;
  explicit Model1(const RobotModel& m)
      : A2(par(m, "A2")), C3(par(m, "C3")), C4(par(m, "C4")), L2(par(m, "L2")), L3(par(m, "L3")),
        M2(par(m, "M2")), M3(par(m, "M3")), g(report_gravity(m)), I(m) {}

  Frames frames(const Vec3& q) const {
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
    const double c = std::cos(q[1] + kPi / 2), s = std::sin(q[1] + kPi / 2);
    const double D = C3 + q[2];  // the report's C3+D3
    Frames T{};
    put_frame(T, 0, {c1, -s1, 0, s1, c1, 0, 0, 0, 1}, {0, 0, 0});
    put_frame(T, 1, {c1 * c, -c1 * s, s1, c * s1, -s1 * s, -c1, s, c, 0}, {0, 0, 0});
    const Mat3 R3{c1 * c, s1, c1 * s, c * s1, -c1, s1 * s, s, 0, -c};
    put_frame(T, 2, R3, {A2 * c1 * c + D * c1 * s, A2 * c * s1 + D * s1 * s, A2 * s - D * c});
    put_frame(T, 3, R3,
              {C4 * c1 * s + A2 * c1 * c + D * c1 * s, C4 * s1 * s + A2 * c * s1 + D * s1 * s,
               -C4 * c + A2 * s - D * c});
    return T;
  }

  template <class S>
  std::array<S, 9> mass(const std::array<S, 3>& q) const {
    using std::cos;
    using std::sin;
    const S c = cos(q[1] + kPi / 2), s = sin(q[1] + kPi / 2);
    const S d = C3 + q[2] + (C4 - 0.5 * L3);  // slider-axis coordinate of link 3's COM
    const S r = A2 * c + d * s;               // link 3 COM distance from the joint-1 axis
    const double h2 = 0.5 * L2;
    const S M00 = I.IZZ + I.JXX * s * s + I.JYY * c * c + 2.0 * (-I.JXY) * c * s +
                  h2 * h2 * M2 * c * c + M3 * r * r + I.KXX * s * s + I.KZZ * c * c -
                  2.0 * (-I.KXZ) * c * s;
    const S M01 = -I.JXZ * s + -I.JYZ * c + -I.KXY * s - 1.0 * -I.KYZ * c;
    const S M11 = h2 * h2 * M2 + M3 * (A2 * A2 + d * d) + I.JZZ + I.KYY;
    return {M00, M01, S(0.0), M01, M11, S(-1.0 * A2 * M3), S(0.0), S(-1.0 * A2 * M3), S(M3)};
  }

  Vec3 gravity(const Vec3& q) const {
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
    const double c = std::cos(q[1] + kPi / 2), s = std::sin(q[1] + kPi / 2);
    const double d = C3 + q[2] + (C4 - 0.5 * L3);
    return {g * c1 * (0.5 * L2 * M2 * c + M3 * (A2 * c + d * s)),
            g * s1 * (-0.5 * L2 * M2 * s + M3 * (d * c - A2 * s)),  //
            g * M3 * s1 * s};  // report: G[2] = GRAVITY * M3 * sinT1 * sinT2+90
  }

  // The report's V[2], term by term.
  double v2(const Vec3& q, const Vec3& qd) const {
    const double c = std::cos(q[1] + kPi / 2), s = std::sin(q[1] + kPi / 2);
    const double D = C3 + q[2], c4 = C4 - 0.5 * L3;
    const double w1 = qd[0], w2 = qd[1];
    return -1.0 * A2 * M3 * c * s * w1 * w1 - 1.0 * D * M3 * s * s * w1 * w1 -
           1.0 * D * M3 * w2 * w2 - 1 * c4 * M3 * s * s * w1 * w1 - 1 * c4 * M3 * w2 * w2;
  }

  // "Torque due to external moments" + "Torque due to external forces", term by term.
  Vec3 wrench(const Vec3& q, const Vec3& f, const Vec3& m) const {
    const double c = std::cos(q[1] + kPi / 2), s = std::sin(q[1] + kPi / 2);
    const double D = C3 + q[2];
    return {-1.0 * c * m[2] + m[0] * s - 1 * A2 * c * f[1] - 1.0 * D * f[1] * s - 1 * C4 * f[1] * s,
            m[1] - 1.0 * A2 * f[2] + D * f[0] + C4 * f[0],  //
            0.0 + f[2]};
  }

  // "Torque due to base movement": sum_i m_i Jv_i^T base_acc.
  Vec3 base(const Vec3& q, const Vec3& b) const {
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
    const double c = std::cos(q[1] + kPi / 2), s = std::sin(q[1] + kPi / 2);
    const double d = C3 + q[2] + (C4 - 0.5 * L3);
    const Vec3 x2{c1 * c, s1 * c, s}, y2{-c1 * s, -s1 * s, c}, z3{c1 * s, s1 * s, -c};
    const double h2 = 0.5 * L2;
    return {(c1 * b[1] - s1 * b[0]) * (h2 * M2 * c + M3 * (A2 * c + d * s)),
            h2 * M2 * dot(y2, b) + M3 * (A2 * dot(y2, b) + d * dot(x2, b)),  //
            M3 * dot(z3, b)};  // report: M3*(base_x cosT1 + base_y sinT1) sinT2+90 - M3 base_z cosT2+90
  }
};

// ---- Model 2: RRP, slider perpendicular to link 2 (dyn2Frm / dyn2Dyn) ------------------------
struct Model2 {
  double A2, C4, L2, L3, M2, M3, g;
  Inertias I;
  explicit Model2(const RobotModel& m)
      : A2(par(m, "A2")), C4(par(m, "C4")), L2(par(m, "L2")), L3(par(m, "L3")), M2(par(m, "M2")),
        M3(par(m, "M3")), g(report_gravity(m)), I(m) {}

  Frames frames(const Vec3& q) const {
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double D3 = q[2];
    Frames T{};
    put_frame(T, 0, {c1, -s1, 0, s1, c1, 0, 0, 0, 1}, {0, 0, 0});
    put_frame(T, 1, {c1 * c2, -c1 * s2, s1, c2 * s1, -s1 * s2, -c1, s2, c2, 0}, {0, 0, 0});
    const Mat3 R3{c1 * c2, -1.0 * s1, -c1 * s2, c2 * s1, c1, -s1 * s2, s2, 0, c2};
    put_frame(T, 2, R3,
              {A2 * c1 * c2 - D3 * c1 * s2, A2 * c2 * s1 - D3 * s1 * s2, A2 * s2 + D3 * c2});
    put_frame(T, 3, R3,
              {-C4 * c1 * s2 + A2 * c1 * c2 - D3 * c1 * s2,
               -C4 * s1 * s2 + A2 * c2 * s1 - D3 * s1 * s2, C4 * c2 + A2 * s2 + D3 * c2});
    return T;
  }

  template <class S>
  std::array<S, 9> mass(const std::array<S, 3>& q) const {
    using std::cos;
    using std::sin;
    const S c2 = cos(q[1]), s2 = sin(q[1]);
    const S D3 = q[2];
    const double c4 = C4 - 0.5 * L3, h2 = 0.5 * L2;
    // report's M[0][0], term by term
    const S M00 = 2.0 * -I.JXY * c2 * s2 + 2.0 * -I.KXZ * c2 * s2 + h2 * h2 * M2 * c2 * c2 +
                  A2 * A2 * M3 * c2 * c2 - 2.0 * A2 * c4 * M3 * c2 * s2 -
                  2.0 * A2 * D3 * M3 * c2 * s2 + c4 * c4 * M3 * s2 * s2 +
                  2.0 * c4 * D3 * M3 * s2 * s2 + D3 * D3 * M3 * s2 * s2 + I.IZZ +
                  I.JXX * s2 * s2 + I.JYY * c2 * c2 + I.KXX * s2 * s2 + I.KZZ * c2 * c2;
    const S M01 = -I.JXZ * s2 + -I.JYZ * c2 - 1.0 * -I.KXY * s2 - 1.0 * -I.KYZ * c2;
    const S M11 = h2 * h2 * M2 + A2 * A2 * M3 + c4 * c4 * M3 + 2.0 * c4 * D3 * M3 +
                  D3 * D3 * M3 + I.JZZ + I.KYY;
    return {M00, M01, S(0.0), M01, M11, S(A2 * M3), S(0.0), S(A2 * M3), S(M3)};
  }

  Vec3 gravity(const Vec3& q) const {
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double D3 = q[2], c4 = C4 - 0.5 * L3, h2 = 0.5 * L2;
    return {h2 * g * M2 * c1 * c2 + A2 * g * M3 * c1 * c2 - 1.0 * c4 * g * M3 * c1 * s2 -
                1.0 * D3 * g * M3 * c1 * s2,
            -1 * h2 * g * M2 * s1 * s2 - 1 * A2 * g * M3 * s1 * s2 - 1.0 * c4 * g * M3 * c2 * s1 -
                1 * D3 * g * M3 * c2 * s1,
            -1 * g * M3 * s1 * s2};
  }

  double v2(const Vec3& q, const Vec3& qd) const {
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double D3 = q[2], c4 = C4 - 0.5 * L3, w1 = qd[0], w2 = qd[1];
    return A2 * M3 * c2 * s2 * w1 * w1 - 1 * c4 * M3 * s2 * s2 * w1 * w1 -
           1.0 * c4 * M3 * w2 * w2 - 1 * D3 * M3 * s2 * s2 * w1 * w1 - 1 * D3 * M3 * w2 * w2;
  }

  Vec3 wrench(const Vec3& q, const Vec3& f, const Vec3& m) const {
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]), D3 = q[2];
    return {c2 * m[2] + m[0] * s2 + A2 * c2 * f[1] - 1 * C4 * f[1] * s2 - 1.0 * D3 * f[1] * s2,
            -1.0 * m[1] + A2 * f[2] - 1.0 * C4 * f[0] - 1 * D3 * f[0],  //
            0.0 + f[2]};
  }

  Vec3 base(const Vec3& q, const Vec3& b) const {
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double e = q[2] + (C4 - 0.5 * L3), h2 = 0.5 * L2;
    const Vec3 x2{c1 * c2, s1 * c2, s2}, y2{-c1 * s2, -s1 * s2, c2};
    return {(c1 * b[1] - s1 * b[0]) * (h2 * M2 * c2 + M3 * (A2 * c2 - e * s2)),
            h2 * M2 * dot(y2, b) + M3 * (A2 * dot(y2, b) - e * dot(x2, b)),
            -1 * M3 * b[0] * c1 * s2 - 1 * M3 * b[1] * s1 * s2 + M3 * b[2] * c2};
  }
};

// ---- Model 3: RRR elbow arm (dyn3Frm / dyn3Dyn) ----------------------------------------------
// M3 is the symbolic parameter: `M3` here is whatever the kernels are called with.
struct Model3 {
  double A2, A3, L2, L3, M2, M3, g;
  Inertias I;
  Model3(const RobotModel& m, double m3)
      : A2(par(m, "A2")), A3(par(m, "A3")), L2(par(m, "L2")), L3(par(m, "L3")), M2(par(m, "M2")),
        M3(m3), g(report_gravity(m)), I(m) {}

  Frames frames(const Vec3& q) const {
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double c3 = std::cos(q[2]), s3 = std::sin(q[2]);
    Frames T{};
    put_frame(T, 0, {c1, -s1, 0, s1, c1, 0, 0, 0, 1}, {0, 0, 0});
    put_frame(T, 1, {c1 * c2, -c1 * s2, s1, c2 * s1, -s1 * s2, -c1, s2, c2, 0}, {0, 0, 0});
    const Mat3 R3{c1 * c2 * c3 - c1 * s2 * s3, -c1 * c2 * s3 - c1 * c3 * s2, s1,
                  c2 * c3 * s1 - s1 * s2 * s3, -c2 * s1 * s3 - c3 * s1 * s2, -c1,
                  c3 * s2 + c2 * s3,           -s2 * s3 + c2 * c3,           0};
    put_frame(T, 2, R3, {A2 * c1 * c2, A2 * c2 * s1, A2 * s2});
    put_frame(T, 3, R3,
              {A3 * c1 * c2 * c3 - A3 * c1 * s2 * s3 + A2 * c1 * c2,
               A3 * c2 * c3 * s1 - A3 * s1 * s2 * s3 + A2 * c2 * s1,
               A3 * c3 * s2 + A3 * c2 * s3 + A2 * s2});
    return T;
  }

  template <class S>
  std::array<S, 9> mass(const std::array<S, 3>& q) const {
    using std::cos;
    using std::sin;
    const S c2 = cos(q[1]), s2 = sin(q[1]), c3 = cos(q[2]);
    const S c23 = cos(q[1] + q[2]), s23 = sin(q[1] + q[2]);
    const double h2 = 0.5 * L2, h3 = 0.5 * L3;
    const S r = A2 * c2 + h3 * c23;  // link 3 COM distance from the joint-1 axis
    const S M00 = I.IZZ + I.JXX * s2 * s2 + I.JYY * c2 * c2 + 2.0 * -I.JXY * c2 * s2 +
                  h2 * h2 * M2 * c2 * c2 + M3 * r * r + I.KXX * s23 * s23 + I.KYY * c23 * c23 +
                  2.0 * -I.KXY * s23 * c23;
    const S M02 = -I.KXZ * s23 + -I.KYZ * c23;
    const S M01 = -I.JXZ * s2 + -I.JYZ * c2 + M02;
    const S M11 = h2 * h2 * M2 + h3 * h3 * M3 + 2.0 * h3 * A2 * M3 * c3 + A2 * A2 * M3 + I.JZZ +
                  I.KZZ;
    const S M12 = h3 * h3 * M3 + h3 * A2 * M3 * c3 + I.KZZ;
    const S M22 = S(h3 * h3 * M3 + I.KZZ);
    return {M00, M01, M02, M01, M11, M12, M02, M12, M22};
  }

  Vec3 gravity(const Vec3& q) const {
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double c23 = std::cos(q[1] + q[2]), s23 = std::sin(q[1] + q[2]);
    const double h2 = 0.5 * L2, h3 = 0.5 * L3;
    return {h2 * g * M2 * c1 * c2 + h3 * g * M3 * c1 * c23 + A2 * g * M3 * c1 * c2,
            -1 * h2 * g * M2 * s1 * s2 - 1 * h3 * g * M3 * s1 * s23 - A2 * g * M3 * s1 * s2,
            -1 * h3 * g * M3 * s1 * s23};
  }

  // V[2] = 0.5*L3*A2*M3*sinT3*vel_T2^2 + (vel_T1^2 terms of the report, collected).
  double v2(const Vec3& q, const Vec3& qd) const {
    const double c2 = std::cos(q[1]), s3 = std::sin(q[2]);
    const double c23 = std::cos(q[1] + q[2]), s23 = std::sin(q[1] + q[2]);
    const double h3 = 0.5 * L3, w1 = qd[0], w2 = qd[1];
    return h3 * A2 * M3 * s3 * w2 * w2 +
           (M3 * h3 * s23 * (A2 * c2 + h3 * c23) - (I.KXX - I.KYY) * s23 * c23 +
            I.KXY * (c23 * c23 - s23 * s23)) *
               w1 * w1;
  }

  Vec3 wrench(const Vec3& q, const Vec3& f, const Vec3& m) const {
    const double c2 = std::cos(q[1]), c3 = std::cos(q[2]), s3 = std::sin(q[2]);
    const double c23 = std::cos(q[1] + q[2]), s23 = std::sin(q[1] + q[2]);
    return {c23 * m[1] + s23 * m[0] - 1 * A2 * c2 * f[2] - 1 * A3 * c23 * f[2],
            m[2] + A2 * c3 * f[1] + A2 * f[0] * s3 + A3 * f[1],  //
            m[2] + A3 * f[1]};
  }

  Vec3 base(const Vec3& q, const Vec3& b) const {
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double c23 = std::cos(q[1] + q[2]), s23 = std::sin(q[1] + q[2]);
    const double h2 = 0.5 * L2, h3 = 0.5 * L3;
    const Vec3 y2{-c1 * s2, -s1 * s2, c2}, y3{-c1 * s23, -s1 * s23, c23};
    return {(c1 * b[1] - s1 * b[0]) * (h2 * M2 * c2 + M3 * (A2 * c2 + h3 * c23)),
            h2 * M2 * dot(y2, b) + M3 * (A2 * dot(y2, b) + h3 * dot(y3, b)),  //
            h3 * M3 * dot(y3, b)};
  }
};

// The generated kernels of one 3-DOF model, bound to one parameter set.
struct Kernels {
  std::function<void(const double*, double*)> transforms;
  std::function<void(const double*, const double*, const double*, const double*, const double*,
                     double*, double*, double*, double*)>
      dynamics;
  std::function<void(const double*, const double*, const double*, double*)> inverse_dynamics;
  std::function<void(const double*, double*)> mass_matrix;
  std::function<void(const double*, double*)> gravity;
};

// The array kernels' signatures (the generated headers also declare Eigen overloads; these types
// pick the array ones).
using TransformsFn = void (*)(const double*, double*) noexcept;
using DynamicsFn = void (*)(const double*, const double*, const double*, const double*,
                            const double*, double*, double*, double*, double*) noexcept;
using InverseDynamicsFn = void (*)(const double*, const double*, const double*, double*) noexcept;
using PerStateFn = void (*)(const double*, double*) noexcept;

Kernels plain_kernels(TransformsFn transforms, DynamicsFn dynamics, InverseDynamicsFn inverse,
                      PerStateFn mass_matrix, PerStateFn gravity) {
  return {transforms, dynamics, inverse, mass_matrix, gravity};
}

Kernels rrp1_kernels() {
  namespace r = report_rrp_parallel;
  return plain_kernels(r::transforms, r::dynamics, r::inverse_dynamics, r::mass_matrix,
                       r::gravity);
}

Kernels rrp2_kernels() {
  namespace r = report_rrp_perpendicular;
  return plain_kernels(r::transforms, r::dynamics, r::inverse_dynamics, r::mass_matrix,
                       r::gravity);
}

Kernels rrr_kernels(const report_rrr::Params& p) {
  namespace r = report_rrr;
  return {[p](const double* q, double* T) { r::transforms(q, T, p); },
          [p](const double* q, const double* qd, const double* b, const double* f, const double* m,
              double* M, double* V, double* G, double* F) {
            r::dynamics(q, qd, b, f, m, M, V, G, F, p);
          },
          [p](const double* q, const double* qd, const double* qdd, double* tau) {
            r::inverse_dynamics(q, qd, qdd, tau, p);
          },
          [p](const double* q, double* M) { r::mass_matrix(q, M, p); },
          [p](const double* q, double* G) { r::gravity(q, G, p); }};
}

const Vec3 kZero{0.0, 0.0, 0.0};

// ---- The checks, shared by the three arms ----------------------------------------------------

template <class Model>
void check_transform_list(const RobotModel& model, const Model& cf, const Kernels& k) {
  std::mt19937_64 rng(11);
  for (int n = 0; n < kStates; ++n) {
    const State s = random_state(rng, model);
    INFO("state " << n << ": q = " << s.q[0] << ", " << s.q[1] << ", " << s.q[2]);
    std::array<double, 64> T{};
    k.transforms(s.q.data(), T.data());
    check_frames(T.data(), cf.frames(s.q));
  }
}

template <class Model>
void check_mass_and_gravity(const RobotModel& model, const Model& cf, const Kernels& k) {
  std::mt19937_64 rng(12);
  for (int n = 0; n < kStates; ++n) {
    const State s = random_state(rng, model);
    INFO("state " << n << ": q = " << s.q[0] << ", " << s.q[1] << ", " << s.q[2]);
    const Mat3 M_want = cf.mass(s.q);
    const Vec3 G_want = cf.gravity(s.q);
    Mat3 M{};
    Vec3 G{}, V{}, F{};
    k.mass_matrix(s.q.data(), M.data());
    check_mat(M.data(), M_want, "mass_matrix M");
    k.gravity(s.q.data(), G.data());
    check_vec(G.data(), G_want, "gravity G");
    M.fill(0.0);
    G.fill(0.0);
    k.dynamics(s.q.data(), s.qd.data(), kZero.data(), kZero.data(), kZero.data(), M.data(),
               V.data(), G.data(), F.data());
    check_mat(M.data(), M_want, "dynamics M");
    check_vec(G.data(), G_want, "dynamics G");
  }
}

template <class Model>
void check_coriolis(const RobotModel& model, const Model& cf, const Kernels& k) {
  std::mt19937_64 rng(13);
  for (int n = 0; n < kStates; ++n) {
    State s = random_state(rng, model);
    if (n % 4 == 0) s.qd[0] = 0.0;  // the report's planar terms alone
    INFO("state " << n << ": q = " << s.q[0] << ", " << s.q[1] << ", " << s.q[2]
                  << "; qd = " << s.qd[0] << ", " << s.qd[1] << ", " << s.qd[2]);
    Mat3 M{};
    Vec3 V{}, G{}, F{};
    k.dynamics(s.q.data(), s.qd.data(), kZero.data(), kZero.data(), kZero.data(), M.data(),
               V.data(), G.data(), F.data());
    CHECK(V[2] == near(cf.v2(s.q, s.qd)));
    const Vec3 V_want = christoffel([&](const auto& qc) { return cf.mass(qc); }, s.q, s.qd);
    check_vec(V.data(), V_want, "V (Christoffel symbols of the closed-form M)");
  }
}

template <class Model>
void check_force_terms(const RobotModel& model, const Model& cf, const Kernels& k) {
  std::mt19937_64 rng(14);
  for (int n = 0; n < kStates; ++n) {
    const State s = random_state(rng, model);
    INFO("state " << n << ": q = " << s.q[0] << ", " << s.q[1] << ", " << s.q[2]);
    Mat3 M{};
    Vec3 V{}, G{}, F{};
    // at rest (no friction): the external-moment term alone, then the external-force term alone
    k.dynamics(s.q.data(), kZero.data(), kZero.data(), kZero.data(), s.m.data(), M.data(),
               V.data(), G.data(), F.data());
    check_vec(F.data(), cf.wrench(s.q, kZero, s.m), "F (torque due to external moments)");
    check_vec(V.data(), kZero, "V at rest");
    k.dynamics(s.q.data(), kZero.data(), kZero.data(), s.f.data(), kZero.data(), M.data(),
               V.data(), G.data(), F.data());
    check_vec(F.data(), cf.wrench(s.q, s.f, kZero), "F (torque due to external forces)");
    // base acceleration alone, then all together
    k.dynamics(s.q.data(), kZero.data(), s.b.data(), kZero.data(), kZero.data(), M.data(),
               V.data(), G.data(), F.data());
    check_vec(F.data(), cf.base(s.q, s.b), "F (torque due to base movement)");
    k.dynamics(s.q.data(), kZero.data(), s.b.data(), s.f.data(), s.m.data(), M.data(), V.data(),
               G.data(), F.data());
    const Vec3 w = cf.wrench(s.q, s.f, s.m), bt = cf.base(s.q, s.b);
    check_vec(F.data(), {w[0] + bt[0], w[1] + bt[1], w[2] + bt[2]}, "F (all external terms)");
    // accelerating the base against gravity, b = -gravity, is the same as gravity itself
    const Vec3 up{-model.gravity[0].value, -model.gravity[1].value, -model.gravity[2].value};
    k.dynamics(s.q.data(), kZero.data(), up.data(), kZero.data(), kZero.data(), M.data(),
               V.data(), G.data(), F.data());
    check_vec(F.data(), cf.gravity(s.q), "F (base accelerated by -gravity) vs G");
  }
}

template <class Model>
void check_inverse_dynamics(const RobotModel& model, const Model& cf, const Kernels& k) {
  std::mt19937_64 rng(15);
  for (int n = 0; n < kStates; ++n) {
    const State s = random_state(rng, model);
    INFO("state " << n << ": q = " << s.q[0] << ", " << s.q[1] << ", " << s.q[2]
                  << "; qd = " << s.qd[0] << ", " << s.qd[1] << ", " << s.qd[2]);
    const Mat3 M = cf.mass(s.q);
    const Vec3 G = cf.gravity(s.q);
    const Vec3 V = christoffel([&](const auto& qc) { return cf.mass(qc); }, s.q, s.qd);
    Vec3 fr{}, tau_want{};
    for (std::size_t i = 0; i < 3; ++i) {
      fr[i] = friction(model, i, s.qd[i]);
      tau_want[i] = M[3 * i] * s.qdd[0] + M[3 * i + 1] * s.qdd[1] + M[3 * i + 2] * s.qdd[2] +
                    V[i] + G[i] + fr[i];
    }
    Vec3 tau{};
    k.inverse_dynamics(s.q.data(), s.qd.data(), s.qdd.data(), tau.data());
    check_vec(tau.data(), tau_want, "inverse_dynamics tau = M qdd + V + G + friction");
    Mat3 Mk{};
    Vec3 Vk{}, Gk{}, Fk{};
    k.dynamics(s.q.data(), s.qd.data(), kZero.data(), kZero.data(), kZero.data(), Mk.data(),
               Vk.data(), Gk.data(), Fk.data());
    check_vec(Fk.data(), fr, "F = friction (no external terms)");
  }
}

}  // namespace

// ================================ Model 1 =====================================================

TEST_CASE("report model 1 (RRP, slider parallel to link 2): the transform list dyn1Frm",
          "[seeds][report][report_rrp_parallel]") {
  const RobotModel model = load("report_rrp_parallel.yaml");
  REQUIRE(model.dof() == report_rrp_parallel::kDof);
  STATIC_REQUIRE(report_rrp_parallel::kDof == 3);
  STATIC_REQUIRE(report_rrp_parallel::kFrames == 4);
  check_transform_list(model, Model1(model), rrp1_kernels());
}

TEST_CASE("report model 1: M and G of dyn1Dyn", "[seeds][report][report_rrp_parallel]") {
  const RobotModel model = load("report_rrp_parallel.yaml");
  const Model1 cf(model);
  check_mass_and_gravity(model, cf, rrp1_kernels());

  // The entries the report prints in full: M[0][2] = 0, M[1][2] = M[2][1] = -1.0*A2*M3,
  // M[2][2] = M3, G[2] = GRAVITY*M3*sinT1*sinT2+90.
  std::mt19937_64 rng(21);
  for (int n = 0; n < kStates; ++n) {
    const State s = random_state(rng, model);
    Mat3 M{};
    Vec3 G{};
    report_rrp_parallel::mass_matrix(s.q.data(), M.data());
    report_rrp_parallel::gravity(s.q.data(), G.data());
    CHECK(M[2] == near(0.0));
    CHECK(M[6] == near(0.0));
    CHECK(M[5] == near(-1.0 * cf.A2 * cf.M3));
    CHECK(M[7] == near(-1.0 * cf.A2 * cf.M3));
    CHECK(M[8] == near(cf.M3));
    CHECK(G[2] == near(cf.g * cf.M3 * std::sin(s.q[0]) * std::sin(s.q[1] + kPi / 2)));
  }
}

TEST_CASE("report model 1: V of dyn1Dyn", "[seeds][report][report_rrp_parallel]") {
  const RobotModel model = load("report_rrp_parallel.yaml");
  check_coriolis(model, Model1(model), rrp1_kernels());
}

TEST_CASE("report model 1: F of dyn1Dyn (external moments and forces, base movement)",
          "[seeds][report][report_rrp_parallel]") {
  const RobotModel model = load("report_rrp_parallel.yaml");
  check_force_terms(model, Model1(model), rrp1_kernels());

  // The moment-only term: F[1] = external_moment_y, F[2] = 0; the force-only F[2] = force_z.
  std::mt19937_64 rng(22);
  for (int n = 0; n < kStates; ++n) {
    const State s = random_state(rng, model);
    Mat3 M{};
    Vec3 V{}, G{}, F{};
    report_rrp_parallel::dynamics(s.q.data(), kZero.data(), kZero.data(), kZero.data(),
                                  s.m.data(), M.data(), V.data(), G.data(), F.data());
    CHECK(F[1] == near(s.m[1]));
    CHECK(F[2] == near(0.0));
    report_rrp_parallel::dynamics(s.q.data(), kZero.data(), kZero.data(), s.f.data(),
                                  kZero.data(), M.data(), V.data(), G.data(), F.data());
    CHECK(F[2] == near(s.f[2]));
  }
}

TEST_CASE("report model 1: inverse dynamics and friction", "[seeds][report][report_rrp_parallel]") {
  const RobotModel model = load("report_rrp_parallel.yaml");
  check_inverse_dynamics(model, Model1(model), rrp1_kernels());
}

// ================================ Model 2 =====================================================

TEST_CASE("report model 2 (RRP, slider perpendicular to link 2): the transform list dyn2Frm",
          "[seeds][report][report_rrp_perpendicular]") {
  const RobotModel model = load("report_rrp_perpendicular.yaml");
  REQUIRE(model.dof() == report_rrp_perpendicular::kDof);
  STATIC_REQUIRE(report_rrp_perpendicular::kFrames == 4);
  check_transform_list(model, Model2(model), rrp2_kernels());
}

TEST_CASE("report model 2: M and G of dyn2Dyn", "[seeds][report][report_rrp_perpendicular]") {
  const RobotModel model = load("report_rrp_perpendicular.yaml");
  const Model2 cf(model);
  check_mass_and_gravity(model, cf, rrp2_kernels());

  // M[1][2] = M[2][1] = A2*M3, M[2][2] = M3, G[2] = -1*GRAVITY*M3*sinT1*sinT2 and
  // M[1][1] = (0.5*L2)^2*M2 + A2^2*M3 + (C4-0.5*L3 + D3)^2*M3 + JZZ + KYY, as printed.
  std::mt19937_64 rng(23);
  for (int n = 0; n < kStates; ++n) {
    const State s = random_state(rng, model);
    Mat3 M{};
    Vec3 G{};
    report_rrp_perpendicular::mass_matrix(s.q.data(), M.data());
    report_rrp_perpendicular::gravity(s.q.data(), G.data());
    const double c4 = cf.C4 - 0.5 * cf.L3, D3 = s.q[2];
    CHECK(M[5] == near(cf.A2 * cf.M3));
    CHECK(M[7] == near(cf.A2 * cf.M3));
    CHECK(M[8] == near(cf.M3));
    CHECK(M[2] == near(0.0));
    CHECK(M[4] == near(0.5 * cf.L2 * 0.5 * cf.L2 * cf.M2 + cf.A2 * cf.A2 * cf.M3 +
                       c4 * c4 * cf.M3 + 2.0 * c4 * D3 * cf.M3 + D3 * D3 * cf.M3 + cf.I.JZZ +
                       cf.I.KYY));
    CHECK(G[2] == near(-1 * cf.g * cf.M3 * std::sin(s.q[0]) * std::sin(s.q[1])));
  }
}

TEST_CASE("report model 2: V of dyn2Dyn", "[seeds][report][report_rrp_perpendicular]") {
  const RobotModel model = load("report_rrp_perpendicular.yaml");
  check_coriolis(model, Model2(model), rrp2_kernels());
}

TEST_CASE("report model 2: F of dyn2Dyn (external moments and forces, base movement)",
          "[seeds][report][report_rrp_perpendicular]") {
  const RobotModel model = load("report_rrp_perpendicular.yaml");
  check_force_terms(model, Model2(model), rrp2_kernels());
}

TEST_CASE("report model 2: inverse dynamics and friction",
          "[seeds][report][report_rrp_perpendicular]") {
  const RobotModel model = load("report_rrp_perpendicular.yaml");
  check_inverse_dynamics(model, Model2(model), rrp2_kernels());
}

// ================================ Model 3 =====================================================

TEST_CASE("report model 3 (RRR): M3 is a runtime parameter (the Symbolic Robot)",
          "[seeds][report][report_rrr]") {
  const RobotModel model = load("report_rrr.yaml");
  const auto* m3 = model.find_parameter("M3");
  REQUIRE(m3 != nullptr);
  CHECK(m3->symbolic);
  CHECK(model.links[2].mass.depends_on_symbolic);
  CHECK(report_rrr::Params{}.M3 == near(m3->value));
}

TEST_CASE("report model 3: the transform list dyn3Frm", "[seeds][report][report_rrr]") {
  const RobotModel model = load("report_rrr.yaml");
  REQUIRE(model.dof() == report_rrr::kDof);
  STATIC_REQUIRE(report_rrr::kFrames == 4);
  const double m3 = par(model, "M3");
  check_transform_list(model, Model3(model, m3), rrr_kernels(report_rrr::Params{}));
}

TEST_CASE("report model 3: M, G, V, F and inverse dynamics of dyn3Dyn, nominal and heavier M3",
          "[seeds][report][report_rrr]") {
  const RobotModel model = load("report_rrr.yaml");
  const double nominal = par(model, "M3");
  for (double m3 : {nominal, 2.5 * nominal + 0.3, 0.0}) {
    report_rrr::Params p;
    p.M3 = m3;
    report_rrr::update_params(p);  // the kernels read parameter-only terms precomputed here
    INFO("M3 = " << m3);
    const Model3 cf(model, m3);
    const Kernels k = rrr_kernels(p);
    check_mass_and_gravity(model, cf, k);
    check_coriolis(model, cf, k);
    check_force_terms(model, cf, k);
    check_inverse_dynamics(model, cf, k);
  }
}

TEST_CASE("report model 3: the entries that survive in Appendix A", "[seeds][report][report_rrr]") {
  const RobotModel model = load("report_rrr.yaml");
  const Model3 cf(model, par(model, "M3"));
  const double A2 = cf.A2, h3 = 0.5 * cf.L3, M3 = cf.M3, KZZ = cf.I.KZZ;
  std::mt19937_64 rng(24);
  for (int n = 0; n < kStates; ++n) {
    State s = random_state(rng, model);
    s.qd[0] = 0.0;  // the planar part of V
    const double c3 = std::cos(s.q[2]), s3 = std::sin(s.q[2]);
    Mat3 M{};
    Vec3 V{}, G{}, F{};
    report_rrr::dynamics(s.q.data(), s.qd.data(), kZero.data(), kZero.data(), kZero.data(),
                         M.data(), V.data(), G.data(), F.data(), report_rrr::Params{});
    // M[1][2] = 0.5*L3*0.5*L3*M3 + 0.5*L3*A2*M3*cosT3 + KZZ; M[2][2] = 0.5*L3*0.5*L3*M3 + KZZ
    CHECK(M[5] == near(h3 * h3 * M3 + h3 * A2 * M3 * c3 + KZZ));
    CHECK(M[8] == near(h3 * h3 * M3 + KZZ));
    // V[2] = 0.5*L3*A2*M3*sinT3*vel_T2^2 and the matching elbow terms of V[1]
    const double w2 = s.qd[1], w3 = s.qd[2];
    CHECK(V[2] == near(h3 * A2 * M3 * s3 * w2 * w2));
    CHECK(V[1] == near(-2 * h3 * A2 * M3 * s3 * w2 * w3 - 1 * h3 * A2 * M3 * s3 * w3 * w3));
  }
}

// ============================== One-link motor ================================================

TEST_CASE("one-link motor (section 6): tau = Izz*theta_dd + f*theta_d",
          "[seeds][report][one_link_motor]") {
  const RobotModel model = load("one_link_motor.yaml");
  REQUIRE(model.dof() == 1);
  STATIC_REQUIRE(one_link_motor::kDof == 1);
  STATIC_REQUIRE(one_link_motor::kFrames == 2);
  const auto& motor = model.joints[0].motor;
  REQUIRE(motor.present);
  const double N = motor.gear_ratio.value, Jm = motor.rotor_inertia.value;
  const double Izz = par(model, "IZZ") + N * N * Jm;  // load about the axis + reflected rotor
  const double f = par(model, "f");
  const double L1 = par(model, "L1");
  // a horizontal-plane load: the joint axis (base z) is along gravity
  CHECK(model.gravity[0].value == 0.0);
  CHECK(model.gravity[1].value == 0.0);
  CHECK(model.gravity[2].value < 0.0);

  std::mt19937_64 rng(31);
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  for (int n = 0; n < kStates; ++n) {
    const double q = u(-kPi, kPi), qd = u(-30.0, 30.0), qdd = u(-200.0, 200.0);
    INFO("state " << n << ": q = " << q << ", qd = " << qd << ", qdd = " << qdd);
    double tau = 0.0;
    one_link_motor::inverse_dynamics(&q, &qd, &qdd, &tau);
    CHECK(tau == near(Izz * qdd + f * qd));

    double M = 0.0, V = 1.0, G = 1.0, F = 0.0;
    one_link_motor::mass_matrix(&q, &M);
    CHECK(M == near(Izz));
    one_link_motor::gravity(&q, &G);
    CHECK(G == near(0.0));
    one_link_motor::dynamics(&q, &qd, kZero.data(), kZero.data(), kZero.data(), &M, &V, &G, &F);
    CHECK(M == near(Izz));
    CHECK(V == near(0.0));
    CHECK(G == near(0.0));
    CHECK(F == near(f * qd));
    // a wrench at the tip of the bar (tool L1 along x1): moment about z plus L1 * force along y
    const Vec3 fe{u(-5, 5), u(-5, 5), u(-5, 5)}, me{u(-2, 2), u(-2, 2), u(-2, 2)};
    one_link_motor::dynamics(&q, &qd, kZero.data(), fe.data(), me.data(), &M, &V, &G, &F);
    CHECK(F == near(f * qd + me[2] + L1 * fe[1]));
  }
}

TEST_CASE("one-link motor: the section 6.1 motor data", "[seeds][report][one_link_motor]") {
  const RobotModel model = load("one_link_motor.yaml");
  const auto& motor = model.joints[0].motor;
  REQUIRE(motor.present);
  CHECK(motor.inductance.value == near(13.4e-3));
  CHECK(motor.resistance.value == near(4.96));
  CHECK(motor.back_emf.value == near(0.147));
  // K_T = 20.8 oz.in/A in SI; a DC motor's K_T [N m/A] equals its K_E [V s/rad]
  CHECK(motor.torque_constant.value == Approx(20.8 * 0.028349523125 * 9.80665 * 0.0254));
  CHECK(motor.torque_constant.value == Approx(motor.back_emf.value).epsilon(2e-3));
}
