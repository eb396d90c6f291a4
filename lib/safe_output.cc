#include "lib/safe_output.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "lib/errors.h"

namespace bearing_cert {
namespace {

namespace fs = std::filesystem;

std::string Suffix() {
  std::random_device rd;
  char buf[32];
  std::snprintf(buf, sizeof buf, ".tmp-%d-%08x", static_cast<int>(getpid()), static_cast<unsigned>(rd()));
  return buf;
}

bool SameFile(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  return stat(a.c_str(), &sa) == 0 && stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

// True when `file` exists and lies inside directory `dir` (or is it).
bool Inside(const std::string& file, const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(file, ec) || !fs::exists(dir, ec)) return false;
  const fs::path f = fs::weakly_canonical(file, ec), d = fs::weakly_canonical(dir, ec);
  auto fi = f.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++fi)
    if (fi == f.end() || *fi != *di) return false;
  return true;
}

}  // namespace

void WriteFileAtomic(const std::string& path, const std::string& content, const std::vector<std::string>& inputs) {
  for (const auto& in : inputs)
    if (SameFile(path, in)) throw InputError(path + ": refusing to overwrite the input file");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a directory, not a file to write");
  const std::string tmp = path + Suffix();
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot write: " + std::strerror(errno));
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw InputError(path + ": write failed: " + std::strerror(errno));
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot rename into place: " + why);
  }
}

StagedDirectory::StagedDirectory(const std::string& target, bool force, const std::vector<std::string>& inputs)
    : target_(target) {
  std::error_code ec;
  while (target_.size() > 1 && target_.back() == '/') target_.pop_back();
  if (target_.empty()) throw InputError("--out: an empty path is not an output directory");
  for (const auto& in : inputs)
    if (Inside(in, target_) || SameFile(in, target_))
      throw InputError(target_ + ": refusing to write over the input file " + in);
  if (fs::exists(target_, ec)) {
    if (!fs::is_directory(target_, ec)) throw InputError(target_ + ": exists and is not a directory");
    if (!force) throw InputError(target_ + ": already exists: pass --force to replace it");
  }
  const fs::path parent = fs::path(target_).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw InputError(target_ + ": the parent directory " + parent.string() + " does not exist");
  staging_ = target_ + Suffix();
  if (!fs::create_directory(staging_, ec))
    throw InputError(target_ + ": cannot create the output directory: " + ec.message());
}

StagedDirectory::~StagedDirectory() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedDirectory::Commit() {
  std::error_code ec;
  std::string old;
  if (fs::exists(target_, ec)) {
    old = target_ + Suffix() + ".old";
    fs::rename(target_, old, ec);
    if (ec) throw InputError(target_ + ": cannot move the existing directory aside: " + ec.message());
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    if (!old.empty()) fs::rename(old, target_, ec);
    throw InputError(target_ + ": cannot rename the report into place: " + ec.message());
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

}  // namespace bearing_cert
