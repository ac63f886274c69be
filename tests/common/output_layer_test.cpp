// The one output layer and the one bounded reader (common/atomic_file.h, common/input_file.h), the external
// program runner (common/process.h) and the worker threads (common/worker_threads.h): issue 27 items 1-3, 6.
// Each check can fail: a refused target must be left as it was, a failed write must leave no file.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/input_file.h"
#include "common/process.h"
#include "common/worker_threads.h"

using namespace vasotone;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("vasotone_output_layer_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string io_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Leftover temporaries of the layer in `dir`.
int partials(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    n += e.path().filename().string().find(".partial.") != std::string::npos;
  return n;
}

}  // namespace

TEST_CASE("output layer: a file is written whole and replaces a regular file", "[common][io]") {
  const auto dir = fresh_dir("whole");
  std::ofstream(dir / "out.txt") << "old";
  write_file_atomically((dir / "out.txt").string(), "test", "new content\n");
  CHECK(slurp(dir / "out.txt") == "new content\n");
  CHECK(partials(dir) == 0);
}

TEST_CASE("output layer: a FIFO, symlink, directory or device at the final name is refused and kept", "[common][io]") {
  const auto dir = fresh_dir("targets");
  REQUIRE(::mkfifo((dir / "fifo").c_str(), 0644) == 0);
  std::ofstream(dir / "target.txt") << "keep me";
  fs::create_symlink(dir / "target.txt", dir / "link");
  fs::create_directories(dir / "sub");
  for (const char* name : {"fifo", "link", "sub"}) {
    const std::string path = (dir / name).string();
    const std::string e = io_error_of([&] { write_file_atomically(path, "--out", "x"); });
    INFO(name << ": " << e);
    CHECK(e.find(path) != std::string::npos);
    CHECK(e.find("not a regular file") != std::string::npos);
  }
  CHECK(fs::is_fifo(dir / "fifo"));
  CHECK(fs::is_symlink(dir / "link"));
  CHECK(slurp(dir / "target.txt") == "keep me");
  CHECK(partials(dir) == 0);
  // A device: refused before anything is created beside it (as root, /dev/null used to be replaced).
  const std::string e = io_error_of([] { AtomicFile f("/dev/null", "--waveform"); });
  CHECK(e.find("is a device") != std::string::npos);
  struct stat st {};
  REQUIRE(::stat("/dev/null", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));
  CHECK(io_error_of([] { require_writable_file("/dev/null", "tables merge: OUT"); }).find("/dev/null") !=
        std::string::npos);
}

TEST_CASE("output layer: a write that fails (file size limit: EFBIG) is an IoError and leaves no file",
          "[common][io]") {
  const auto dir = fresh_dir("efbig");
  std::ofstream(dir / "out.csv") << "the earlier result";
  struct rlimit old {};
  REQUIRE(::getrlimit(RLIMIT_FSIZE, &old) == 0);
  const auto old_handler = ::signal(SIGXFSZ, SIG_IGN);  // writes past the limit then fail with EFBIG
  struct rlimit small = old;
  small.rlim_cur = 4096;
  REQUIRE(::setrlimit(RLIMIT_FSIZE, &small) == 0);
  const std::string e =
      io_error_of([&] { write_file_atomically((dir / "out.csv").string(), "--out", std::string(100000, 'x')); });
  ::setrlimit(RLIMIT_FSIZE, &old);
  ::signal(SIGXFSZ, old_handler);
  CHECK(e.find("out.csv' failed after 4096 of 100000 bytes") != std::string::npos);
  CHECK(slurp(dir / "out.csv") == "the earlier result");  // nothing replaced before the new content is whole
  CHECK(partials(dir) == 0);
}

TEST_CASE("output layer: one lock per folder, naming the holder", "[common][io]") {
  const auto dir = fresh_dir("lock");
  {
    const OutputDirectory first(dir.string(), "run");
    const std::string e = input_error_of([&] { OutputDirectory second(dir.string(), "sensitivity"); });
    CHECK(e.find("'" + dir.string() + "' is in use by another vasotone (pid " + std::to_string(::getpid()) +
                 ", vasotone run)") != std::string::npos);
  }
  const OutputDirectory again(dir.string(), "calibrate");  // released with its holder
  CHECK(slurp(dir / ".vasotone.lock").find("vasotone calibrate") != std::string::npos);
}

TEST_CASE("output layer: a single file into a folder another command holds is refused", "[common][io]") {
  const auto dir = fresh_dir("held");
  std::ofstream(dir / "out.csv") << "the holder's result";
  // Another process's OutputDirectory, as far as this one can tell: an exclusive flock on the folder's lock file
  // through a descriptor this process did not register.
  std::ofstream(dir / ".vasotone.lock") << "pid 1, vasotone run";
  const int other = ::open((dir / ".vasotone.lock").c_str(), O_RDONLY);
  REQUIRE(other >= 0);
  REQUIRE(::flock(other, LOCK_EX | LOCK_NB) == 0);
  const std::string e = input_error_of([&] { write_file_atomically((dir / "out.csv").string(), "--csv", "x\n"); });
  CHECK(e == "--csv: the folder '" + dir.string() + "' is in use by another vasotone (pid 1, vasotone run): wait for "
                 "it or write elsewhere");
  CHECK(slurp(dir / "out.csv") == "the holder's result");
  CHECK(partials(dir) == 0);
  ::close(other);  // released: single files go in again, and leave the lock file as it was
  write_file_atomically((dir / "out.csv").string(), "--csv", "x\n");
  CHECK(slurp(dir / "out.csv") == "x\n");
  // Single files share the folder: two writers at once are both let in; a folder command is not.
  {
    AtomicFile a((dir / "a.csv").string(), "--csv"), b((dir / "b.csv").string(), "--csv");
    const std::string held = input_error_of([&] { OutputDirectory d(dir.string(), "run"); });
    CHECK(held.find("is in use by another vasotone") != std::string::npos);
    a.commit();
    b.commit();
  }
  // Its own folder: a command's files go into the folder it holds, however the folder was spelled.
  const OutputDirectory own(dir.string() + "//", "run");
  write_file_atomically((dir / "own.csv").string(), "--out", "y\n");
  CHECK(slurp(dir / "own.csv") == "y\n");
}

TEST_CASE("output layer: appends never go through a symlink", "[common][io]") {
  const auto dir = fresh_dir("append");
  std::ofstream(dir / "target.txt") << "keep me";
  fs::create_symlink(dir / "target.txt", dir / "checkpoint.txt");
  CHECK(io_error_of([&] { AppendFile f((dir / "checkpoint.txt").string(), "--out: checkpoint"); }) != "");
  CHECK(slurp(dir / "target.txt") == "keep me");
  write_file_atomically((dir / "own.txt").string(), "t", "a\n");
  AppendFile f((dir / "own.txt").string(), "t");
  f.append("b\n");
  f.close();
  CHECK(slurp(dir / "own.txt") == "a\nb\n");
}

TEST_CASE("bounded reader: FIFO and devices refused at once, sizes capped, /proc read", "[common][io]") {
  const auto dir = fresh_dir("reader");
  REQUIRE(::mkfifo((dir / "fifo").c_str(), 0644) == 0);
  const auto t0 = std::chrono::steady_clock::now();
  CHECK(input_error_of([&] {
          read_bounded_file((dir / "fifo").string(), "calibration data", kMaxCsvBytes);
        }).find("is not a regular file") != std::string::npos);
  CHECK(input_error_of([] {
          read_bounded_file("/dev/zero", "sensitivity spec", kMaxTomlBytes);
        }).find("'/dev/zero' is not a regular file") != std::string::npos);
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(2));  // nothing blocked
  std::ofstream(dir / "big.csv") << std::string((2u << 20) + 1, 'x');
  CHECK(input_error_of([&] {
          read_bounded_file((dir / "big.csv").string(), "data", 2u << 20);
        }).find("more than the 2 MiB") != std::string::npos);
  CHECK(read_bounded_file((dir / "big.csv").string(), "data", 3u << 20).size() == (2u << 20) + 1);
  CHECK(read_bounded_file("/proc/self/status", "status", 1u << 20).find("Name:") == 0);  // st_size 0
  CHECK(input_error_of([&] { read_bounded_file((dir / "none").string(), "spec", 1u << 20); }).find("does not exist") !=
        std::string::npos);
}

TEST_CASE("bounded reader: the TOML nesting guard on every TOML input", "[common][io]") {
  const auto dir = fresh_dir("toml");
  std::string deep = "[";
  for (int i = 0; i < 50000; ++i) deep += "a.";
  std::ofstream(dir / "deep.toml") << deep << "b]\n";
  CHECK(input_error_of([&] {
          read_toml_file((dir / "deep.toml").string(), "sensitivity spec");
        }).find("deep.toml:1: nested deeper than 32") != std::string::npos);
  std::ofstream(dir / "flat.toml") << "[a.b]\nc = 1\n";
  CHECK(read_toml_file((dir / "flat.toml").string(), "spec") == "[a.b]\nc = 1\n");
}

TEST_CASE("bounded reader: an excerpt of content is short and printable", "[common][io]") {
  CHECK(sanitised_excerpt("root:$6$x\x1b[31m\n", 40) == "root:$6$x?[31m?");
  CHECK(sanitised_excerpt(std::string(100, 'a'), 10) == "aaaaaaaaaa...");
}

TEST_CASE("external programs: an argument vector, no shell, exit status checked", "[common][io]") {
  const auto dir = fresh_dir("spawn");
  const std::string hostile = "x'; touch MARK; '$(touch MARK2)`touch MARK3`\n\"y";
  const ProgramResult r = run_program({"/usr/bin/touch", (dir / hostile).string()});
  CHECK(r.ok);
  CHECK(fs::exists(dir / hostile));  // the name, character for character
  for (const char* mark : {"MARK", "MARK2", "MARK3"}) CHECK_FALSE(fs::exists(dir / mark));
  CHECK_FALSE(fs::exists(fs::current_path() / "MARK"));
  const ProgramResult f = run_program({"/bin/false"});
  CHECK_FALSE(f.ok);
  CHECK(f.failure == "exit status 1");
  const ProgramResult missing = run_program({(dir / "no-such-program").string()});
  CHECK_FALSE(missing.ok);
  CHECK(missing.failure.find("cannot start") != std::string::npos);
  CHECK(absolute_path("-x/plot.py").front() == '/');  // never read as an option
}

TEST_CASE("worker threads: too many refused, threads the system cannot create run their share here", "[common][io]") {
  CHECK(input_error_of([] { check_thread_count(kMaxThreads + 1, "--threads"); }).find("more than the 1024") !=
        std::string::npos);
  check_thread_count(kMaxThreads, "--threads");
#ifndef __SANITIZE_ADDRESS__  // ASan's shadow memory does not live under an address-space limit
  // In a child whose address space cannot hold 64 more thread stacks (8 MiB each): every share still runs.
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    long pages = 0;
    std::ifstream("/proc/self/statm") >> pages;
    struct rlimit as {};
    ::getrlimit(RLIMIT_AS, &as);
    as.rlim_cur = static_cast<rlim_t>(pages) * static_cast<rlim_t>(::sysconf(_SC_PAGESIZE)) + (48ull << 20);
    ::setrlimit(RLIMIT_AS, &as);
    std::atomic<int> shares{0};
    std::string note;
    const int ran = run_on_threads(
        64, [&](int) { ++shares; }, [&](const std::string& n) { note = n; });
    ::_exit(shares == 64 && ran < 64 && note.find("threads could be created") != std::string::npos ? 0 : 1);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  REQUIRE(WIFEXITED(status));  // no abort
  CHECK(WEXITSTATUS(status) == 0);
#endif
  std::atomic<int> shares{0};
  CHECK(run_on_threads(4, [&](int t) { shares += t; }, {}) == 4);
  CHECK(shares == 0 + 1 + 2 + 3);
  // A share that throws on a worker thread: carried to the caller (the first in share order) after every share
  // ran, instead of std::terminate.
  std::atomic<int> finished{0};
  CHECK_THROWS_WITH(run_on_threads(
                        4,
                        [&](int t) {
                          if (t == 2) throw SolverError("share 2 failed");
                          if (t == 3) throw InputError("share 3 failed");
                          ++finished;
                        },
                        {}),
                    "share 2 failed");
  CHECK(finished == 2);
}
