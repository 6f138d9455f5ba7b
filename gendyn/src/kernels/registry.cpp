#include "gendyn/kernels/registry.hpp"

#include <algorithm>
#include <stdexcept>

#include "gendyn/sym/kernel_lowering.hpp"

namespace gendyn::kernels {

const std::vector<KernelSpec>& kernel_registry() {
  // clang-format off
  static const std::vector<KernelSpec> kRegistry = {
      {.name = "transforms",
       .family = "transforms",
       .args = {{"q", false, "kNq"}, {"T", true, "kFrames, 4, 4"}},
       .doc = "// T (kFrames 4x4 poses in the base frame, row-major, 16 each): the link frames, the tool at\n"
              "// kToolFrame, then the named frames; kFrameNames and frame::NAME index them. Translations in m.",
       .core = true,
       .inertia = false,
       .lower = sym::lower_transforms,
       .raw = sym::raw_transforms},
      {.name = "dynamics",
       .family = "dynamics",
       .args = {{"q", false, "kNq"},
                {"qd", false, "kDof"},
                {"base_acc", false, "3", true},
                {"f_ext", false, "3", true},
                {"m_ext", false, "3", true},
                {"M", true, "kDof, kDof"},
                {"V", true, "kDof"},
                {"G", true, "kDof"},
                {"F", true, "kDof"}},
       .doc = "// The joint-space dynamics tau = M(q) qdd + V(q, qd) + G(q) + F in its parts (tau: N m at a revolute\n"
              "// joint, N at a prismatic one). M (kDof x kDof, row-major, M[r*kDof + c]): the mass matrix, symmetric,\n"
              "// reflected rotor inertia N^2 J_m on its diagonal (kg m^2, kg m or kg by the joints' kinds). V (kDof):\n"
              "// Coriolis and centrifugal forces. G (kDof): gravity, the forces that hold the arm still. F (kDof):\n"
              "// friction(qd) + J^T [f_ext; m_ext] + the base acceleration's share. q in rad or m, qd in rad/s or m/s;\n"
              "// base_acc (3, m/s^2): the base's linear acceleration, base frame (it acts like gravity - base_acc);\n"
              "// f_ext (3, N), m_ext (3, N m): the force and moment the tool exerts on its environment, tool frame,\n"
              "// the moment about the tool-frame origin.",
       .core = true,
       .lower = sym::lower_dynamics,
       .raw = sym::raw_dynamics,
       .raw_friction = true},
      {.name = "inverse_dynamics",
       .family = "inverse_dynamics",
       .args = {{"q", false, "kNq"}, {"qd", false, "kDof"}, {"qdd", false, "kDof"}, {"tau", true, "kDof"}},
       .doc = "// tau (kDof) = M(q) qdd + V(q, qd) + G(q) + friction(qd): the joint forces (N m revolute, N prismatic)\n"
              "// that give the arm the accelerations qdd (rad/s^2 or m/s^2) at q (rad or m) and qd (rad/s or m/s),\n"
              "// with no tool wrench and a still base (dynamics() has both).",
       .core = true,
       .lower = sym::lower_inverse_dynamics,
       .raw = sym::raw_inverse_dynamics,
       .raw_friction = true},
      {.name = "mass_matrix",
       .family = "dynamics",
       .args = {{"q", false, "kNq"}, {"M", true, "kDof, kDof"}},
       .doc = "// M (kDof x kDof, row-major, M[r*kDof + c]) of tau = M(q) qdd + V + G + F at q (rad or m): symmetric\n"
              "// positive definite, reflected rotor inertia N^2 J_m on its diagonal; kg m^2 between revolute joints,\n"
              "// kg between prismatic ones, kg m between one of each.",
       .core = true,
       .lower = sym::lower_mass_matrix,
       .raw = sym::raw_mass_matrix},
      {.name = "gravity",
       .family = "dynamics",
       .args = {{"q", false, "kNq"}, {"G", true, "kDof"}},
       .doc = "// G (kDof) of tau = M qdd + V + G(q) + F at q (rad or m): the joint forces that hold the arm still\n"
              "// against gravity (N m revolute, N prismatic).",
       .core = true,
       .lower = sym::lower_gravity,
       .raw = sym::raw_gravity},
      {.name = "jacobian",
       .family = "kinematics",
       .args = {{"q", false, "kNq"}, {"J", true, "6, kDof"}},
       .doc = "// J (6 x kDof, row-major): tool-origin velocity and angular velocity, base axes (world axes on a\n"
              "// floating base): (v; w) = J qd.",
       .inertia = false,
       .lower = sym::lower_jacobian,
       .raw = sym::raw_jacobian,
       .eigen = "Jacobian"},
      {.name = "jacobian_tool",
       .family = "kinematics",
       .args = {{"q", false, "kNq"}, {"J", true, "6, kDof"}},
       .doc = "// J (6 x kDof, row-major): the same Jacobian in the tool frame's axes.",
       .inertia = false,
       .lower = sym::lower_jacobian_tool,
       .raw = sym::raw_jacobian_tool,
       .eigen = "Jacobian"},
      {.name = "frame_jacobians",
       .family = "kinematics",
       .args = {{"q", false, "kNq"}, {"J", true, "kFrames, 6, kDof"}},
       .doc = "// J (kFrames blocks of 6 x kDof, row-major): block f is the base-axes (floating base: world-axes)\n"
              "// Jacobian of the origin of frame f of transforms() (kFrameNames, frame::NAME); columns of joints\n"
              "// beyond it are zero.",
       .inertia = false,
       .lower = sym::lower_frame_jacobians,
       .frame_blocks = true},
      {.name = "frame_jacobians_local",
       .family = "kinematics",
       .args = {{"q", false, "kNq"}, {"J", true, "kFrames, 6, kDof"}},
       .doc = "// J (kFrames blocks of 6 x kDof, row-major): as frame_jacobians, each block in its own frame's axes\n"
              "// (frame f's origin velocity and angular velocity, seen from frame f).",
       .inertia = false,
       .lower = sym::lower_frame_jacobians_local,
       .frame_blocks = true},
      {.name = "jacobian_dot",
       .family = "kinematics",
       .args = {{"q", false, "kNq"}, {"qd", false, "kDof"}, {"Jd", true, "6, kDof"}, {"Jdqd", true, "6"}},
       .doc = "// Jd = dJ/dt (6 x kDof, the axes of jacobian) and Jdqd = Jd qd: tool acceleration = J qdd + Jdqd.",
       .inertia = false,
       .lower = sym::lower_jacobian_dot},
      {.name = "frame_jacobians_dot",
       .family = "kinematics",
       .args = {{"q", false, "kNq"}, {"qd", false, "kDof"}, {"Jdqd", true, "kFrames, 6"}},
       .doc = "// Jdqd (kFrames blocks of 6): block f is dJ_f/dt qd for frame f's Jacobian of frame_jacobians (base\n"
              "// axes; world axes on a floating base), so frame f's origin acceleration and angular acceleration are\n"
              "// J_f qdd + Jdqd_f: the term of a contact's acceleration constraint (a foot that does not move).",
       .inertia = false,
       .lower = sym::lower_frame_jacobians_dot,
       .frame_blocks = true},
      {.name = "coriolis",
       .family = "dynamics",
       .args = {{"q", false, "kNq"}, {"qd", false, "kDof"}, {"C", true, "kDof, kDof"}},
       .doc = "// C (kDof x kDof) from the Christoffel symbols of M: V = C qd, and dM/dt - 2C is skew-symmetric. On a\n"
              "// floating base (Hamel's equations) the symbols are taken along each velocity coordinate's tangent and\n"
              "// the base twist's rows and columns also hold -ad*: dM/dt along the motion - 2C is still skew.",
       .lower = sym::lower_coriolis,
       .eigen = "Matrix"},
      {.name = "center_of_mass",
       .family = "centroidal",
       .args = {{"q", false, "kNq"}, {"com", true, "3"}, {"J", true, "3, kDof"}},
       .doc = "// com (3): the centre of mass of the links, base axes (world axes on a floating base, whose own body is\n"
              "// part of it; a fixed base's is not); J (3 x kDof, row-major): its Jacobian, com velocity = J qd.",
       .lower = sym::lower_center_of_mass,
       .raw = sym::raw_center_of_mass},
      {.name = "centroidal_momentum",
       .family = "centroidal",
       .args = {{"q", false, "kNq"}, {"qd", false, "kDof"}, {"A", true, "6, kDof"}, {"Adqd", true, "6"}},
       .doc = "// A (6 x kDof, row-major): the centroidal momentum matrix, (linear momentum; angular momentum about\n"
              "// the centre of mass) = A qd, axes as center_of_mass (the links' rigid bodies, not the motors'\n"
              "// rotors); Adqd = dA/dt qd: the momentum's rate = A qdd + Adqd (on a floating base the external\n"
              "// wrenches about the centre of mass).",
       // No raw stage: expanding A_G's entries (quotients by the total mass) takes work that depends on
       // GiNaC's term order, so whether it fits its budget would depend on memory addresses.
       .lower = sym::lower_centroidal_momentum},
      {.name = "forward_dynamics",
       .family = "forward_dynamics",
       .args = {{"q", false, "kNq"}, {"qd", false, "kDof"}, {"tau", false, "kDof"}, {"qdd", true, "kDof"}},
       .doc = "// qdd = M^-1 (tau - V - G - F): joint accelerations under applied joint forces tau (no base\n"
              "// acceleration, no tool wrench): M factored in the kernel (LDL^T) or the articulated-body\n"
              "// algorithm, whichever costs fewer operations for the model (its definition says which).",
       .lower = sym::lower_forward_dynamics,
       .eigen = "Vector"},
      {.name = "bias",
       .family = "inverse_dynamics",
       .args = {{"q", false, "kNq"}, {"qd", false, "kDof"}, {"h", true, "kDof"}},
       .doc = "// h (kDof) = V(q, qd) + G(q) + friction(qd), the bias C(q, qd) qd + G(q) with friction: tau of\n"
              "// inverse_dynamics at qdd = 0 without the work its accelerations carry, so tau = M qdd + h (N m\n"
              "// revolute, N prismatic; on a floating base the first six rows are the wrench on the base).",
       .lower = sym::lower_bias,
       .raw = sym::raw_bias,
       .raw_friction = true,
       .eigen = "Vector"},
      {.name = "inverse_dynamics_derivatives",
       .family = "inverse_dynamics",
       .args = {{"q", false, "kNq"},
                {"qd", false, "kDof"},
                {"qdd", false, "kDof"},
                {"dtau_dq", true, "kDof, kDof"},
                {"dtau_dqd", true, "kDof, kDof"}},
       .doc = "// dtau_dq, dtau_dqd (kDof x kDof, row-major, [i*kDof + j] = d tau_i / d x_j) of\n"
              "// inverse_dynamics at (q, qd, qdd). On a floating base column j < 6 of dtau_dq is the derivative\n"
              "// along the base's own axis j (q (+) eps e_j: moved along it, j < 3, or turned about it).",
       .lower = sym::lower_inverse_dynamics_derivatives},
      {.name = "forward_dynamics_derivatives",
       .family = "forward_dynamics",
       .args = {{"q", false, "kNq"},
                {"qd", false, "kDof"},
                {"tau", false, "kDof"},
                {"qdd", true, "kDof"},
                {"dqdd_dq", true, "kDof, kDof"},
                {"dqdd_dqd", true, "kDof, kDof"},
                {"Minv", true, "kDof, kDof"}},
       .doc = "// qdd as forward_dynamics, its derivatives dqdd_dq and dqdd_dqd (row-major) and\n"
              "// Minv = d qdd / d tau = M^-1; dqdd_dq's columns as dtau_dq's.",
       .lower = sym::lower_forward_dynamics_derivatives},
      {.name = "forward_dynamics_aba",
       .family = "forward_dynamics",
       .args = {{"q", false, "kNq"}, {"qd", false, "kDof"}, {"tau", false, "kDof"}, {"qdd", true, "kDof"}},
       .doc = "// qdd as forward_dynamics, by the articulated-body algorithm (not emitted: the driver keeps the\n"
              "// cheaper of the two as forward_dynamics).",
       .lower = sym::lower_forward_dynamics_aba,
       .alternative_of = "forward_dynamics",
       .independent_joints = true},
      {.name = "regressor",
       .family = "regressor",
       .args = {{"q", false, "kNq"},
                {"qd", false, "kDof"},
                {"qdd", false, "kDof"},
                {"Y", true, "kDof, kNumBaseParams"}},
       .doc = "// Y (kDof x kNumBaseParams, row-major): inverse_dynamics(q, qd, qdd) = Y beta for the base\n"
              "// parameters beta = base_parameters(pi) (kBaseParamDefaults for the model as written). On a\n"
              "// floating base the rows and arguments are inverse_dynamics' (base wrench first) and pi starts with\n"
              "// the base body's own parameters (suffix _0).",
       .independent_joints = true},
      {.name = "regressor_passivity",
       .family = "regressor",
       .args = {{"q", false, "kNq"},
                {"qd", false, "kDof"},
                {"qd_r", false, "kDof"},
                {"qdd_r", false, "kDof"},
                {"Y", true, "kDof, kNumBaseParams"}},
       .doc = "// Y (kDof x kNumBaseParams, row-major) with M(q) qdd_r + C(q, qd) qd_r + G(q) + F(qd) = Y beta\n"
              "// (Slotine-Li's regressor, on reference velocity qd_r and acceleration qdd_r; C the coriolis kernel's).",
       .selected_with = "regressor",
       .independent_joints = true},
      {.name = "inverse_kinematics",
       .family = "kinematics",
       .args = {{"target", false, "4, 4"}, {"q_sol", true, "kIkSolutions, kDof"}, {"reach", true, "kIkSolutions"}},
       .doc = "// q_sol (kIkSolutions x kDof, row-major): candidate joint positions for the tool pose target;\n"
              "// reach[k] < 0 when candidate k's branch cannot reach it (the smallest normalised discriminant\n"
              "// on its way: sin^2 of each acos step's angle, b^2 - 4ac over b^2 of a quadratic; 1 if none).",
       .inertia = false,
       .independent_joints = true,
       .chain_only = true,
       .fixed_base_only = true},
  };
  // clang-format on
  return kRegistry;
}

const KernelSpec* find_spec(std::string_view name) {
  for (const KernelSpec& s : kernel_registry())
    if (name == s.name) return &s;
  return nullptr;
}

const KernelSpec& spec(std::string_view name) {
  if (const KernelSpec* s = find_spec(name)) return *s;
  throw std::logic_error("unknown kernel " + std::string(name));
}

const std::vector<std::string>& families() {
  static const std::vector<std::string> kFamilies = [] {
    std::vector<std::string> f;
    for (const KernelSpec& s : kernel_registry())
      if (std::find(f.begin(), f.end(), s.family) == f.end()) f.push_back(s.family);
    return f;
  }();
  return kFamilies;
}

const std::vector<std::string>& optional_kernels() {
  static const std::vector<std::string> kOptional = [] {
    std::vector<std::string> names;
    for (const KernelSpec& s : kernel_registry())
      if (!s.core && !s.alternative_of && !s.selected_with) names.push_back(s.name);
    return names;
  }();
  return kOptional;
}

std::vector<std::string> generated_files(const std::string& name) {
  std::vector<std::string> files{name + ".hpp", name + "_model.hpp", name + "_eigen.hpp", name + "_batch.hpp", name + "_batch.cpp"};
  for (const std::string& f : families()) {
    files.push_back(name + "_" + f + ".hpp");
    files.push_back(name + "_" + f + ".cpp");
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string cmake_manifest() {
  std::string s =
      "# The files gendyn writes for a model named @NAME@, sorted as its depfile lists them. Written by\n"
      "# `gendyn --manifest` from the kernel registry (gendyn/src/kernels/registry.cpp); do not edit:\n"
      "# the test manifest_is_current keeps it so. gendyn_add_model() reads it (GendynAddModel.cmake).\n"
      "set(GENDYN_MODEL_FILES";
  for (const std::string& f : generated_files("@NAME@")) s += "\n    " + f;
  return s + ")\n";
}

}  // namespace gendyn::kernels
