#include "gendyn/sym/derive.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

namespace gendyn::sym {
namespace {

using GiNaC::ex;
using model::Expr;
using model::Quantity;
using V3 = std::array<ex, 3>;
using M3 = std::array<V3, 3>;

struct Frame {  // rigid transform: rotation and translation
  M3 R;
  V3 p;
};

M3 identity3() { return {V3{1, 0, 0}, V3{0, 1, 0}, V3{0, 0, 1}}; }
Frame identity_frame() { return {identity3(), V3{0, 0, 0}}; }

M3 mul(const M3& a, const M3& b) {
  M3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  return r;
}
V3 mul(const M3& a, const V3& v) {
  V3 r;
  for (int i = 0; i < 3; ++i) r[i] = a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2];
  return r;
}
V3 mul_t(const M3& a, const V3& v) {  // aᵀ v
  V3 r;
  for (int i = 0; i < 3; ++i) r[i] = a[0][i] * v[0] + a[1][i] * v[1] + a[2][i] * v[2];
  return r;
}
M3 transpose(const M3& a) {
  M3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = a[j][i];
  return r;
}
V3 add(const V3& a, const V3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V3 scale(const ex& s, const V3& a) { return {s * a[0], s * a[1], s * a[2]}; }
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Frame compose(const Frame& a, const Frame& b) { return {mul(a.R, b.R), add(a.p, mul(a.R, b.p))}; }

M3 rot_x(const ex& c, const ex& s) { return {V3{1, 0, 0}, V3{0, c, -s}, V3{0, s, c}}; }
M3 rot_y(const ex& c, const ex& s) { return {V3{c, 0, s}, V3{0, 1, 0}, V3{-s, 0, c}}; }
M3 rot_z(const ex& c, const ex& s) { return {V3{c, -s, 0}, V3{s, c, 0}, V3{0, 0, 1}}; }
Frame rot_frame(const M3& R) { return {R, V3{0, 0, 0}}; }
Frame trans(const V3& p) { return {identity3(), p}; }

class Deriver {
 public:
  Deriver(const model::RobotModel& m, const DeriveOptions& opt) : m_(m), opt_(opt) {}

  Derivation run() {
    // The chain has nf joints; the kernels' coordinates are its independent ones (n), and a
    // coupled joint moves as q_j = a q_k + b. The recursions run over all nf joints, and their
    // results are projected onto the independent coordinates (τ = Gᵀ τ_f, M = Gᵀ M_f G, J = J_f G,
    // with G = ∂q_f/∂q): the generalised forces on the independent coordinates.
    const int nf = m_.dof();
    const std::vector<int> ind = m_.independent_joints();
    const int n = static_cast<int>(ind.size());
    d_.dof = n;
    d_.coupled = m_.coupled();
    std::vector<int> slot(static_cast<std::size_t>(nf), -1);
    for (int k = 0; k < n; ++k) slot[static_cast<std::size_t>(ind[static_cast<std::size_t>(k)])] = k;
    for (int k = 0; k < n; ++k) {
      const std::string jn = m_.joints[static_cast<std::size_t>(ind[static_cast<std::size_t>(k)])].name;
      d_.q.push_back(input_symbol(ir::InputKind::kQ, k, jn, "q[" + std::to_string(k) + "]"));
      d_.qd.push_back(input_symbol(ir::InputKind::kQd, k, "qd_" + jn, "qd[" + std::to_string(k) + "]"));
      d_.qdd.push_back(input_symbol(ir::InputKind::kQdd, k, "qdd_" + jn, "qdd[" + std::to_string(k) + "]"));
    }
    const char* xyz[] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      d_.base_acc.push_back(input_symbol(ir::InputKind::kBaseAcc, k, std::string("base_acc_") + xyz[k], "base_acc[" + std::to_string(k) + "]"));
      d_.f_ext.push_back(input_symbol(ir::InputKind::kForce, k, std::string("f_ext_") + xyz[k], "f_ext[" + std::to_string(k) + "]"));
      d_.m_ext.push_back(input_symbol(ir::InputKind::kMoment, k, std::string("m_ext_") + xyz[k], "m_ext[" + std::to_string(k) + "]"));
    }
    std::vector<std::vector<ex>> Gq(static_cast<std::size_t>(nf), std::vector<ex>(static_cast<std::size_t>(n), ex(0)));  // ∂q_f/∂q
    auto coefficient = [&](double v, const std::string& label) {
      return v == 1.0 || v == -1.0 ? ex(static_cast<int>(v)) : ex(constant_symbol(label, v));
    };
    for (int i = 0; i < nf; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const model::Joint& j = m_.joints[ui];
      ex qi = 0, qdi = 0, qddi = 0;
      auto term = [&](int joint, const ex& a) {
        const auto k = static_cast<std::size_t>(slot[static_cast<std::size_t>(joint)]);
        qi += a * d_.q[k];
        qdi += a * d_.qd[k];
        qddi += a * d_.qdd[k];
        Gq[ui][k] += a;
      };
      if (j.coupling.master < 0) {
        term(i, 1);
      } else {
        term(j.coupling.master, coefficient(j.coupling.multiplier, j.name + ".mimic_multiplier"));
        if (j.coupling.offset != 0.0) qi += constant_symbol(j.name + ".mimic_offset", j.coupling.offset);
      }
      for (const auto& [k, c] : j.coupling.plus) term(k, coefficient(c, j.name + ".coupling." + m_.joints[static_cast<std::size_t>(k)].name));
      qf_.push_back(qi);
      qdf_.push_back(qdi);
      qddf_.push_back(qddi);
    }
    for (const auto& p : m_.parameters)
      if (p.symbolic) {
        d_.params.push_back({p.name, p.value});
        param_symbol(p.name);
      }

    build_geometry();
    build_inertia();
    if (opt_.regroup) regroup();

    // Transform list.
    Frame T = identity_frame();
    std::vector<Frame> frames, axes;  // axes: joint i's frame before its motion (z = joint axis)
    for (int i = 0; i < nf; ++i) {
      axes.push_back(compose(T, A_[i]));
      T = compose(compose(axes.back(), J_[i]), B_[i]);
      frames.push_back(T);
    }
    frames.push_back(compose(T, tool_));
    build_jacobian(axes, frames.back());
    // Every frame of the transform list has its Jacobian: link frames, the tool, the named frames.
    for (int k = 0; k < nf; ++k) d_.J_frames.push_back(point_jacobian(axes, frames[static_cast<std::size_t>(k)], k + 1));
    d_.J_frames.push_back(point_jacobian(axes, frames.back(), nf));
    for (const model::NamedFrame& f : m_.frames) {
      M3 R;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          R[r][c] = rotation_entry(f.rotation[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)], f.name + ".R" + std::to_string(r) + std::to_string(c));
      const V3 p{offset_entry(f.xyz[0], f.name + ".x"), offset_entry(f.xyz[1], f.name + ".y"), offset_entry(f.xyz[2], f.name + ".z")};
      const Frame base = f.link == 0 ? identity_frame() : frames[static_cast<std::size_t>(f.link - 1)];
      frames.push_back(compose(base, Frame{R, p}));
      d_.J_frames.push_back(point_jacobian(axes, frames.back(), f.link));
    }
    auto to_matrix = [](const Frame& f) {
      GiNaC::matrix t(4, 4);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) t(static_cast<unsigned>(r), static_cast<unsigned>(c)) = f.R[r][c];
        t(static_cast<unsigned>(r), 3) = f.p[r];
      }
      t(3, 3) = 1;
      return t;
    };
    for (const Frame& f : frames) d_.transforms.push_back(to_matrix(f));
    for (int i = 0; i < nf; ++i) {
      d_.pre.push_back(to_matrix(A_[static_cast<std::size_t>(i)]));
      d_.post.push_back(to_matrix(B_[static_cast<std::size_t>(i)]));
    }
    d_.tool = to_matrix(tool_);

    const V3 z3{0, 0, 0};
    V3 minus_g{-gravity_[0], -gravity_[1], -gravity_[2]};
    V3 ba{d_.base_acc[0], d_.base_acc[1], d_.base_acc[2]};
    V3 fe{d_.f_ext[0], d_.f_ext[1], d_.f_ext[2]};
    V3 me{d_.m_ext[0], d_.m_ext[1], d_.m_ext[2]};
    const Vec& qd = qdf_;
    const Vec& qdd = qddf_;
    const Vec zero(static_cast<std::size_t>(nf), ex(0));

    for (std::size_t i = 0; i < static_cast<std::size_t>(nf); ++i) {
      ChainLink c;
      Frame X = joint_step(i);
      for (unsigned r = 0; r < 3; ++r) {
        c.p(r, 0) = X.p[r];
        c.h(r, 0) = h_[i][r];
        for (unsigned k = 0; k < 3; ++k) {
          c.R(r, k) = X.R[r][k];
          c.I(r, k) = I_[i][r][k];
        }
      }
      c.mass = mass_[i];
      c.revolute = revolute_[i];
      c.rotor = rotor_[i];
      d_.chain.push_back(c);
    }
    d_.gravity = {gravity_[0], gravity_[1], gravity_[2]};
    d_.M = crba();
    for (int i = 0; i < nf; ++i) {
      auto u = static_cast<unsigned>(i);
      d_.M(u, u) = d_.M(u, u) + rotor_[static_cast<std::size_t>(i)];
    }
    d_.V = rne(qd, zero, z3, z3, z3);
    d_.G = rne(zero, zero, minus_g, z3, z3);
    d_.F_wrench = rne(zero, zero, z3, fe, me);
    d_.F_base = rne(zero, zero, ba, z3, z3);
    d_.tau = rne(qd, qdd, minus_g, z3, z3);
    for (int i = 0; i < nf; ++i) d_.tau[static_cast<std::size_t>(i)] += rotor_[static_cast<std::size_t>(i)] * qddf_[static_cast<std::size_t>(i)];
    if (d_.coupled) project(Gq, n);

    for (int ji : ind) {
      const model::Joint& j = m_.joints[static_cast<std::size_t>(ji)];
      FrictionEx f;
      f.present = j.friction.present && opt_.friction;
      f.has_band = j.friction.has_band;
      if (f.present) {
        // Friction coefficients never cancel symbolically, so even literal ones become named
        // constants: the generated code then says which joint and coefficient each number is.
        f.viscous_pos = named_field(j.friction.viscous_pos, j.name + ".viscous+");
        f.viscous_neg = named_field(j.friction.viscous_neg, j.name + ".viscous-");
        f.coulomb_pos = named_field(j.friction.coulomb_pos, j.name + ".coulomb+");
        f.coulomb_neg = named_field(j.friction.coulomb_neg, j.name + ".coulomb-");
        f.band_velocity = named_field(j.friction.band_velocity, j.name + ".band_velocity");
        f.band_slope = named_field(j.friction.band_slope, j.name + ".band_slope");
      }
      d_.friction.push_back(f);
    }
    return std::move(d_);
  }

 private:
  const model::RobotModel& m_;
  DeriveOptions opt_;
  Derivation d_;
  std::map<std::string, GiNaC::symbol> constants_;  // by label
  std::map<std::string, GiNaC::symbol> params_;
  std::map<std::string, std::vector<std::string>> roles_;  // by label: the fields it fills (named_field)
  std::vector<Frame> A_, J_, B_;   // per joint: fixed, joint motion, fixed
  Vec qf_, qdf_, qddf_;            // every chain joint's position, velocity, acceleration

  // The full-chain results onto the independent coordinates: v = Gᵀ v_f, M = Gᵀ M_f G, J = J_f G.
  void project(const std::vector<std::vector<ex>>& G, int n) {
    const std::size_t nf = G.size();
    auto vec = [&](const Vec& v) {
      Vec r(static_cast<std::size_t>(n), ex(0));
      for (std::size_t i = 0; i < nf; ++i)
        for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k)
          if (!G[i][k].is_zero()) r[k] += G[i][k] * v[i];
      return r;
    };
    auto cols = [&](const GiNaC::matrix& J) {
      GiNaC::matrix r(J.rows(), static_cast<unsigned>(n));
      for (unsigned row = 0; row < J.rows(); ++row)
        for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k) {
          ex e = 0;
          for (std::size_t i = 0; i < nf; ++i)
            if (!G[i][k].is_zero()) e += J(row, static_cast<unsigned>(i)) * G[i][k];
          r(row, static_cast<unsigned>(k)) = e;
        }
      return r;
    };
    GiNaC::matrix MG = cols(d_.M), M(static_cast<unsigned>(n), static_cast<unsigned>(n));
    for (std::size_t a = 0; a < static_cast<std::size_t>(n); ++a)
      for (std::size_t b = 0; b < static_cast<std::size_t>(n); ++b) {
        ex e = 0;
        for (std::size_t i = 0; i < nf; ++i)
          if (!G[i][a].is_zero()) e += G[i][a] * MG(static_cast<unsigned>(i), static_cast<unsigned>(b));
        M(static_cast<unsigned>(a), static_cast<unsigned>(b)) = e;
      }
    d_.M = M;
    d_.V = vec(d_.V);
    d_.G = vec(d_.G);
    d_.F_wrench = vec(d_.F_wrench);
    d_.F_base = vec(d_.F_base);
    d_.tau = vec(d_.tau);
    d_.J = cols(d_.J);
    d_.J_tool = cols(d_.J_tool);
    for (GiNaC::matrix& J : d_.J_frames) J = cols(J);
  }

  // A frame offset's translation entry: 0 exactly, else a labelled constant.
  ex offset_entry(double v, const std::string& label) {
    if (v == 0.0) return 0;
    return constant_symbol(label, v);
  }
  std::vector<bool> revolute_;
  Frame tool_;
  V3 gravity_;
  // Link inertial data in the joint frame F_i (right after the joint motion).
  std::vector<ex> mass_;
  std::vector<V3> h_;   // first moment m*c
  std::vector<M3> I_;   // inertia about the F_i origin
  std::vector<ex> rotor_;

  GiNaC::symbol input_symbol(ir::InputKind kind, int index, const std::string& name, const std::string& access) {
    GiNaC::symbol s(name);
    SymbolInfo info;
    info.kind = SymbolInfo::Kind::kInput;
    info.input = ir::Input{kind, index, name, access};
    d_.symbols.push_back({s, info});
    return s;
  }

  GiNaC::symbol param_symbol(const std::string& name) {
    auto it = params_.find(name);
    if (it != params_.end()) return it->second;
    GiNaC::symbol s = input_symbol(ir::InputKind::kParam, 0, name, "p." + name);
    params_.emplace(name, s);
    return s;
  }

  GiNaC::symbol constant_symbol(const std::string& label, double value) {
    auto it = constants_.find(label);
    if (it != constants_.end()) return it->second;
    GiNaC::symbol s("k_" + std::to_string(constants_.size()));
    SymbolInfo info;
    info.kind = SymbolInfo::Kind::kConstant;
    info.value = value;
    info.label = label;
    d_.symbols.push_back({s, info});
    constants_.emplace(label, s);
    return s;
  }

  static ex exact_number(const Expr& e) {
    if (e.exact) return GiNaC::numeric(static_cast<long>(e.num), static_cast<long>(e.den));
    return GiNaC::numeric(e.value);
  }

  // Converts an expression that depends on symbolic parameters.
  ex convert(const Expr& e) {
    using K = Expr::Kind;
    auto a = [&](int i) { return convert(*e.args[static_cast<std::size_t>(i)]); };
    switch (e.kind) {
      case K::kNumber: return exact_number(e);
      case K::kPi: return GiNaC::Pi;
      case K::kParam: {
        const model::Parameter* p = m_.find_parameter(e.name);
        if (!p) throw std::logic_error("derive: unknown parameter " + e.name);
        if (p->symbolic) return param_symbol(p->name);
        // A folded parameter that itself depends on symbolic ones is expanded in place.
        std::vector<std::string> refs;
        model::collect_params(*p->expr, refs);
        bool dep = false;
        for (const auto& r : refs) dep = dep || depends_on_symbolic(r);
        if (dep) return convert(*p->expr);
        return constant_of(p->value, p->name, *p->expr);
      }
      case K::kNeg: return -a(0);
      case K::kAdd: return a(0) + a(1);
      case K::kSub: return a(0) - a(1);
      case K::kMul: return a(0) * a(1);
      case K::kDiv: return a(0) / a(1);
      case K::kPow: return GiNaC::pow(a(0), a(1));
      case K::kCall:
        if (e.name == "sqrt") return GiNaC::sqrt(a(0));
        if (e.name == "sin") return GiNaC::sin(a(0));
        if (e.name == "cos") return GiNaC::cos(a(0));
        if (e.name == "tan") return GiNaC::tan(a(0));
        break;
    }
    throw std::logic_error("derive: bad expression");
  }

  bool depends_on_symbolic(const std::string& name) const {
    const model::Parameter* p = m_.find_parameter(name);
    if (!p) return false;
    if (p->symbolic) return true;
    std::vector<std::string> refs;
    model::collect_params(*p->expr, refs);
    for (const auto& r : refs)
      if (depends_on_symbolic(r)) return true;
    return false;
  }

  // A number or a negated number as the user wrote it ("0.3", "-2").
  static bool is_literal(const Expr& e) {
    return e.kind == Expr::Kind::kNumber || (e.kind == Expr::Kind::kNeg && e.args[0]->kind == Expr::Kind::kNumber);
  }

  // A known constant: exact when it is a literal number, else a labelled symbol.
  ex constant_of(double value, const std::string& label, const Expr& e) {
    if (value == 0.0) return 0;
    if (e.kind == Expr::Kind::kNumber && e.exact) return exact_number(e);
    if (e.kind == Expr::Kind::kNeg && e.args[0]->kind == Expr::Kind::kNumber && e.args[0]->exact) return -exact_number(*e.args[0]);
    return constant_symbol(label, value);
  }

  // A model quantity. A literal number other than 0 and ±1 becomes a constant named after the
  // field it fills ("a2 = -0.2436"), so generated code can say where each number came from; a
  // parameter or expression keeps the text the user wrote ("L2/2").
  ex field(const Quantity& q, const std::string& what = "") {
    if (q.depends_on_symbolic) return convert(*q.expr);
    const Expr& e = *q.expr;
    if (is_literal(e) && !what.empty() && q.value != 0.0 && q.value != 1.0 && q.value != -1.0)
      return constant_symbol(what, q.value);  // the value itself is printed beside the name
    return constant_of(q.value, model::to_string(e), e);
  }

  // Like field(), but a non-zero constant is always a labelled symbol: the field's name, or the
  // parameter expression the user wrote there.
  // A parameter or expression keeps its text as the label (one symbol however many fields it
  // fills); the note then says which fields those are: "T1.viscous+ = T1.viscous- = f1".
  ex named_field(const Quantity& q, const std::string& what) {
    if (q.depends_on_symbolic) return convert(*q.expr);
    if (q.value == 0.0) return 0;
    const Expr& e = *q.expr;
    if (is_literal(e)) return constant_symbol(what, q.value);
    const std::string text = model::to_string(e);
    GiNaC::symbol s = constant_symbol(text, q.value);
    std::vector<std::string>& roles = roles_[text];
    if (std::find(roles.begin(), roles.end(), what) == roles.end()) roles.push_back(what);
    std::string note;
    for (const std::string& r : roles) note += r + " = ";
    for (auto& [sym, info] : d_.symbols)
      if (sym.is_equal(s)) info.note = note + text;
    return s;
  }

  // cos and sin of a constant or symbolic angle; right angles are exact.
  std::pair<ex, ex> cos_sin(const Quantity& angle) {
    if (angle.depends_on_symbolic) {
      ex a = convert(*angle.expr);
      return {GiNaC::cos(a), GiNaC::sin(a)};
    }
    const double v = angle.value;
    const auto [c, s] = cos_sin_value(v);
    if (right_angle(v)) return {ex(static_cast<int>(c)), ex(static_cast<int>(s))};
    std::string t = model::to_string(*angle.expr);
    return {constant_symbol("cos(" + t + ")", c), constant_symbol("sin(" + t + ")", s)};
  }

  // The joint angle q + offset as GiNaC sees it: right-angle offsets stay exact multiples of pi,
  // so the trig pass can turn sin(q + pi/2) into cos(q).
  ex angle_offset(const Quantity& off) {
    if (off.depends_on_symbolic) return convert(*off.expr);
    double v = off.value;
    if (v == 0.0) return 0;
    if (right_angle(v)) return GiNaC::numeric(std::lround(v / (std::numbers::pi / 2)), 2) * GiNaC::Pi;
    return constant_symbol(model::to_string(*off.expr), v);
  }

  // A numeric rotation entry: exact when it is exactly 0 or ±1 (so zero structure survives), else
  // a labelled constant.
  ex rotation_entry(double v, const std::string& label) {
    if (v == 0.0 || v == 1.0 || v == -1.0) return static_cast<int>(v);
    return constant_symbol(label, v);
  }

  // A multiple of π/2 to within the model's snap tolerance (1e-9 rad by default): its cos and sin
  // are taken as exactly 0 and ±1.
  bool right_angle(double v) const { return model::nearest_right_angle(v).distance <= m_.snap_tolerance; }

  // cos and sin of a constant angle as doubles, right angles exactly.
  std::pair<double, double> cos_sin_value(double v) const {
    if (const model::RightAngle r = model::nearest_right_angle(v); r.distance <= m_.snap_tolerance) return {r.cos, r.sin};
    return {std::cos(v), std::sin(v)};
  }

  // An explicit-origin joint (URDF): A = origin · R_align, J = Rz(q) or Tz(q), B = R_alignᵀ,
  // where R_align takes z to the joint axis. Link frame i is then origin · (motion about the
  // axis), the URDF child link frame.
  void origin_geometry(std::size_t i, const model::Joint& j, bool rev) {
    using Mat = std::array<std::array<double, 3>, 3>;
    auto mm = [](const Mat& a, const Mat& b) {
      Mat r{};
      for (int x = 0; x < 3; ++x)
        for (int y = 0; y < 3; ++y) r[x][y] = a[x][0] * b[0][y] + a[x][1] * b[1][y] + a[x][2] * b[2][y];
      return r;
    };
    const model::JointOrigin& o = j.origin;
    Mat R;
    if (o.has_rotation) {
      R = o.rotation;  // composed by the URDF loader from the file's angles
    } else {
      auto [cr, sr] = cos_sin_value(o.rpy[0].value);
      auto [cp, sp] = cos_sin_value(o.rpy[1].value);
      auto [cy, sy] = cos_sin_value(o.rpy[2].value);
      const Mat rz{{{cy, -sy, 0}, {sy, cy, 0}, {0, 0, 1}}}, ry{{{cp, 0, sp}, {0, 1, 0}, {-sp, 0, cp}}},
          rx{{{1, 0, 0}, {0, cr, -sr}, {0, sr, cr}}};
      R = mm(mm(rz, ry), rx);
    }
    // R_align: exact for the coordinate axes, else the rotation about z × axis.
    const auto& a = o.axis;
    Mat al{};
    if (a[0] == 0 && a[1] == 0 && a[2] == 1) al = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    else if (a[0] == 0 && a[1] == 0 && a[2] == -1) al = {{{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}};   // Rx(pi)
    else if (a[0] == 1 && a[1] == 0 && a[2] == 0) al = {{{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}}};     // Ry(pi/2)
    else if (a[0] == -1 && a[1] == 0 && a[2] == 0) al = {{{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}};    // Ry(-pi/2)
    else if (a[0] == 0 && a[1] == 1 && a[2] == 0) al = {{{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}};     // Rx(-pi/2)
    else if (a[0] == 0 && a[1] == -1 && a[2] == 0) al = {{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}};    // Rx(pi/2)
    else {
      // Rodrigues about k = z × a / |z × a| by angle acos(a_z).
      double kx = -a[1], ky = a[0];
      double s = std::sqrt(kx * kx + ky * ky), c = a[2];
      if (s == 0.0) {
        al = c > 0 ? Mat{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}} : Mat{{{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}};
      } else {
        kx /= s;
        ky /= s;
        const double v = 1 - c;
        al = {{{c + kx * kx * v, kx * ky * v, ky * s}, {kx * ky * v, c + ky * ky * v, -kx * s}, {-ky * s, kx * s, c}}};
      }
    }
    const Mat RA = mm(R, al);
    const std::string jn = j.name;
    M3 ra, alt;
    for (int x = 0; x < 3; ++x)
      for (int y = 0; y < 3; ++y) {
        const std::string rc = std::to_string(x) + std::to_string(y);
        ra[x][y] = rotation_entry(RA[x][y], jn + ".origin.R" + rc);
        alt[x][y] = rotation_entry(al[y][x], jn + ".axis.R" + std::to_string(y) + std::to_string(x) + "^T");
      }
    const V3 p{field(o.xyz[0], jn + ".origin.x"), field(o.xyz[1], jn + ".origin.y"), field(o.xyz[2], jn + ".origin.z")};
    A_.push_back({ra, p});
    if (rev) {
      d_.offset.push_back(angle_offset(j.dh.offset));
      ex theta = qf_[i] + d_.offset.back();
      J_.push_back(rot_frame(rot_z(GiNaC::cos(theta), GiNaC::sin(theta))));
    } else {
      d_.offset.push_back(field(j.dh.offset, jn + ".offset"));
      J_.push_back(trans(V3{0, 0, qf_[i] + d_.offset.back()}));
    }
    B_.push_back(rot_frame(alt));
  }

  void build_geometry() {
    const bool dh = m_.convention == model::Convention::kDh;
    for (std::size_t i = 0; i < m_.joints.size(); ++i) {
      const model::Joint& j = m_.joints[i];
      const bool rev = j.type == model::JointType::kRevolute;
      revolute_.push_back(rev);
      if (j.geometry == model::JointGeometry::kOrigin) {
        origin_geometry(i, j, rev);
        continue;
      }
      auto [ca, sa] = cos_sin(j.dh.alpha);
      const std::string n = std::to_string(i + 1);
      ex a = field(j.dh.a, "a" + n);
      Frame motion;
      if (rev) {
        d_.offset.push_back(angle_offset(j.dh.offset));
        ex theta = qf_[i] + d_.offset.back();
        motion = rot_frame(rot_z(GiNaC::cos(theta), GiNaC::sin(theta)));
      } else {
        d_.offset.push_back(field(j.dh.offset, "offset" + n));
        motion = trans(V3{0, 0, qf_[i] + d_.offset.back()});
      }
      Frame fixed_z = rev ? trans(V3{0, 0, field(j.dh.d, "d" + n)}) : [&] {
        auto [ct, st] = cos_sin(j.dh.theta);
        return rot_frame(rot_z(ct, st));
      }();
      Frame twist = compose(rot_frame(rot_x(ca, sa)), identity_frame());
      if (dh) {
        // A = Rz(θ) Tz(d) Tx(a) Rx(α): the motion first, then the fixed part.
        A_.push_back(identity_frame());
        J_.push_back(motion);
        B_.push_back(compose(compose(fixed_z, trans(V3{a, 0, 0})), twist));
      } else {
        // A = Rx(α) Tx(a) Rz(θ) Tz(d): the fixed part first, then the motion.
        Frame pre = compose(twist, trans(V3{a, 0, 0}));
        if (rev) {
          A_.push_back(pre);
          J_.push_back(motion);
          B_.push_back(fixed_z);
        } else {
          A_.push_back(compose(pre, fixed_z));
          J_.push_back(motion);
          B_.push_back(identity_frame());
        }
      }
    }
    // Tool: xyz then R = Rz(yaw) Ry(pitch) Rx(roll), or the rotation itself (URDF).
    const V3 tool_p{field(m_.tool.xyz[0], "tool.x"), field(m_.tool.xyz[1], "tool.y"), field(m_.tool.xyz[2], "tool.z")};
    if (m_.tool.has_rotation) {
      M3 R;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          R[r][c] = rotation_entry(m_.tool.rotation[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)], "tool.R" + std::to_string(r) + std::to_string(c));
      tool_ = {R, tool_p};
    } else {
      auto [cr, sr] = cos_sin(m_.tool.rpy[0]);
      auto [cp, sp] = cos_sin(m_.tool.rpy[1]);
      auto [cy, sy] = cos_sin(m_.tool.rpy[2]);
      tool_ = {mul(mul(rot_z(cy, sy), rot_y(cp, sp)), rot_x(cr, sr)), tool_p};
    }
    const char* axis[] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) gravity_[static_cast<std::size_t>(k)] = field(m_.gravity[static_cast<std::size_t>(k)], std::string("gravity.") + axis[k]);
  }

  // A runtime parameter with a default value (for --symbolic=inertial).
  ex runtime_param(const std::string& name, double value) {
    d_.params.push_back({name, value});
    return param_symbol(name);
  }

  // Link i's inertial parameters as runtime inputs, in frame i about its origin, moved into F_i.
  void inertial_params(std::size_t i, ex& m, V3& h, M3& I) {
    const model::Link& l = m_.links[i];
    const std::string n = std::to_string(i + 1);
    double mv = l.mass.value;
    double c[3] = {l.com[0].value, l.com[1].value, l.com[2].value};
    const model::Inertia& in = l.inertia;
    double J[3][3] = {{in.xx.value, in.xy.value, in.xz.value}, {in.xy.value, in.yy.value, in.yz.value}, {in.xz.value, in.yz.value, in.zz.value}};
    if (l.inertia_about_com) {  // to the frame origin
      double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) J[a][b] += mv * ((a == b ? cc : 0.0) - c[a] * c[b]);
    }
    m = runtime_param("m_" + n, mv);
    V3 h0{runtime_param("mx_" + n, mv * c[0]), runtime_param("my_" + n, mv * c[1]), runtime_param("mz_" + n, mv * c[2])};
    ex xx = runtime_param("Ixx_" + n, J[0][0]), xy = runtime_param("Ixy_" + n, J[0][1]), xz = runtime_param("Ixz_" + n, J[0][2]);
    ex yy = runtime_param("Iyy_" + n, J[1][1]), yz = runtime_param("Iyz_" + n, J[1][2]), zz = runtime_param("Izz_" + n, J[2][2]);
    M3 I0{V3{xx, xy, xz}, V3{xy, yy, yz}, V3{xz, yz, zz}};
    Body b = moved({m, h0, I0}, B_[i]);  // F_i sees frame i through B_i
    h = b.h;
    I = b.I;
  }

  void build_inertia() {
    for (std::size_t i = 0; i < m_.links.size(); ++i) {
      if (opt_.symbolic_inertial) {
        ex m;
        V3 h;
        M3 I;
        inertial_params(i, m, h, I);
        mass_.push_back(m);
        h_.push_back(h);
        I_.push_back(I);
        rotor_.push_back(rotor_term(i));
        continue;
      }
      const model::Link& l = m_.links[i];
      const std::string ln = l.name;
      ex m = field(l.mass, ln + ".mass");
      V3 c{field(l.com[0], ln + ".com.x"), field(l.com[1], ln + ".com.y"), field(l.com[2], ln + ".com.z")};
      const model::Inertia& in = l.inertia;
      ex xx = field(in.xx, ln + ".Ixx"), yy = field(in.yy, ln + ".Iyy"), zz = field(in.zz, ln + ".Izz"),
         xy = field(in.xy, ln + ".Ixy"), xz = field(in.xz, ln + ".Ixz"), yz = field(in.yz, ln + ".Iyz");
      M3 I{V3{xx, xy, xz}, V3{xy, yy, yz}, V3{xz, yz, zz}};
      if (!l.inertia_about_com) I = shift(I, m, c, -1);  // to the centre of mass
      // Into the joint frame F_i: frame i = F_i * B_i.
      const Frame& B = B_[i];
      V3 cF = add(mul(B.R, c), B.p);
      M3 IcF = mul(mul(B.R, I), transpose(B.R));
      mass_.push_back(m);
      h_.push_back(scale(m, cF));
      I_.push_back(shift(IcF, m, cF, +1));  // about the F_i origin
      rotor_.push_back(rotor_term(i));
    }
  }

  ex rotor_term(std::size_t i) {
    const model::Motor& mo = m_.joints[i].motor;
    if (!mo.present || (mo.rotor_inertia.value == 0.0 && !mo.rotor_inertia.depends_on_symbolic)) return 0;
    const std::string jn = m_.joints[i].name;
    ex N = field(mo.gear_ratio, jn + ".gear_ratio");
    return N * N * field(mo.rotor_inertia, jn + ".rotor_inertia");
  }

  // Parallel-axis theorem: I ± m (cᵀc E − c cᵀ).
  static M3 shift(const M3& I, const ex& m, const V3& c, int sign) {
    M3 r = I;
    ex cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        ex term = (a == b ? cc : ex(0)) - c[static_cast<std::size_t>(a)] * c[static_cast<std::size_t>(b)];
        r[a][b] = r[a][b] + sign * m * term;
      }
    return r;
  }

  // A body's inertial parameters about a frame's origin, in that frame's axes.
  struct Body {
    ex m;
    V3 h;  // first moment m·c
    M3 I;  // about the origin
  };

  // The same body seen from a frame X in which its frame has rotation R and origin p:
  // h' = R h + m p,  I' = R I Rᵀ + m(pᵀp E − p pᵀ) + 2(pᵀh_R)E − p h_Rᵀ − h_R pᵀ  with h_R = R h.
  static Body moved(const Body& b, const Frame& X) {
    const V3& p = X.p;
    V3 hr = mul(X.R, b.h);
    M3 I = shift(mul(mul(X.R, b.I), transpose(X.R)), b.m, p, +1);
    ex ph = p[0] * hr[0] + p[1] * hr[1] + p[2] * hr[2];
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c)
        I[a][c] = I[a][c] + (a == c ? 2 * ph : ex(0)) - p[static_cast<std::size_t>(a)] * hr[static_cast<std::size_t>(c)] -
                  hr[static_cast<std::size_t>(a)] * p[static_cast<std::size_t>(c)];
    return {b.m, add(hr, scale(b.m, p)), I};
  }

  // Regrouping into base parameters (Khalil & Kleinfinger's rule, derived here from invariance):
  // beyond a revolute joint j, the part of link j that looks the same at every angle q_j (its
  // mass, the first moment along z_j and the inertia diag(Iyy, Iyy, 0)) has a kinetic and
  // potential energy that do not depend on q_j or q̇_j, so it can ride on link j-1 instead; beyond
  // a prismatic joint the rotational inertia alone can. The Lagrangian is unchanged for every
  // motion of the base, so M, V, G, F and τ are exactly the same, while link j's Newton–Euler
  // terms lose the mass, m·a and three inertia entries. Done tip to base so regrouped parts move on.
  void regroup() {
    for (std::size_t j = m_.links.size(); j-- > 1;) {
      Frame fixed = compose(B_[j - 1], A_[j]);  // F_{j-1} -> F_j without the joint motion
      Body part;
      if (revolute_[j]) {
        part = {mass_[j], V3{0, 0, h_[j][2]}, M3{V3{I_[j][1][1], 0, 0}, V3{0, I_[j][1][1], 0}, V3{0, 0, 0}}};
        I_[j][0][0] = I_[j][0][0] - I_[j][1][1];
        I_[j][1][1] = 0;
        h_[j][2] = 0;
        mass_[j] = 0;
      } else {
        part = {0, V3{0, 0, 0}, I_[j]};
        I_[j] = M3{V3{0, 0, 0}, V3{0, 0, 0}, V3{0, 0, 0}};
      }
      Body b = moved(part, fixed);
      mass_[j - 1] = mass_[j - 1] + b.m;
      h_[j - 1] = add(h_[j - 1], b.h);
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) I_[j - 1][a][c] = I_[j - 1][a][c] + b.I[a][c];
    }
  }

  // Base-axes Jacobian of frame f's origin, moved by the first `joints` joints only.
  GiNaC::matrix point_jacobian(const std::vector<Frame>& axes, const Frame& f, int joints) const {
    const auto n = static_cast<unsigned>(axes.size());
    GiNaC::matrix J(6, n);
    for (unsigned i = 0; i < n && static_cast<int>(i) < joints; ++i) {
      const Frame& a = axes[i];
      V3 z{a.R[0][2], a.R[1][2], a.R[2][2]};
      V3 v = revolute_[i] ? cross(z, V3{f.p[0] - a.p[0], f.p[1] - a.p[1], f.p[2] - a.p[2]}) : z;
      for (unsigned r = 0; r < 3; ++r) {
        J(r, i) = v[r];
        J(r + 3, i) = revolute_[i] ? z[r] : ex(0);
      }
    }
    return J;
  }

  // Column i: revolute (z_i × (p_tool − o_i); z_i), prismatic (z_i; 0); then the same in tool axes.
  void build_jacobian(const std::vector<Frame>& axes, const Frame& tool) {
    const auto n = static_cast<unsigned>(axes.size());
    d_.J = GiNaC::matrix(6, n);
    d_.J_tool = GiNaC::matrix(6, n);
    for (unsigned i = 0; i < n; ++i) {
      const Frame& a = axes[i];
      V3 z{a.R[0][2], a.R[1][2], a.R[2][2]};
      V3 v = z, w{0, 0, 0};
      if (revolute_[i]) {
        v = cross(z, V3{tool.p[0] - a.p[0], tool.p[1] - a.p[1], tool.p[2] - a.p[2]});
        w = z;
      }
      V3 vt = mul_t(tool.R, v), wt = mul_t(tool.R, w);
      for (unsigned r = 0; r < 3; ++r) {
        d_.J(r, i) = v[r];
        d_.J(r + 3, i) = w[r];
        d_.J_tool(r, i) = vt[r];
        d_.J_tool(r + 3, i) = wt[r];
      }
    }
  }

  // Frame F_{i-1} -> F_i (rotation and origin of F_i in F_{i-1}).
  Frame joint_step(std::size_t i) const {
    Frame prevB = i == 0 ? identity_frame() : B_[i - 1];
    return compose(compose(prevB, A_[i]), J_[i]);
  }

  // Composite rigid body algorithm: M column by column from the composite inertia of the
  // subtree beyond each joint, propagated inward like a force. Cheaper than one Newton–Euler
  // pass per column because the composite inertias are shared by every column.
  GiNaC::matrix crba() {
    const std::size_t n = m_.joints.size();
    std::vector<Frame> X(n);
    for (std::size_t i = 0; i < n; ++i) X[i] = joint_step(i);
    std::vector<ex> mc(mass_);
    std::vector<V3> hc(h_);
    std::vector<M3> Ic(I_);
    for (std::size_t k = n; k-- > 1;) {  // fold body k into its parent k-1
      Body b = moved({mc[k], hc[k], Ic[k]}, X[k]);
      mc[k - 1] = mc[k - 1] + b.m;
      hc[k - 1] = add(hc[k - 1], b.h);
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) Ic[k - 1][a][c] = Ic[k - 1][a][c] + b.I[a][c];
    }
    GiNaC::matrix M(static_cast<unsigned>(n), static_cast<unsigned>(n));
    for (std::size_t i = 0; i < n; ++i) {
      // The force and moment (about F_i's origin) that a unit acceleration of joint i needs.
      V3 f, nm;
      if (revolute_[i]) {
        f = V3{-hc[i][1], hc[i][0], 0};
        nm = V3{Ic[i][0][2], Ic[i][1][2], Ic[i][2][2]};
      } else {
        f = V3{0, 0, mc[i]};
        nm = V3{hc[i][1], -hc[i][0], 0};
      }
      auto ui = static_cast<unsigned>(i);
      M(ui, ui) = revolute_[i] ? nm[2] : f[2];
      for (std::size_t j = i; j-- > 0;) {
        const Frame& Xj = X[j + 1];
        f = mul(Xj.R, f);
        nm = add(mul(Xj.R, nm), cross(Xj.p, f));
        auto uj = static_cast<unsigned>(j);
        M(uj, ui) = revolute_[j] ? nm[2] : f[2];
        M(ui, uj) = M(uj, ui);
      }
    }
    return M;
  }

  // Recursive Newton–Euler in the joint frames: returns the joint forces for the given motion,
  // base acceleration v̇0 (gravity enters as -g) and tool wrench (in the tool frame).
  Vec rne(const Vec& qd, const Vec& qdd, const V3& a0, const V3& f_tip, const V3& n_tip) {
    const std::size_t n = m_.joints.size();
    std::vector<V3> w(n), wd(n), a(n), f(n), nn(n);
    std::vector<Frame> X(n);  // F_{i-1} -> F_i
    V3 w_prev{0, 0, 0}, wd_prev{0, 0, 0}, a_prev = a0;
    for (std::size_t i = 0; i < n; ++i) {
      X[i] = joint_step(i);
      const M3& R = X[i].R;
      const V3& p = X[i].p;
      V3 wr = mul_t(R, w_prev);
      V3 wdr = mul_t(R, wd_prev);
      V3 acc = mul_t(R, add(add(a_prev, cross(wd_prev, p)), cross(w_prev, cross(w_prev, p))));
      if (revolute_[i]) {
        w[i] = add(wr, V3{0, 0, qd[i]});
        wd[i] = add(add(wdr, cross(wr, V3{0, 0, qd[i]})), V3{0, 0, qdd[i]});
        a[i] = acc;
      } else {
        w[i] = wr;
        wd[i] = wdr;
        a[i] = add(add(acc, cross(scale(2, w[i]), V3{0, 0, qd[i]})), V3{0, 0, qdd[i]});
      }
      const V3& h = h_[i];
      f[i] = add(add(scale(mass_[i], a[i]), cross(wd[i], h)), cross(w[i], cross(w[i], h)));
      nn[i] = add(add(mul(I_[i], wd[i]), cross(w[i], mul(I_[i], w[i]))), cross(h, a[i]));
      w_prev = w[i];
      wd_prev = wd[i];
      a_prev = a[i];
    }
    Vec tau(n);
    // The tip: the tool wrench seen from F_n.
    Frame Xtip = compose(B_[n - 1], tool_);
    V3 f_next = mul(Xtip.R, f_tip);
    V3 n_next = add(mul(Xtip.R, n_tip), cross(Xtip.p, f_next));
    for (std::size_t k = n; k-- > 0;) {
      V3 ft = add(f[k], f_next);
      V3 nt = add(nn[k], n_next);
      tau[k] = revolute_[k] ? nt[2] : ft[2];
      if (k > 0) {
        const Frame& Xk = X[k];
        f_next = mul(Xk.R, ft);
        n_next = add(mul(Xk.R, nt), cross(Xk.p, f_next));
      }
    }
    return tau;
  }
};

}  // namespace

Derivation derive(const model::RobotModel& m, const DeriveOptions& opt) { return Deriver(m, opt).run(); }

}  // namespace gendyn::sym
