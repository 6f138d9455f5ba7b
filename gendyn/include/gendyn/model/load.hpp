#pragma once
// Loading and validating a YAML model. Errors carry the file position of the offending node.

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

// Loads `path`: a URDF file when its name ends in ".urdf" (see load_urdf), else YAML. Throws
// ModelError on any syntax or validation problem.
RobotModel load_model(const std::string& path);
// Same, from text; `file_name` is used in diagnostics.
RobotModel load_model_from_string(const std::string& text, const std::string& file_name);

// Loads a URDF serial chain (docs/model_format.md, "URDF input"): every joint gets an explicit
// origin and axis, fixed joints are merged into their parent link, the chain must not branch.
// The tool frame is the one fixed end link beyond the last moving link (`tip` names it when
// there are several). Diagnostics carry the file position of the offending XML element.
RobotModel load_urdf(const std::string& path, const std::string& tip = "");
RobotModel load_urdf_from_string(const std::string& text, const std::string& file_name,
                                 const std::string& tip = "");

}  // namespace gendyn::model
