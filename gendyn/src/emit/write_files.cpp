#include "gendyn/emit/write_files.hpp"

#include <cerrno>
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
}  // namespace

int write_files(const std::string& dir, const std::vector<GeneratedFile>& files) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw WriteError("cannot create output directory '" + dir + "': " + ec.message());
  std::vector<std::pair<fs::path, fs::path>> staged;  // temp, target
  auto cleanup = [&] {
    for (auto& [tmp, target] : staged) fs::remove(tmp, ec);
  };
  for (const GeneratedFile& f : files) {
    fs::path target = fs::path(dir) / f.name;
    if (same_content(target, f.content)) continue;
    fs::path tmp = fs::path(dir) / ("." + f.name + ".tmp" + std::to_string(::getpid()));
    std::FILE* out = std::fopen(tmp.c_str(), "wb");
    if (!out) {
      int err = errno;
      cleanup();
      throw WriteError("cannot write '" + tmp.string() + "': " + std::strerror(err));
    }
    staged.push_back({tmp, target});
    bool ok = std::fwrite(f.content.data(), 1, f.content.size(), out) == f.content.size();
    ok = (std::fflush(out) == 0) && ok;
    ok = (::fsync(fileno(out)) == 0 || errno == EINVAL) && ok;
    int err = errno;
    ok = (std::fclose(out) == 0) && ok;
    if (!ok) {
      cleanup();
      throw WriteError("cannot write '" + target.string() + "': " + std::strerror(err ? err : EIO));
    }
  }
  for (auto& [tmp, target] : staged) {
    fs::rename(tmp, target, ec);
    if (ec) {
      cleanup();
      throw WriteError("cannot replace '" + target.string() + "': " + ec.message());
    }
  }
  return static_cast<int>(staged.size());
}

}  // namespace gendyn::emit
