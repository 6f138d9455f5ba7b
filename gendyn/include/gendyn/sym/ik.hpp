#pragma once
// Closed-form inverse kinematics, derived from the model rather than written per robot.
//
// The tool pose is a product of factors, T = pre_1 · J_1(q_1) · post_1 · … · J_n(q_n) · post_n · tool,
// with J_i a rotation about z (cos/sin of θ_i = q_i + offset_i as two symbols c_i, s_i with
// c_i² + s_i² = 1) or a translation along z (x_i = q_i + offset_i). For every pair of cuts of that
// product (both sides of each motion factor, and the ends) the target pose T_d gives the equation
//   (factors left of cut a)⁻¹ · T_d · (factors right of cut b)⁻¹ = factors between the cuts,
// twelve entries plus the squared length of the position column (for arms of three joints or
// fewer, only the tool position is a target: the position column and its length, left cuts only).
// Cutting beside a rotation about z makes that joint's z-row and the lengths independent of it,
// which is where the classical invariants (the component along an axis, the distance from a
// shoulder) come from, without being told. The solver then repeats: among the equations that
// still have exactly one unknown, take the best kind —
//   a prismatic x_i in a linear equation (one solution), a revolute θ_i from two equations
//   A c + B s = C that fix c and s (atan2, one solution), θ_i from one such equation
//   (atan2(B, A) ± acos(C / √(A² + B²)), two), x_i from a quadratic (two) —
// each checked at random configurations (the equation holds there, and its pivot is not
// identically zero), and marks it known, until every joint is known or nothing applies ("no
// closed form"). Every branch of the plan becomes one candidate solution in the kernel; the
// runtime keeps the candidates whose forward kinematics reproduces the target (squared lengths
// can admit spurious ones), and reports workspace and singularity (see runtime/control/ik.hpp).

#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "gendyn/ir/graph.hpp"
#include "gendyn/model/robot_model.hpp"
#include "gendyn/sym/derive.hpp"

namespace gendyn::sym {

struct IkStep {
  enum class Kind { kLinear, kPair, kCosSin, kQuadratic };
  Kind kind = Kind::kLinear;
  int joint = 0;  // 0-based
  // kLinear: a, b (a x + b = 0); kPair: A1, B1, C1, A2, B2, C2 (A c + B s = C, twice);
  // kCosSin: A, B, C; kQuadratic: a, b, c (a x² + b x + c = 0).
  std::vector<GiNaC::ex> coeff;
  std::string source;  // the equation it came from, for the generated comment
  int branches() const { return kind == Kind::kCosSin || kind == Kind::kQuadratic ? 2 : 1; }
};

struct IkPlan {
  bool solved = false;
  std::string reason;          // when not solved: why, for the CLI
  bool position_only = false;  // ≤ 3 joints: the target is the tool position only
  std::vector<IkStep> steps;   // in solution order
  int solutions = 0;           // candidate solutions: the product of the steps' branches
  // The symbols the steps are written in: per joint c_i, s_i (revolute) or x_i (prismatic), and
  // the target pose's 3x4 entries, row-major (index r*4 + c of the 4x4 input).
  std::vector<GiNaC::symbol> c, s, x;
  std::vector<GiNaC::symbol> target;
};

IkPlan derive_ik(const model::RobotModel& m, const Derivation& d);

// The kernel `inverse_kinematics`: input `target` (4x4 row-major, as transforms() writes the tool
// frame), outputs q_sol[solutions * n] (candidate k in q_sol[k*n .. k*n + n)) and reach[solutions]
// (negative when candidate k's branch cannot reach the target: its smallest normalised
// discriminant, sin²ψ of each acos step, (b² − 4ac)/b² of a quadratic; 1 without either).
ir::Kernel lower_ik(const Derivation& d, const IkPlan& plan);

// One comment line per step ("q3: 2 solutions from ...").
std::vector<std::string> describe(const model::RobotModel& m, const IkPlan& plan);

}  // namespace gendyn::sym
