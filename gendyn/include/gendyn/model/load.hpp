#pragma once
// Loading and validating a YAML model. Errors carry the file position of the offending node.

#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include "gendyn/model/robot_model.hpp"

namespace gendyn::model {

// A diagnostic: "file:line:col: error: message".
class ModelError : public std::runtime_error {
 public:
  ModelError(std::string file, SourcePos pos, std::string message);
  const std::string& file() const { return file_; }
  SourcePos pos() const { return pos_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  SourcePos pos_;
  std::string message_;
};

// True if `name` can name a model, parameter or joint in generated C++: an identifier that is not
// a C++ keyword nor one of the kernels' own argument names.
bool is_usable_identifier(const std::string& name);
// A usable identifier made of `name`: other characters become '_', a leading digit (or an empty
// name) gets `prefix`, a keyword or argument name a trailing '_' ("2dof planar" -> "robot_2dof_planar").
std::string identifier_of(const std::string& name, const std::string& prefix);

// How a URDF (or the URDF under a YAML model) is read; the CLI's --tip, --root, --lock, --kinematic-tree,
// --snap-angles and --name. Empty fields leave the file's (or the YAML's) choice.
struct LoadOptions {
  // Keep the URDF's whole kinematic tree below the root (legged robots, dual arms, hands) instead
  // of one chain: every moving joint is a joint, in depth-first order (file order among siblings).
  bool tree = false;
  // How the URDF's root link moves (a URDF never says): "fixed", "floating" (a free-flying root:
  // legged robots, humanoids), "planar" (a mobile base: joints base_x, base_y, base_yaw before the
  // URDF's, the root link on the last), or empty for the YAML's `base:` (else fixed).
  std::string base;
  std::string tip;   // the link the chain ends at (tree: the link whose frame is the tool frame)
  std::string root;  // the link the chain starts from (default: the URDF's root)
  // Joints off the chain locked at a position (rad or m); the others are locked at 0 (a mimic
  // joint at its relation to the joint it mimics). Tree: these joints only, each made rigid (the
  // moving joints below one stay joints).
  std::map<std::string, double> locks;
  std::string name;  // replaces the robot's name before it is checked
  // Angles within this of a multiple of π/2 are exact right angles (0: keep the file's values);
  // negative: the default, 1e-9 rad.
  double snap_tolerance = -1.0;
  // Links whose inertial data the caller replaces (a YAML model on the URDF): not checked here.
  std::set<std::string> inertia_given;
};

inline constexpr double kDefaultSnapTolerance = 1e-9;

// Loads `path`: a URDF file when its name ends in ".urdf" (see load_urdf), else YAML. Throws
// ModelError on any syntax or validation problem.
RobotModel load_model(const std::string& path, const LoadOptions& opt = {});
// Same, from text; `file_name` is used in diagnostics.
RobotModel load_model_from_string(const std::string& text, const std::string& file_name, const LoadOptions& opt = {});

// Loads the serial chain of a URDF (docs/model_format.md, "URDF input"): from the root (or
// opt.root) to opt.tip, or without a tip along the unbranched trunk. Every joint gets an explicit
// origin and axis; fixed joints, and every subtree off the chain locked at its position, are
// merged into the link they hang from (their inertia lumped exactly) and become named frames;
// mimic joints on the chain are coupled coordinates. Diagnostics carry the file position of the
// offending XML element; model.notes say what was locked, snapped, renamed or chosen. With
// opt.tree, the whole tree below the root instead (Joint::parent set, every link a link frame,
// the tool or a named frame; floating and planar joints in it are an error).
RobotModel load_urdf(const std::string& path, const LoadOptions& opt = {});
RobotModel load_urdf_from_string(const std::string& text, const std::string& file_name, const LoadOptions& opt = {});

}  // namespace gendyn::model
