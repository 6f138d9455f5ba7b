#pragma once
// Writing generated files without ever leaving one half-written or clobbered: each file goes to
// a temporary in the target directory first; only when every temporary is complete are they
// renamed over the targets. Files whose content is unchanged are not touched (keeps mtimes, so
// builds do not recompile).

#include <stdexcept>
#include <string>
#include <vector>

#include "gendyn/emit/cpp_emitter.hpp"

namespace gendyn::emit {

class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Returns the number of files actually (re)written. Throws WriteError; on error no target changes
// (targets already renamed over are put back from hard-linked backups) and no temporary is left.
// SIGXFSZ is ignored while it runs (process-wide), so a file-size limit is a WriteError (EFBIG).
int write_files(const std::string& dir, const std::vector<GeneratedFile>& files);

}  // namespace gendyn::emit
