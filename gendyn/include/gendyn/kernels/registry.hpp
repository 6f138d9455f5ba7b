#pragma once
// The kernel families in one table. kernel_registry() says what every generated kernel is: its
// name, the file family it is emitted into, its signature, its doc comment, whether it is always
// generated or optional (--kernels), whether it depends on the inertia (if not, its regrouped twin
// is the same kernel and never cheaper), how it is derived (its lowering from a derivation) and its
// raw form for the report. Everything that lists kernels follows from it: the lowering
// (sym::lower), the driver's choices and raw stage, the emitter's declarations, definitions, doc
// comments, Kernels bindings, Eigen overloads and files, the CLI's and the YAML's kernel names, and
// the manifest of generated files that gendyn_add_model() reads (gendyn --manifest). A new family
// is its derivation, one entry in registry.cpp and its test.
//
// The header needs neither GiNaC nor the derivation: the emitter and the model loader read the
// table without them.

#include <string>
#include <string_view>
#include <vector>

namespace GiNaC {
class ex;
}
namespace gendyn::sym {
class KernelBuilder;
struct Derivation;
}  // namespace gendyn::sym

namespace gendyn::kernels {

struct Arg {
  const char* name;   // the generated parameter's name (an array)
  bool output;        // double* (else const double*)
  const char* shape;  // its shape in the model's constants, row-major ("kDof, kDof"; "3"; q: "kNq")
  bool optional = false;  // bindings may leave it out: zeros (the base acceleration, the tool wrench)
};

struct KernelSpec {
  const char* name;
  const char* family;     // emitted into NAME_<family>.hpp and .cpp (families())
  std::vector<Arg> args;  // the signature; a trailing `const Params& p` when the model has parameters
  const char* doc;        // the generated doc comment: lines of "// ...", the last without "\n"
  bool core = false;      // always generated (the five); else optional, chosen with --kernels
  bool inertia = true;    // depends on the inertial parameters (false: kinematics)
  // Builds the kernel's outputs from a derivation (sym/lower_*.cpp). Null for the kernels the
  // driver builds from a derivation of their own (the regressors, inverse kinematics).
  void (*lower)(sym::KernelBuilder&) = nullptr;
  // The outputs the report's raw stage expands and counts (null: none), and whether the kernel
  // adds joint friction to them (counted as the kernel computes it: its law has no expanded form).
  std::vector<GiNaC::ex> (*raw)(const sym::Derivation&) = nullptr;
  bool raw_friction = false;
  // Set: not a kernel of its own but another formulation of that one, built with it; the driver
  // emits the cheaper under that name and both stay in the report.
  const char* alternative_of = nullptr;
  // Set: chosen with that kernel (--kernels names that one) and built with it.
  const char* selected_with = nullptr;
  bool independent_joints = false;  // not built when the chain has coupled (mimic) joints
  bool chain_only = false;          // not built for a kinematic tree
  const char* eigen = nullptr;      // the Eigen overload's result type (Vector, Matrix, Jacobian), if any
  bool frame_blocks = false;        // the output holds kFrames blocks, one per frame (for comments)
  // Not built on a floating base: the Christoffel symbols and the derivatives are of coordinates
  // whose rates are the velocities, which the base's quaternion and twist are not; the
  // articulated-body algorithm, the regressors and inverse kinematics are fixed-base (for now).
  bool fixed_base_only = false;
};

// Every kernel, in the order the generator builds, reports and emits them.
const std::vector<KernelSpec>& kernel_registry();

// The entry of `name`: null (find_spec) or std::logic_error (spec) for an unknown one.
const KernelSpec* find_spec(std::string_view name);
const KernelSpec& spec(std::string_view name);

// The file families, in the order their files are emitted.
const std::vector<std::string>& families();

// The optional kernels' names (what --kernels and the YAML's `kernels:` choose from), in order.
const std::vector<std::string>& optional_kernels();

// The files gendyn writes for a model `name`, sorted: NAME.hpp, NAME_model.hpp, NAME_eigen.hpp,
// NAME_batch.hpp and .cpp (empty without --batch)
// and a header and source per family (every one, whichever kernels are chosen).
std::vector<std::string> generated_files(const std::string& name);

// The manifest gendyn_add_model() reads (cmake/GendynManifest.cmake): those files for a model
// named @NAME@, as a CMake list.
std::string cmake_manifest();

}  // namespace gendyn::kernels
