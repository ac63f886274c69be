// `vasotone run` under faults, through the real executable (issue 16, "Outputs survive faults"): planted
// symlinks at temporary names, a second run into the same --out, a full disk (RLIMIT_FSIZE with SIGXFSZ
// ignored: writes fail with EFBIG), a stale results.h5, SIGINT, --fallback error mid-run, an unusable --out,
// bad names and slow-step counts. Each: the exit code, a message naming the path or key, and no file under a
// final name that looks like a finished run.
#include <catch2/catch.hpp>

#include "common/h5.h"
#include "tests/support/run_cli.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace {
namespace fs = std::filesystem;
using vasotone_test::run_vasotone;
using vasotone_test::Stderr;

const std::string kSevere = std::string(VASOTONE_SOURCE_DIR) + "/pipelines/scenarios/heart-rate-severe.toml";
const std::string kFast = " --set coupling.table_transient_tolerance=1";  // the table's own transient model

fs::path fresh_dir(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("vasotone_run_faults_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
void quiet_child() {  // in a forked child: its output to /dev/null
  const int fd = ::open("/dev/null", O_WRONLY);
  ::dup2(fd, 1);
  ::dup2(fd, 2);
}
bool no_final_outputs(const fs::path& out) {
  for (const char* f : {"results.h5", "slow.csv"})
    if (fs::exists(out / f)) return false;
  return true;
}
}  // namespace

TEST_CASE("cli run: planted symlinks at the temporary names are never written through", "[cli][run][faults]") {
  const auto out = fresh_dir("symlink");
  fs::create_directories(out);
  const auto target = out.parent_path() / "symlink-target.txt";
  std::ofstream(target) << "keep me";
  for (const char* f : {"results.h5.partial", "slow.csv.partial"}) fs::create_symlink(target, out / f);
  const auto r = run_vasotone("run " + kSevere + " --out " + out.string() + kFast, Stderr::IntoStdout);
  REQUIRE(r.status == 0);
  CHECK(slurp(target) == "keep me");
  CHECK(fs::exists(out / "results.h5"));
  CHECK(fs::is_symlink(out / "results.h5.partial"));
}

TEST_CASE("cli run: a second run into the same --out is refused while the first runs", "[cli][run][faults]") {
  const auto out = fresh_dir("lock");
  const pid_t first = ::fork();
  REQUIRE(first >= 0);
  if (first == 0) {  // the first run: 3000 slow steps on the table path (tens of seconds; the 60-min study
    quiet_child();   // itself ends in well under a second since issue 14)
    ::execl(VASOTONE_BINARY, VASOTONE_BINARY, "run", kSevere.c_str(), "--set", "scenario.duration_min=3000", "--out",
            out.c_str(), nullptr);
    ::_exit(127);
  }
  for (int i = 0; i < 100 && !fs::exists(out / ".vasotone.lock"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto second = run_vasotone("run " + kSevere + " --out " + out.string() + kFast, Stderr::IntoStdout);
  ::kill(first, SIGKILL);
  int status = 0;
  ::waitpid(first, &status, 0);
  CHECK(second.status == 2);
  CHECK(second.out.find("is in use by another vasotone (pid ") != std::string::npos);
}

TEST_CASE("cli run: a full disk gives exit 1 naming the file, and no file under a final name", "[cli][run][faults]") {
  const auto out = fresh_dir("full");
  const std::string cmd = "trap '' XFSZ; ulimit -f 200; exec " + std::string(VASOTONE_BINARY) + " run " + kSevere +
                          " --out " + out.string() + kFast;
  const int s = std::system(("bash -c \"" + cmd + "\" > " + out.string() + ".log 2>&1").c_str());
  REQUIRE(WIFEXITED(s));
  CHECK(WEXITSTATUS(s) == 1);
  CHECK(slurp(out.string() + ".log").find("results.h5' failed") != std::string::npos);
  CHECK(no_final_outputs(out));
  for (const auto& e : fs::directory_iterator(out)) CHECK(e.path().filename() == ".vasotone.lock");
}

TEST_CASE("cli run: a failing run replaces the previous run's results by its incomplete ones", "[cli][run][faults]") {
  const auto out = fresh_dir("stale");
  REQUIRE(run_vasotone("run " + kSevere + " --out " + out.string() + kFast, Stderr::Discard).status == 0);
  REQUIRE(fs::exists(out / "results.h5"));
  // --fallback error trips mid-run (p_mean leaves the table's axis at step 7): exit 2, the incomplete file
  const auto r = run_vasotone("run " + kSevere + " --out " + out.string() + kFast +
                                  " --fallback error --set heart.stroke_volume_mL=200",
                              Stderr::IntoStdout);
  CHECK(r.status == 2);
  CHECK(r.out.find("outside the table's mean_pressure axis") != std::string::npos);
  CHECK(no_final_outputs(out));
  CHECK(fs::exists(out / "results-incomplete.h5"));
  CHECK(fs::exists(out / "slow-incomplete.csv"));
}

TEST_CASE("cli run: SIGINT stops after the current slow step and leaves results-incomplete.h5", "[cli][run][faults]") {
  const auto out = fresh_dir("sigint");
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    quiet_child();
    // 3000 slow steps: the table path of the 60-min study now ends in well under the 2.5 s below (issue 14).
    ::execl(VASOTONE_BINARY, VASOTONE_BINARY, "run", kSevere.c_str(), "--set", "scenario.duration_min=3000", "--out",
            out.c_str(), nullptr);
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  ::kill(child, SIGINT);
  int status = 0;
  ::waitpid(child, &status, 0);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  CHECK(no_final_outputs(out));
  CHECK(fs::exists(out / "results-incomplete.h5"));
  CHECK(slurp(out / "slow-incomplete.csv").find("# INCOMPLETE RUN: interrupted after slow step") == 0);
}

TEST_CASE("cli run: SIGKILL leaves the appended checkpoint, readable and as long as its CSV", "[cli][run][faults]") {
  const auto out = fresh_dir("sigkill");
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    quiet_child();
    ::execl(VASOTONE_BINARY, VASOTONE_BINARY, "run", kSevere.c_str(), "--set", "scenario.duration_min=10000", "--out",
            out.c_str(), nullptr);
    ::_exit(127);
  }
  // The first checkpoint after 5 s of computing, then one every 5 s: killed between two of them.
  for (int i = 0; i < 400 && !fs::exists(out / "slow-incomplete.csv"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(7500));
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  REQUIRE(WIFSIGNALED(status));
  CHECK(no_final_outputs(out));
  const std::string csv = slurp(out / "slow-incomplete.csv");
  CHECK(csv.find("# INCOMPLETE RUN: run still going or killed after its last row") == 0);
  const auto rows = static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) - 2;  // comment, header
  const vasotone::h5::File f = vasotone::h5::File::open((out / "results-incomplete.h5").string(), vasotone::h5::File::Mode::read, {});
  CHECK(f.attribute_double("complete") == 0.0);
  const std::size_t steps = f.open("/slow/t_min").read<double>().size();
  INFO("CSV rows " << rows << ", HDF5 steps " << steps);
  CHECK(steps >= 2);  // at least two checkpoints: the first and an append
  CHECK(rows == steps);
  CHECK(f.exists("/fast/step_" + std::string(4 - std::to_string(steps - 1).size(), '0') + std::to_string(steps - 1)));
}

TEST_CASE("cli run: an unusable --out is found before computing", "[cli][run][faults]") {
  const auto base = fresh_dir("unusable");
  fs::create_directories(base);
  std::ofstream(base / "a-file") << "x";
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_vasotone("run " + kSevere + " --out " + (base / "a-file").string(), Stderr::IntoStdout);
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(3));  // the run itself takes longer
  CHECK(r.status == 1);
  CHECK(r.out.find("a-file") != std::string::npos);
  // A directory where results.h5 should be.
  fs::create_directories(base / "dir-out" / "results.h5");
  const auto d = run_vasotone("run " + kSevere + " --out " + (base / "dir-out").string() + kFast, Stderr::IntoStdout);
  CHECK(d.status == 1);
  CHECK(d.out.find("results.h5") != std::string::npos);
  CHECK(!fs::exists(base / "dir-out" / "slow.csv"));
}

TEST_CASE("cli run: names that would become paths or clash with datasets are refused", "[cli][run][faults]") {
  const auto out = fresh_dir("names");
  auto refused = [&](const std::string& set, const std::string& needle) {
    const auto r = run_vasotone("run " + kSevere + " --out " + out.string() + " " + set, Stderr::IntoStdout);
    INFO(set << ": " << r.out);
    CHECK(r.status == 2);
    CHECK(r.out.find(needle) != std::string::npos);
    CHECK(!fs::exists(out / "results.h5"));
  };
  refused("--set scenario.name=../../x", "scenario.name");
  refused("--set 'scenario.name=\"a/b\"'", "scenario.name");
  for (const char* bad : {"t_min", "a,b", "x/y", "evaluations"})
    refused(std::string("--set 'network.segments.") + bad + ".active=false'", "network.segments.NAME");
  refused("--set coupling.slow_time_step_min=1e-9", "slow steps, more than");
  refused("--set scenario.duration_min=3e9", "slow steps, more than");
  refused("--set coupling.slow_time_step_min=1e308", "out of range once converted to SI");
  refused("--set coupling.slow_time_step_min=7", "not a whole number");
  refused("--set 'scenario.tawss_ratio_times_min=[0]' --set 'scenario.tawss_ratio=[1.1]'", "needs mode = \"local\"");
}
