// common/process.h
#include "common/process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

// POSIX leaves declaring environ to the program (no header has to); glibc's headers also declare it under
// _GNU_SOURCE, which g++ defines: hence clang-tidy's "redundant".
extern char** environ;  // NOLINT(readability-redundant-declaration)

namespace vasotone {

namespace {

// posix_spawn's file actions: stdin from /dev/null, stdout onto stderr. Owns the object.
class ChildStreams {
 public:
  ChildStreams() {
    ok_ = ::posix_spawn_file_actions_init(&actions_) == 0;
    ok_ = ok_ && ::posix_spawn_file_actions_addopen(&actions_, 0, "/dev/null", O_RDONLY, 0) == 0;
    ok_ = ok_ && ::posix_spawn_file_actions_adddup2(&actions_, 2, 1) == 0;
  }
  ~ChildStreams() { ::posix_spawn_file_actions_destroy(&actions_); }
  ChildStreams(const ChildStreams&) = delete;
  ChildStreams& operator=(const ChildStreams&) = delete;
  bool ok() const { return ok_; }
  const posix_spawn_file_actions_t* get() const { return &actions_; }

 private:
  posix_spawn_file_actions_t actions_{};
  bool ok_ = false;
};

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return "killed by signal " + std::to_string(WTERMSIG(status)) + " (" + ::strsignal(WTERMSIG(status)) + ")";
  return "status " + std::to_string(status);
}

}  // namespace

ProgramResult run_program(const std::vector<std::string>& argv) {
  ProgramResult r;
  if (argv.empty() || argv[0].empty()) {
    r.failure = "cannot start: no program given";
    return r;
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  ChildStreams streams;
  if (!streams.ok()) {
    r.failure = "cannot start '" + argv[0] + "': posix_spawn file actions failed";
    return r;
  }
  pid_t pid = -1;
  const bool search = argv[0].find('/') == std::string::npos;
  const int e = search ? ::posix_spawnp(&pid, args[0], streams.get(), nullptr, args.data(), environ)
                       : ::posix_spawn(&pid, args[0], streams.get(), nullptr, args.data(), environ);
  if (e != 0) {
    r.failure = "cannot start '" + argv[0] + "': " + std::strerror(e);
    return r;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      r.failure = "cannot wait for '" + argv[0] + "': " + std::strerror(errno);
      return r;
    }
  }
  r.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!r.ok) r.failure = describe_status(status);
  return r;
}

std::string absolute_path(const std::string& path) {
  std::error_code ec;
  const auto a = std::filesystem::absolute(path, ec);
  return ec ? path : a.lexically_normal().string();
}

}  // namespace vasotone
