// Issue 27 items 1, 2 and 6 through the real executable: no shell (hostile --out and spec names), outputs that
// never replace a device or write through a symlink, one lock per output folder across commands, nothing
// deleted before the new result is whole, a full disk that is an error, --threads the system cannot give.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/run_cli.h"

// A named namespace around the whole file (helpers and test cases): the unity build compiles it with the other
// CLI tests, whose anonymous-namespace helpers have the same names.
namespace io_safety_test {
namespace fs = std::filesystem;
using vasotone_test::run_vasotone;
using vasotone_test::Stderr;

const std::string kSrc = VASOTONE_SOURCE_DIR;
const std::string kSevere = kSrc + "/pipelines/scenarios/heart-rate-severe.toml";
const std::string kFast = " --set coupling.table_transient_tolerance=1";  // the table's own transient model

fs::path fresh_dir(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("vasotone_io_safety_" + std::to_string(::getpid())) / name;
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

struct Outcome {
  int status = -1;
  std::string out;
};

// vasotone with an argument vector (no shell here either: the hostile names reach it as they are), in `cwd`.
// `pre` runs in the child before exec (limits); stdout and stderr collected through a pipe (a file would be
// under the child's file size limit too).
Outcome run_argv(const fs::path& cwd, const std::vector<std::string>& args, void (*pre)() = nullptr) {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    ::dup2(fds[1], 1);
    ::dup2(fds[1], 2);
    if (pre) pre();
    std::vector<char*> argv{const_cast<char*>(VASOTONE_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(VASOTONE_BINARY, argv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  Outcome o;
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) o.out.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  o.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

// A linear-model spec (no FE, seconds): 3 parameters, N = 64.
std::string linear_spec() {
  return "[sensitivity]\nmodel = \"linear\"\ncoefficients = [1.0, 1.0, 0.5]\nbase_samples = 64\nbootstrap = 20\n"
         "[[parameters]]\nkey = \"x1\"\ndistribution = \"uniform\"\nlow = 0.0\nhigh = 1.0\n"
         "[[parameters]]\nkey = \"x2\"\ndistribution = \"uniform\"\nlow = 0.0\nhigh = 2.0\n"
         "[[parameters]]\nkey = \"x3\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 3.0\n";
}

bool no_marks(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().rfind("MARK", 0) == 0) return false;
  return true;
}

const char* kHostile = "q'; touch MARK; '$(touch MARK2)`touch MARK3`\nnl\"";



TEST_CASE("cli io: no shell: hostile --out and spec names run no code and the plot lands", "[cli][io]") {
  const auto dir = fresh_dir("noshell");
  // A hostile --out
  std::ofstream(dir / "spec.toml") << linear_spec();
  const std::string out = std::string("o1") + kHostile;
  const Outcome a = run_argv(dir, {"sensitivity", "spec.toml", "--out", out, "--threads", "2"});
  INFO(a.out);
  REQUIRE(a.status == 0);
  CHECK(fs::exists(dir / out / "results.h5"));
  CHECK(fs::exists(dir / out / "indices.png"));  // the plot still lands
  CHECK(no_marks(dir));
  // A hostile spec name: the default --out (out/sensitivity/<stem>) carries it
  const std::string stem = std::string("s") + kHostile;
  std::ofstream(dir / (stem + ".toml")) << linear_spec();
  const Outcome b = run_argv(dir, {"sensitivity", stem + ".toml", "--threads", "2"});
  INFO(b.out);
  REQUIRE(b.status == 0);
  CHECK(fs::exists(dir / "out/sensitivity" / stem / "indices.png"));
  CHECK(no_marks(dir));
  // A --out that starts with '-' is not an option for python
  const Outcome c = run_argv(dir, {"sensitivity", "spec.toml", "--out=-dash", "--threads", "1"});
  INFO(c.out);
  CHECK(c.status == 0);
  CHECK(fs::exists(dir / "-dash" / "indices.png"));
}

TEST_CASE("cli io: devices are never replaced", "[cli][io]") {
  const auto dir = fresh_dir("devices");
  const Outcome g = run_argv(dir, {"global", "--waveform", "/dev/null"});
  CHECK(g.status == 1);
  CHECK(g.out.find("'/dev/null' is a device") != std::string::npos);
  const Outcome m = run_argv(dir, {"tables", "merge", "/dev/null", kSrc + "/tables/default.h5"});
  CHECK(m.status == 1);
  CHECK(m.out.find("'/dev/null' is a device") != std::string::npos);
  struct stat st {};
  REQUIRE(::stat("/dev/null", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));
  // A FIFO as --waveform: refused, not opened (it would block)
  REQUIRE(::mkfifo((dir / "fifo").c_str(), 0644) == 0);
  const Outcome f = run_argv(dir, {"global", "--waveform", "fifo"});
  CHECK(f.status == 1);
  CHECK(f.out.find("'fifo' is a FIFO") != std::string::npos);
}

TEST_CASE("cli io: sensitivity never writes through planted symlinks", "[cli][io]") {
  const auto dir = fresh_dir("sens_symlinks");
  std::ofstream(dir / "spec.toml") << linear_spec();
  std::ofstream(dir / "target.txt") << "keep me";
  fs::create_directories(dir / "out");
  for (const char* f : {"results.h5.partial", "results.json.partial", "checkpoint.txt.partial"})
    fs::create_symlink(dir / "target.txt", dir / "out" / f);
  const Outcome a = run_argv(dir, {"sensitivity", "spec.toml", "--out", "out", "--no-plot"});
  INFO(a.out);
  CHECK(a.status == 0);
  CHECK(slurp(dir / "target.txt") == "keep me");
  CHECK(fs::is_symlink(dir / "out/results.h5.partial"));
  // A symlink under a final name: refused, the target kept.
  fs::remove(dir / "out/results.json");
  fs::create_symlink(dir / "target.txt", dir / "out/results.json");
  const Outcome b = run_argv(dir, {"sensitivity", "spec.toml", "--out", "out", "--no-plot"});
  CHECK(b.status == 1);
  CHECK(b.out.find("results.json' is a symbolic link") != std::string::npos);
  CHECK(slurp(dir / "target.txt") == "keep me");
}

TEST_CASE("cli io: sensitivity on a full disk is exit 1 naming the file, not a crash", "[cli][io]") {
  const auto dir = fresh_dir("sens_full");
  std::ofstream(dir / "spec.toml") << linear_spec();
  const Outcome full = run_argv(dir, {"sensitivity", "spec.toml", "--out", "out", "--no-plot", "--threads", "2"}, [] {
    ::signal(SIGXFSZ, SIG_IGN);  // writes past the limit fail with EFBIG, as on a full disk
    struct rlimit fs_limit {};
    ::getrlimit(RLIMIT_FSIZE, &fs_limit);
    fs_limit.rlim_cur = 2048;  // the checkpoint's first records fit, then it is full
    ::setrlimit(RLIMIT_FSIZE, &fs_limit);
  });
  INFO(full.out);
  CHECK(full.status == 1);
  CHECK(full.out.find("checkpoint.txt' failed") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out/results.h5"));
  CHECK_FALSE(fs::exists(dir / "out/results.json"));
}

TEST_CASE("cli io: run and sensitivity into one folder: the second is refused naming the holder", "[cli][io]") {
  const auto dir = fresh_dir("shared_lock");
  std::ofstream(dir / "spec.toml") << linear_spec();
  const pid_t first = ::fork();
  REQUIRE(first >= 0);
  if (first == 0) {
    const int fd = ::open("/dev/null", O_WRONLY);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execl(VASOTONE_BINARY, VASOTONE_BINARY, "run", kSevere.c_str(), "--set", "scenario.duration_min=3000", "--out",
            (dir / "shared").c_str(), nullptr);
    ::_exit(127);
  }
  for (int i = 0; i < 100 && !fs::exists(dir / "shared/.vasotone.lock"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const Outcome s = run_argv(dir, {"sensitivity", "spec.toml", "--out", "shared", "--no-plot"});
  ::kill(first, SIGKILL);
  int status = 0;
  ::waitpid(first, &status, 0);
  INFO(s.out);
  CHECK(s.status == 2);
  CHECK(s.out.find("'shared' is in use by another vasotone (pid " + std::to_string(first) + ", vasotone run)") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(dir / "shared/results.h5"));  // the running run's folder is left alone
}

TEST_CASE("cli io: single-file outputs into a folder another command holds are refused", "[cli][io]") {
  const auto dir = fresh_dir("held_folder");
  fs::create_directories(dir / "held");
  std::ofstream(dir / "net.json") << R"({"simulation_parameters": {"number_of_cardiac_cycles": 1,
    "number_of_time_pts_per_cardiac_cycle": 11}, "vessels": [{"vessel_id": 0, "vessel_name": "v0",
    "zero_d_element_type": "BloodVessel", "zero_d_element_values": {"R_poiseuille": 100.0, "C": 1e-4},
    "boundary_conditions": {"inlet": "IN", "outlet": "OUT"}}], "boundary_conditions": [
    {"bc_name": "IN", "bc_type": "FLOW", "bc_values": {"Q": [5.0, 5.0], "t": [0.0, 1.0]}},
    {"bc_name": "OUT", "bc_type": "RESISTANCE", "bc_values": {"R": 10.0, "Pd": 0.0}}]})";
  // The folder as a `run` holds it (this process is "another vasotone" to the child).
  std::ofstream(dir / "held/.vasotone.lock") << "pid 7, vasotone run";
  const int lock = ::open((dir / "held/.vasotone.lock").c_str(), O_RDONLY);
  REQUIRE(lock >= 0);
  REQUIRE(::flock(lock, LOCK_EX | LOCK_NB) == 0);
  const Outcome n = run_argv(dir, {"network", "net.json", "--csv", "held/out.csv"});
  const Outcome g = run_argv(dir, {"global", "--waveform", "held/wave.csv"});
  ::close(lock);
  INFO(n.out << g.out);
  CHECK(n.status == 2);
  CHECK(n.out.find("--csv: the folder 'held' is in use by another vasotone (pid 7, vasotone run)") != std::string::npos);
  CHECK(g.status == 2);
  CHECK(g.out.find("the folder 'held' is in use by another vasotone") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "held/out.csv"));
  CHECK_FALSE(fs::exists(dir / "held/wave.csv"));
  // Released: the same commands write there.
  CHECK(run_argv(dir, {"network", "net.json", "--csv", "held/out.csv"}).status == 0);
  CHECK(fs::exists(dir / "held/out.csv"));
}

TEST_CASE("cli io: a link or FIFO at the checkpoint's names is refused before the run computes", "[cli][io]") {
  const auto dir = fresh_dir("checkpoint_names");
  fs::create_directories(dir / "a");
  std::ofstream(dir / "victim") << "keep me";
  fs::create_symlink(dir / "victim", dir / "a/results-incomplete.h5");
  const Outcome a = run_argv(dir, {"run", kSevere, "--out", "a"});
  INFO(a.out);
  CHECK(a.status == 1);
  CHECK(a.out.find("results-incomplete.h5' is a symbolic link") != std::string::npos);
  CHECK(slurp(dir / "victim") == "keep me");
  fs::create_directories(dir / "b");
  REQUIRE(::mkfifo((dir / "b/slow-incomplete.csv").c_str(), 0644) == 0);
  const Outcome b = run_argv(dir, {"run", kSevere, "--out", "b"});
  CHECK(b.status == 1);
  CHECK(b.out.find("slow-incomplete.csv' is a FIFO") != std::string::npos);
}

TEST_CASE("cli io: run refused for a bad --table keeps the earlier results", "[cli][io]") {
  const auto dir = fresh_dir("keep_results");
  REQUIRE(run_vasotone("run " + kSevere + " --out " + (dir / "out").string() + kFast, Stderr::Discard).status == 0);
  const std::string before = slurp(dir / "out/slow.csv");
  REQUIRE(!before.empty());
  std::ofstream(dir / "bad.h5") << "not a table";
  const auto r = run_vasotone("run " + kSevere + " --out " + (dir / "out").string() + " --table " +
                                  (dir / "bad.h5").string() + " --fallback error",
                              Stderr::IntoStdout);
  CHECK(r.status == 2);
  CHECK(r.out.find("bad.h5") != std::string::npos);
  CHECK(slurp(dir / "out/slow.csv") == before);
  CHECK(fs::exists(dir / "out/results.h5"));
}

TEST_CASE("cli io: --threads beyond what the system gives is refused or reduced, never an abort", "[cli][io]") {
  const auto dir = fresh_dir("threads");
  std::ofstream(dir / "spec.toml") << linear_spec();
  const Outcome big = run_argv(dir, {"sensitivity", "spec.toml", "--threads", "100000", "--no-plot"});
  CHECK(big.status == 2);
  CHECK(big.out.find("--threads: 100000 threads, more than the 1024") != std::string::npos);
  // 1000 threads in 1 GiB of address space (8 MiB stacks): some cannot be created; the analysis still runs.
  const Outcome limited = run_argv(dir, {"sensitivity", "spec.toml", "--threads", "1000", "--no-plot", "--json"}, [] {
    struct rlimit as {};
    ::getrlimit(RLIMIT_AS, &as);
    as.rlim_cur = 1ull << 30;
    ::setrlimit(RLIMIT_AS, &as);
  });
  INFO(limited.out);
  CHECK(limited.status == 0);
  CHECK(limited.out.find("threads could be created") != std::string::npos);
}

TEST_CASE("cli io: calibrate: a full disk is exit 1 with no empty outputs, symlinks are not written through",
          "[cli][io]") {
  const auto dir = fresh_dir("calibrate");
  std::ofstream(dir / "ok.csv") << "pressure_mmHg,area_cm2,lambda_a\n0,0.6,0.75\n100,1.5,0.75\n200,1.9,0.75\n";
  std::ofstream(dir / "ok.toml")
      << "data = \"ok.csv\"\nset = [\"geometry.mesh_circumferential=32\", \"geometry.mesh_radial_media=4\", "
         "\"geometry.mesh_radial_adventitia=2\", \"sweep.steps=4\"]\n"
         "[[parameter]]\nname = \"elastin\"\nkeys = [\"media.elastin_shear_modulus_kPa\", "
         "\"adventitia.elastin_shear_modulus_kPa\"]\nfactor = true\nlower = 0.5\nupper = 4\n";
  const Outcome full =
      run_argv(dir, {"calibrate", "ok.toml", "--evaluate", "--start", "elastin=2", "--out", "full"}, [] {
        ::signal(SIGXFSZ, SIG_IGN);  // writes past the limit fail with EFBIG, as on a full disk
        struct rlimit fs_limit {};
        ::getrlimit(RLIMIT_FSIZE, &fs_limit);
        fs_limit.rlim_cur = 512;
        ::setrlimit(RLIMIT_FSIZE, &fs_limit);
      });
  INFO(full.out);
  CHECK(full.status == 1);
  CHECK(full.out.find("calibration.json' failed after 512") != std::string::npos);
  for (const char* f : {"calibration.json", "fit.toml", "residuals.csv", "model_curves.csv", "plot_calibration.py"})
    CHECK_FALSE(fs::exists(dir / "full" / f));
  // Planted symlinks under the five names: refused, targets kept.
  std::ofstream(dir / "target.txt") << "keep me";
  fs::create_directories(dir / "links");
  fs::create_symlink(dir / "target.txt", dir / "links/calibration.json");
  const Outcome l = run_argv(dir, {"calibrate", "ok.toml", "--evaluate", "--start", "elastin=2", "--out", "links"});
  CHECK(l.status == 1);
  CHECK(l.out.find("calibration.json' is a symbolic link") != std::string::npos);
  CHECK(slurp(dir / "target.txt") == "keep me");
  // Hostile --out: no shell runs, the plot lands.
  const std::string out = std::string("c") + kHostile;
  const Outcome h = run_argv(dir, {"calibrate", "ok.toml", "--evaluate", "--start", "elastin=2", "--out", out});
  INFO(h.out);
  CHECK(h.status == 0);
  CHECK(fs::exists(dir / out / "calibration.png"));
  CHECK(no_marks(dir));
}

TEST_CASE("cli io: calibrate into a full tmpfs (ENOSPC): exit 1, none of the five files", "[cli][io]") {
  const auto dir = fresh_dir("calibrate_tmpfs");
  fs::create_directories(dir / "small");
  // 16 KiB = 4 pages: the lock file and the first three outputs fit, the fourth does not. Needs root and a
  // kernel that lets this process mount; skipped otherwise (the RLIMIT_FSIZE case above covers the code path).
  if (std::system(("mount -t tmpfs -o size=16k tmpfs '" + (dir / "small").string() + "' 2>/dev/null").c_str()) != 0) {
    WARN("cannot mount a tmpfs here: skipped");
    return;
  }
  std::ofstream(dir / "ok.csv") << "pressure_mmHg,area_cm2,lambda_a\n0,0.6,0.75\n100,1.5,0.75\n200,1.9,0.75\n";
  std::ofstream(dir / "ok.toml")
      << "data = \"ok.csv\"\nset = [\"geometry.mesh_circumferential=32\", \"geometry.mesh_radial_media=4\", "
         "\"geometry.mesh_radial_adventitia=2\", \"sweep.steps=4\"]\n"
         "[[parameter]]\nname = \"elastin\"\nkeys = [\"media.elastin_shear_modulus_kPa\", "
         "\"adventitia.elastin_shear_modulus_kPa\"]\nfactor = true\nlower = 0.5\nupper = 4\n";
  const Outcome full = run_argv(dir, {"calibrate", "ok.toml", "--evaluate", "--start", "elastin=2", "--out", "small"});
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir / "small")) left.push_back(e.path().filename().string());
  std::system(("umount '" + (dir / "small").string() + "'").c_str());
  INFO(full.out);
  CHECK(full.status == 1);
  CHECK(full.out.find("No space left on device") != std::string::npos);
  for (const auto& name : left) CHECK(name == ".vasotone.lock");  // no output, no temporary
}

}  // namespace io_safety_test
