// Outputs that are never half-written: atomic files and staged directories.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace bearing_cert {

/// What WriteFileAtomically may write over.
struct WriteRules {
  /// Files never written over, under any name (compared by device and inode).
  std::vector<std::string> inputs;
  /// Unset: an existing file at the path is replaced. Set: it is replaced
  /// only when it is a regular file (not a symbolic link) and
  /// replaceable(path) is true, i.e. bearing-cert wrote it; otherwise the
  /// write is refused.
  std::function<bool(const std::string& path)> replaceable;
  /// Put before every message ("--out DIR: "); empty: messages start with the path.
  std::string context;
};

/// The one way bearing-cert writes a file: `bytes` go to a temporary file in
/// the same directory, which rename(2) moves onto `path`, so an interrupted
/// run leaves either the old file or the new one, never a half-written one.
/// @throws InputError for a refused or failed write, one line naming the path.
void WriteFileAtomically(const std::string& path, std::string_view bytes, const WriteRules& rules = {});

/// WriteFileAtomically with only `inputs` protected.
void WriteFileAtomic(const std::string& path, const std::string& content, const std::vector<std::string>& inputs = {});

/// Name of the stamp file bearing-cert puts in every directory it writes
/// (one line: "bearing-cert SUBCOMMAND"). Only a directory holding it as a
/// regular file may be replaced by --force.
inline constexpr const char* kOutputStamp = ".bearing-cert-output";

/// True when `dir` is a directory (not a symbolic link) holding kOutputStamp
/// as a regular file (not a symbolic link): a directory bearing-cert wrote.
bool IsStampedOutput(const std::string& dir);

/// A directory built under a temporary name beside `target` and renamed into
/// place by Commit(). Destroyed without Commit() (error, exception), the
/// staging directory is removed and `target` is untouched. The staging
/// directory carries kOutputStamp from the start.
class StagedDirectory {
 public:
  /// @param force replace an existing `target` (otherwise that is an error),
  ///   but only one bearing-cert wrote (stamped), never a symbolic link, the
  ///   filesystem root, $HOME or an ancestor of it, the current directory or
  ///   an ancestor of it. Everything is checked here, before anything is
  ///   created or moved.
  /// @param inputs files that must not be inside (at any depth) or equal to `target`
  /// @param subcommand named in the stamp ("report", "reproduce", ...)
  /// @throws InputError ("PATH: reason") when `target` exists without force,
  ///   may not be replaced, would hold or replace an input file, or cannot be
  ///   created.
  StagedDirectory(const std::string& target, bool force, const std::vector<std::string>& inputs = {},
                  const std::string& subcommand = "");
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  /// The staging directory to write into.
  const std::string& path() const { return staging_; }
  /// Path of `name` inside the staging directory.
  std::string File(const std::string& name) const { return staging_ + "/" + name; }
  /// Moves the staging directory to `target` (replacing it when forced).
  /// @throws InputError when the rename fails.
  void Commit();

 private:
  std::string target_, staging_;
  bool committed_ = false;
};

}  // namespace bearing_cert
