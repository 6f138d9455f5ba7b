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
//
// A constant tool is taken off the target first when the whole pose is the target: T_d · tool⁻¹ is
// the pose of link frame n, so the tool's (generic) rotation never enters the products (the kernel
// still takes the tool pose and multiplies by the constant tool⁻¹ itself). The search is bounded by
// a work budget (IkOptions), counted in terms multiplied out, so giving up is deterministic; a
// wall-clock limit is only a safety net.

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

struct IkOptions {
  // Work units the search may spend: terms of the products it multiplies out (each bounded before it
  // is formed) plus terms of the equations it examines; about 2 µs and 100 bytes each. The shipped
  // 6-DOF ur3 (and a UR5, PUMA or KUKA-like arm with a tool of any orientation) takes at most 2e5; a
  // chain of general geometry can take billions, so the search gives up.
  static constexpr long kDefaultBudget = 800'000;
  long budget = kDefaultBudget;
  // A product entry with more terms than this (bounded before it is formed) is not formed, nor the
  // equations built from it: no usable closed form has coefficients that long (the ur3's longest
  // has 91), and the search goes on without them. The same for a squared length of the position,
  // whose squares collapse on the circle (the ur3's largest: 6131 products).
  static constexpr long kDefaultMaxTerms = 1000;
  long max_terms = kDefaultMaxTerms;
  static constexpr long kDefaultMaxSquareTerms = 50'000;
  long max_square_terms = kDefaultMaxSquareTerms;
  double max_seconds = 60;  // safety net only (nondeterministic): the budget should stop it long before
};

struct IkPlan {
  bool solved = false;
  bool budget_exhausted = false;  // not solved because the search ran out of budget (or time)
  long work = 0;                  // work units spent (see IkOptions::budget)
  std::string reason;          // when not solved: why, for the CLI
  bool position_only = false;  // ≤ 3 joints: the target is the tool position only
  std::vector<IkStep> steps;   // in solution order
  int solutions = 0;           // candidate solutions: the product of the steps' branches
  // The symbols the steps are written in: per joint c_i, s_i (revolute) or x_i (prismatic), and
  // the target pose's 3x4 entries, row-major (index r*4 + c of the 4x4 input).
  std::vector<GiNaC::symbol> c, s, x;
  std::vector<GiNaC::symbol> target;
  // The target of link frame n the steps are written in, T_d · tool⁻¹, 3x4 row-major: its own
  // symbols, standing for frame_target_of (in `target`), when the tool was taken off; else `target`.
  std::vector<GiNaC::symbol> frame_target;
  std::vector<GiNaC::ex> frame_target_of;
};

IkPlan derive_ik(const model::RobotModel& m, const Derivation& d, const IkOptions& opt = {});

// The kernel `inverse_kinematics`: input `target` (4x4 row-major, as transforms() writes the tool
// frame), outputs q_sol[solutions * n] (candidate k in q_sol[k*n .. k*n + n)) and reach[solutions]
// (negative when candidate k's branch cannot reach the target: its smallest normalised
// discriminant, sin²ψ of each acos step, (b² − 4ac)/b² of a quadratic; 1 without either).
ir::Kernel lower_ik(const Derivation& d, const IkPlan& plan);

// One comment line per step ("q3: 2 solutions from ...").
std::vector<std::string> describe(const model::RobotModel& m, const IkPlan& plan);

// Σ_k Π factors[k] multiplied out, the factors already expanded: GiNaC's expanded form, as
// expand() gives it, but every product of terms is formed once and collected in one sum, where
// mul::expand adds the partial products up one partial sum at a time (quadratic in the length of
// the result, which is what made long expansions take minutes). Used here and by the report's raw stage.
GiNaC::ex multiply_out(const std::vector<GiNaC::exvector>& products);

}  // namespace gendyn::sym
