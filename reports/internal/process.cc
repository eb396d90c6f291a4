#include "reports/internal/process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string_view>

extern char** environ;

namespace bearing_cert::internal {
namespace {

bool IsExecutableFile(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

// posix_spawn_file_actions_t with its destroy, and the first error of the adds.
class FileActions {
 public:
  FileActions() : error_(::posix_spawn_file_actions_init(&fa_)), initialised_(error_ == 0) {}
  ~FileActions() {
    if (initialised_) ::posix_spawn_file_actions_destroy(&fa_);
  }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;

  void Open(int fd, const char* path, int flags) { Keep(::posix_spawn_file_actions_addopen(&fa_, fd, path, flags, 0)); }
  void Dup2(int from, int to) { Keep(::posix_spawn_file_actions_adddup2(&fa_, from, to)); }
  void Close(int fd) { Keep(::posix_spawn_file_actions_addclose(&fa_, fd)); }
  void Chdir(const char* dir) { Keep(::posix_spawn_file_actions_addchdir_np(&fa_, dir)); }
  int error() const { return error_; }
  const posix_spawn_file_actions_t* get() const { return &fa_; }

 private:
  void Keep(int e) {
    if (error_ == 0) error_ = e;
  }
  posix_spawn_file_actions_t fa_;
  int error_;
  bool initialised_;
};

}  // namespace

std::string FindExecutable(const std::string& program) {
  if (program.empty()) return {};
  if (program.find('/') != std::string::npos) return IsExecutableFile(program) ? program : std::string();
  // The lookup posix_spawnp makes (an empty entry is the current directory),
  // done here only to name the file before anything runs.
  const char* env = std::getenv("PATH");
  const std::string_view dirs = env ? env : "/usr/bin:/bin";
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string_view dir = dirs.substr(start, end - start);
    const std::string candidate = (dir.empty() ? std::string(".") : std::string(dir)) + "/" + program;
    if (IsExecutableFile(candidate)) return candidate;
    start = end + 1;
  }
  return {};
}

ProcessResult RunProcess(const std::vector<std::string>& argv, const std::string& cwd) {
  ProcessResult r;
  if (argv.empty()) {
    r.output = "no program given";
    return r;
  }
  int pipefd[2];
  if (::pipe2(pipefd, O_CLOEXEC) != 0) {
    r.output = std::string("pipe: ") + std::strerror(errno);
    return r;
  }
  // The child: stdin from /dev/null, stdout and stderr into the pipe, in cwd.
  // The pipe's own descriptors are close-on-exec; dup2 clears that flag on 1 and 2.
  FileActions fa;
  fa.Open(STDIN_FILENO, "/dev/null", O_RDONLY);
  fa.Dup2(pipefd[1], STDOUT_FILENO);
  fa.Dup2(pipefd[1], STDERR_FILENO);
  if (!cwd.empty()) fa.Chdir(cwd.c_str());
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int err = fa.error() != 0 ? fa.error() : ::posix_spawnp(&pid, args[0], fa.get(), nullptr, args.data(), environ);
  ::close(pipefd[1]);
  if (err != 0) {
    ::close(pipefd[0]);
    struct stat st {};
    const bool bad_dir =
        !cwd.empty() && (::stat(cwd.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || ::access(cwd.c_str(), X_OK) != 0);
    r.output = bad_dir ? "cannot enter directory " + cwd : "cannot execute " + argv[0] + ": " + std::strerror(err);
    return r;
  }
  r.started = true;
  char buf[4096];
  for (;;) {
    const ssize_t k = ::read(pipefd[0], buf, sizeof buf);
    if (k > 0) {
      if (r.output.size() < (1u << 20)) r.output.append(buf, static_cast<std::size_t>(k));
      continue;
    }
    if (k < 0 && errno == EINTR) continue;
    break;
  }
  ::close(pipefd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status))
    r.exit_code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status))
    r.exit_code = 128 + WTERMSIG(status);
  return r;
}

}  // namespace bearing_cert::internal
