// Outputs that are never half-written: atomic files and staged directories.
#pragma once

#include <string>
#include <vector>

namespace bearing_cert {

/// Writes `content` to `path` through a temporary file in the same directory
/// and rename(2), so an interrupted run leaves either the old file or the new
/// one. Refuses to write over any of `inputs` (compared by device and inode).
/// @throws InputError for a refused or failed write (message names the path).
void WriteFileAtomic(const std::string& path, const std::string& content,
                     const std::vector<std::string>& inputs = {});

/// A directory built under a temporary name beside `target` and renamed into
/// place by Commit(). Destroyed without Commit() (error, exception), the
/// staging directory is removed and `target` is untouched.
class StagedDirectory {
 public:
  /// @param force replace an existing `target` (otherwise that is an error)
  /// @param inputs files that must not be inside or equal to `target`
  /// @throws InputError when `target` exists without force, would hold or
  ///   replace an input file, or cannot be created.
  StagedDirectory(const std::string& target, bool force, const std::vector<std::string>& inputs = {});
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
