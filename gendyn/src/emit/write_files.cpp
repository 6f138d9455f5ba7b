#include "gendyn/emit/write_files.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace gendyn::emit {
namespace fs = std::filesystem;

namespace {
bool same_content(const fs::path& p, const std::string& content) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str() == content;
}

// A file-size limit (ulimit -f) makes write() raise SIGXFSZ, whose default action kills the
// process and leaves the temporaries behind. While writing, ignore it: write() then fails with
// EFBIG and the files are cleaned up like any other write error.
class IgnoreSigxfsz {
 public:
  IgnoreSigxfsz() {
    struct sigaction ign {};
    ign.sa_handler = SIG_IGN;
    sigemptyset(&ign.sa_mask);
    saved_ok_ = ::sigaction(SIGXFSZ, &ign, &saved_) == 0;
  }
  ~IgnoreSigxfsz() {
    if (saved_ok_) ::sigaction(SIGXFSZ, &saved_, nullptr);
  }
  IgnoreSigxfsz(const IgnoreSigxfsz&) = delete;
  IgnoreSigxfsz& operator=(const IgnoreSigxfsz&) = delete;

 private:
  struct sigaction saved_ {};
  bool saved_ok_ = false;
};

// Writes `content` to a new file `tmp`; returns 0 or the errno of the first failing step.
int write_new(const fs::path& tmp, const std::string& content) {
  std::FILE* out = std::fopen(tmp.c_str(), "wbx");
  if (!out) return errno ? errno : EIO;
  int err = 0;
  if (std::fwrite(content.data(), 1, content.size(), out) != content.size()) err = errno ? errno : EIO;
  if (std::fflush(out) != 0 && !err) err = errno ? errno : EIO;
  if (::fsync(fileno(out)) != 0 && errno != EINVAL && !err) err = errno;
  if (std::fclose(out) != 0 && !err) err = errno ? errno : EIO;
  return err;
}
}  // namespace

int write_files(const std::string& dir, const std::vector<GeneratedFile>& files) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec)) throw WriteError("cannot create output directory '" + dir + "': " + ec.message());
  IgnoreSigxfsz ignore_sigxfsz;
  const std::string pid = std::to_string(::getpid());
  struct Staged {
    fs::path tmp, target, backup;
    bool existed = false, replaced = false;
  };
  std::vector<Staged> staged;
  // Puts every target back as it was and removes every temporary and backup.
  auto roll_back = [&] {
    std::error_code ignore;
    for (auto it = staged.rbegin(); it != staged.rend(); ++it) {
      if (it->replaced) {
        if (it->existed) fs::rename(it->backup, it->target, ignore);
        else fs::remove(it->target, ignore);
      }
      fs::remove(it->tmp, ignore);
      if (!it->backup.empty()) fs::remove(it->backup, ignore);
    }
  };

  // 1. Every changed file into a temporary beside its target.
  for (const GeneratedFile& f : files) {
    fs::path target = fs::path(dir) / f.name;
    if (same_content(target, f.content)) continue;
    Staged s;
    s.target = target;
    s.tmp = fs::path(dir) / ("." + f.name + ".tmp" + pid);
    fs::remove(s.tmp, ec);  // a stale temporary of an earlier, killed run with the same pid
    int err = write_new(s.tmp, f.content);
    if (err) {
      // A temporary that could not be created is not ours to remove.
      if (fs::exists(fs::symlink_status(s.tmp, ec))) staged.push_back(s);
      roll_back();
      throw WriteError("cannot write '" + target.string() + "': " + std::strerror(err));
    }
    staged.push_back(s);
  }

  // 2. Rename them over the targets. The existing target is hard-linked to a backup first, so a
  //    rename failing half-way (a target that is a directory, say) can put back the ones already
  //    replaced: on error no target changes.
  for (Staged& s : staged) {
    std::error_code st_ec;
    const fs::file_status st = fs::symlink_status(s.target, st_ec);
    s.existed = fs::exists(st);
    if (s.existed && !fs::is_directory(st)) {  // (a directory cannot be replaced: rename fails)
      s.backup = fs::path(dir) / ("." + s.target.filename().string() + ".tmp" + pid + ".old");
      fs::remove(s.backup, ec);
      fs::create_hard_link(s.target, s.backup, ec);
      if (ec) fs::copy_file(s.target, s.backup, ec);
      if (ec) {
        std::string why = ec.message();
        s.backup.clear();
        roll_back();
        throw WriteError("cannot replace '" + s.target.string() + "' (keeping a copy of it failed): " + why);
      }
    }
    fs::rename(s.tmp, s.target, ec);
    if (ec) {
      std::string why = ec.message();
      roll_back();
      throw WriteError("cannot replace '" + s.target.string() + "': " + why);
    }
    s.replaced = true;
  }
  for (const Staged& s : staged)
    if (!s.backup.empty()) fs::remove(s.backup, ec);
  return static_cast<int>(staged.size());
}

}  // namespace gendyn::emit
