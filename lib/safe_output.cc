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

// Canonical form of `p` (symbolic links resolved); `p` made absolute and
// normalised when it cannot be resolved.
fs::path Resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(p, ec);
  if (ec || r.empty()) r = fs::absolute(p, ec).lexically_normal();
  if (r.has_relative_path() && !r.has_filename()) r = r.parent_path();  // "a/b/" -> "a/b"
  return r;
}

// True when resolved path `inner` is `outer` or lies below it (at any depth).
bool Within(const fs::path& inner, const fs::path& outer) {
  auto ii = inner.begin();
  for (auto oi = outer.begin(); oi != outer.end(); ++oi, ++ii) {
    if (oi->empty()) continue;  // a trailing separator
    if (ii == inner.end() || *ii != *oi) return false;
  }
  return true;
}

// True when `file` exists and lies inside directory `dir` (or is it).
bool Inside(const std::string& file, const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(file, ec) || !fs::exists(dir, ec)) return false;
  return Within(Resolved(file), Resolved(dir));
}

// Why --force may not replace the existing directory `target` (resolved to
// `real`), or "" when it may: only a stamped directory that is not the root,
// $HOME, the current directory or an ancestor of either.
std::string WhyNotReplaceable(const std::string& target, const fs::path& real) {
  const std::string never = ": --force never replaces it";
  if (real == real.root_path()) return "is the filesystem root" + never;
  const char* home = std::getenv("HOME");
  if (home != nullptr && *home != '\0') {
    const fs::path h = Resolved(home);
    if (h == real) return "is the home directory" + never;
    if (Within(h, real)) return "is an ancestor of the home directory " + h.string() + never;
  }
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  if (!ec) {
    const fs::path c = Resolved(cwd);
    if (c == real) return "is the current directory" + never;
    if (Within(c, real)) return "is an ancestor of the current directory " + c.string() + never;
  }
  if (!IsStampedOutput(target))
    return std::string("was not written by bearing-cert (it has no ") + kOutputStamp +
           " stamp): --force replaces only a directory bearing-cert wrote; remove it yourself or choose another --out";
  return "";
}

}  // namespace

bool IsStampedOutput(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(dir, ec))) return false;
  return fs::is_regular_file(fs::symlink_status(fs::path(dir) / kOutputStamp, ec));
}

void WriteFileAtomically(const std::string& path, std::string_view bytes, const WriteRules& rules) {
  const std::string where = rules.context + path;
  for (const auto& in : rules.inputs)
    if (SameFile(path, in)) throw InputError(where + ": refusing to overwrite the input file");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(where + ": is a directory, not a file to write");
  if (rules.replaceable) {
    const fs::file_status st = fs::symlink_status(path, ec);
    if (fs::exists(st)) {
      if (!fs::is_regular_file(st))
        throw InputError(where + ": exists and is not a regular file; refusing to replace it");
      if (!rules.replaceable(path))
        throw InputError(where +
                         ": exists and was not written by bearing-cert; refusing to replace it (remove it "
                         "or choose another --out)");
    }
  }
  const std::string tmp = path + Suffix();
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(where + ": cannot write: " + std::strerror(errno));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      const std::string why = std::strerror(errno);
      std::remove(tmp.c_str());
      throw InputError(where + ": write failed: " + why);
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw InputError(where + ": cannot rename into place: " + why);
  }
}

void WriteFileAtomic(const std::string& path, const std::string& content, const std::vector<std::string>& inputs) {
  WriteRules rules;
  rules.inputs = inputs;
  WriteFileAtomically(path, content, rules);
}

StagedDirectory::StagedDirectory(const std::string& target, bool force, const std::vector<std::string>& inputs,
                                 const std::string& subcommand)
    : target_(target) {
  std::error_code ec;
  while (target_.size() > 1 && target_.back() == '/') target_.pop_back();
  if (target_.empty()) throw InputError("--out: an empty path is not an output directory");
  for (const auto& in : inputs)
    if (Inside(in, target_) || SameFile(in, target_))
      throw InputError(target_ + ": refusing to write over the input file " + in);
  const fs::file_status st = fs::symlink_status(target_, ec);
  if (fs::is_symlink(st))
    throw InputError(target_ + ": is a symbolic link: refusing to replace it or what it points to");
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) throw InputError(target_ + ": exists and is not a directory");
    if (!force) throw InputError(target_ + ": already exists: pass --force to replace it");
    const fs::path real = fs::canonical(target_, ec);
    if (ec) throw InputError(target_ + ": cannot resolve the existing directory: " + ec.message());
    const std::string why = WhyNotReplaceable(target_, real);
    if (!why.empty()) throw InputError(target_ + ": " + why);
  }
  const fs::path parent = fs::path(target_).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw InputError(target_ + ": the parent directory " + parent.string() + " does not exist");
  staging_ = target_ + Suffix();
  if (!fs::create_directory(staging_, ec))
    throw InputError(target_ + ": cannot create the output directory: " + ec.message());
  // The stamp goes in first, so whatever Commit() renames into place carries it.
  std::ofstream stamp(File(kOutputStamp), std::ios::binary | std::ios::trunc);
  stamp << "bearing-cert" << (subcommand.empty() ? "" : " " + subcommand) << "\n";
  stamp.close();
  if (!stamp) {
    const std::string why = std::strerror(errno);
    fs::remove_all(staging_, ec);
    throw InputError(target_ + ": cannot write the " + std::string(kOutputStamp) + " stamp: " + why);
  }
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
    throw InputError(target_ + ": cannot rename the output directory into place: " + ec.message());
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

}  // namespace bearing_cert
