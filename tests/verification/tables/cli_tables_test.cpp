// `vasotone tables build|info|query|merge` end to end on a tiny grid (coarse mesh, short sweep): the
// issue 5 CI checks. Serial and `mpirun -np 2` builds give identical datasets; a build killed (SIGKILL)
// mid-way and started again ends with the same table as an uninterrupted one, and leaves no file under
// the final name meanwhile; shards merged equal one build; info and query report what the file holds,
// and refuse what they must (exit 2 with the reason).
#include <catch2/catch.hpp>

#include "tests/support/run_cli.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "../../offline/tables/table_test_support.h"
#include "common/table/table_io.h"
#include "common/config.h"
#include "offline/tables/builder.h"
#include "offline/tables/checkpoint.h"
#include "offline/tables/parallel.h"
#include "runtime/reduced/reduced_transient_data.h"
#include "support/json_values.h"

using namespace vasotone;
namespace fs = std::filesystem;

namespace {
const char* kGrid = R"(# tiny CI grid
no_ratio = [0.9, 1.0, 1.05, 1.5]
mean_pressure_mmHg = [110]
variants = ["healthy", "calcified"]
set = ["geometry.mesh_circumferential=32", "geometry.mesh_radial_media=4", "geometry.mesh_radial_adventitia=2",
       "sweep.steps=6", "chemistry.intima_sublayers=2"]
)";
const char* kTableSets =
    " --set geometry.mesh_circumferential=32 --set geometry.mesh_radial_media=4"
    " --set geometry.mesh_radial_adventitia=2 --set sweep.steps=6 --set chemistry.intima_sublayers=2";

using Run = vasotone_test::CliResult;
Run run(const std::string& args) { return vasotone_test::run_vasotone(args); }
std::string write_grid(const std::string& dir) {
  const std::string g = dir + "/grid.toml";
  std::ofstream(g) << kGrid;
  return g;
}
bool mpi_ready() {
  return offline::have_mpi() && std::system("command -v mpirun > /dev/null 2>&1") == 0;
}
}  // namespace

TEST_CASE("tables build: serial and mpirun -np 2 give identical datasets") {
  if (!mpi_ready()) {
    WARN("skipped: this vasotone has no MPI or mpirun is missing");
    return;
  }
  const std::string dir = testing::temp_dir("cli_mpi");
  const std::string grid = write_grid(dir);
  const Run s = run("tables build " + grid + " --out " + dir + "/serial.h5");
  REQUIRE(s.status == 0);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const std::string cmd = "mpirun -np 2 " + std::string(VASOTONE_BINARY) + " tables build " + grid + " --out " + dir +
                          "/mpi.h5 > " + dir + "/mpi.log 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::ifstream log(dir + "/mpi.log");
  std::stringstream ss;
  ss << log.rdbuf();
  CHECK(ss.str().find("MPI, 2 ranks") != std::string::npos);
  // Both ranks took points from the shared counter (a counter that is not shared would let every rank
  // compute every point, and the datasets would still agree).
  const std::string text = ss.str(), key = "(rank 0 computed ";
  const auto at = text.find(key);
  REQUIRE(at != std::string::npos);
  const int rank0 = std::stoi(text.substr(at + key.size()));
  CHECK(rank0 > 0);
  CHECK(rank0 < 8);  // the grid's 4 N x 1 p_mean x 2 variants
  const auto a = table::read_table(dir + "/serial.h5"), b = table::read_table(dir + "/mpi.h5");
  CHECK(a.complete());
  const std::string diff = testing::tables_differ(a, b);
  INFO(diff);
  CHECK(diff.empty());
  fs::remove_all(dir);
}

// `mpirun -np 2 vasotone run --build-tables`: the two ranks build the segment's missing table (points shared, the
// training on rank 0), rank 0 alone runs the study and writes its outputs; the serial run on that table agrees.
TEST_CASE("run --build-tables under mpirun -np 2: the ranks build the table, rank 0 runs the study") {
  if (!mpi_ready()) {
    WARN("skipped: this vasotone has no MPI or mpirun is missing");
    return;
  }
  const std::string dir = testing::temp_dir("cli_mpi_run");
  const std::string grid = dir + "/grid.toml";
  std::ofstream(grid) << kGrid << "[training]\nchemistry_pressures_mmHg = [110]\nmechanics_pressures_mmHg = [110]\n"
                      << "schedules = [0]\n";
  fs::create_directories(dir + "/store");
  const std::string basal = std::string(VASOTONE_SOURCE_DIR) + "/pipelines/scenarios/basal.toml";
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const std::string cmd = "mpirun -np 2 " + std::string(VASOTONE_BINARY) + " run " + basal + " --tables " + dir +
                          "/store --build-tables --build-grid " + grid + kTableSets + " --out " + dir + "/mpi > " +
                          dir + "/mpi.log 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::ifstream log(dir + "/mpi.log");
  std::stringstream ss;
  ss << log.rdbuf();
  const std::string text = ss.str();
  INFO(text);
  CHECK(text.find("MPI, 2 ranks") != std::string::npos);
  const auto count = [&](const std::string& needle) {
    int n = 0;
    for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
    return n;
  };
  CHECK(count("scenario 'basal': tau_b") == 1);  // one rank reported
  CHECK(count("tables train: healthy") == 1);    // one rank trained
  const Run serial = run("run " + basal + " --tables " + dir + "/store --fallback error" + kTableSets + " --out " + dir +
                         "/serial");
  REQUIRE(serial.status == 0);
  std::ifstream a(dir + "/mpi/slow.csv"), b(dir + "/serial/slow.csv");
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  CHECK(!sa.str().empty());
  CHECK(sa.str() == sb.str());
  fs::remove_all(dir);
}

TEST_CASE("tables build: killed mid-way and restarted, it ends with the uninterrupted table") {
  const std::string dir = testing::temp_dir("cli_kill");
  const std::string grid = write_grid(dir);
  REQUIRE(run("tables build " + grid + " --out " + dir + "/ref.h5").status == 0);

  const std::string out = dir + "/killed.h5";
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::freopen("/dev/null", "w", stderr);
    ::execl(VASOTONE_BINARY, VASOTONE_BINARY, "tables", "build", grid.c_str(), "--out", out.c_str(), (char*)nullptr);
    ::_exit(127);
  }
  // Kill it once it has checkpointed 3 of the 8 points (SIGKILL: no chance to clean up).
  const table::GridFile gf = table::parse_grid_toml(kGrid, "grid");
  const Parameters p = load_parameters("", gf.overrides);
  const table::TableMesh M = offline::table_mesh(p, gf.grid);
  offline::CheckpointLayout L;
  L.n_nodes = M.num_nodes();
  L.n_elements = M.num_elements();
  L.n_sweep = p.sweep.steps + 1;
  const std::string ck = out + ".ckpt.0";
  const auto t0 = std::chrono::steady_clock::now();
  while (offline::checkpoint_record_count(ck, L) < 3 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  CHECK(offline::checkpoint_record_count(ck, L) < 8);  // really mid-way
  ::kill(pid, SIGKILL);
  int st = 0;
  ::waitpid(pid, &st, 0);
  REQUIRE(WIFSIGNALED(st));
  CHECK(!testing::exists(out));  // nothing under the final name
  CHECK(testing::exists(ck));

  const Run resumed = run("tables build " + grid + " --out " + out);
  REQUIRE(resumed.status == 0);
  CHECK(resumed.err.find("from checkpoints") != std::string::npos);
  CHECK(!testing::exists(ck));
  const std::string diff = testing::tables_differ(table::read_table(dir + "/ref.h5"), table::read_table(out));
  INFO(diff);
  CHECK(diff.empty());
  fs::remove_all(dir);
}

// `tables train --threads 2` runs the independent training jobs side by side (offline/tables/reduced_training.cpp);
// every job builds its own models from the basal state and writes its own slot, so the trained model must be the
// one of `--threads 1` bit for bit (same_reduced: every /reduced dataset but the training's wall time), and the
// steady points are untouched.
TEST_CASE("tables train: two threads give the one-thread model bit for bit") {
  const std::string dir = testing::temp_dir("cli_train_threads");
  const std::string grid = dir + "/grid.toml";
  std::ofstream(grid) << kGrid << "[training]\nchemistry_pressures_mmHg = [110]\nmechanics_pressures_mmHg = [110]\n"
                      << "schedules = [0, 1]\n";
  REQUIRE(run("tables build " + grid + " --out " + dir + "/one.h5").status == 0);
  fs::copy_file(dir + "/one.h5", dir + "/two.h5");
  for (const char* n : {"1", "2"}) {
    const Run t = run("tables train " + grid + " --table " + dir + (n[0] == '1' ? "/one.h5" : "/two.h5") +
                      " --threads " + n);
    INFO(t.err);
    REQUIRE(t.status == 0);
  }
  const auto a = read_reduced(dir + "/one.h5"), b = read_reduced(dir + "/two.h5");
  REQUIRE(a.size() == 2);  // healthy and calcified, both regulated
  CHECK(a[0].training_steps > 0);
  CHECK(same_reduced(a, b));
  const std::string diff = testing::tables_differ(table::read_table(dir + "/one.h5"), table::read_table(dir + "/two.h5"));
  INFO(diff);
  CHECK(diff.empty());
  fs::remove_all(dir);
}

TEST_CASE("tables build --shard K/N, merge, info and query: reports and refusals") {
  const std::string dir = testing::temp_dir("cli_shard");
  const std::string grid = write_grid(dir);
  for (int k = 0; k < 2; ++k)
    REQUIRE(run("tables build " + grid + " --out " + dir + "/s" + std::to_string(k) + ".h5 --shard " +
                std::to_string(k) + "/2")
                .status == 0);
  const Run partial = run("tables info " + dir + "/s1.h5 --json");
  REQUIRE(partial.status == 0);
  CHECK(vasotone_test::has_value(partial.out, "complete", "false"));
  CHECK(vasotone_test::has_value(partial.out, "shard", "\"1/2\""));
  // An incomplete table is refused by query (exit 2, naming the shard).
  const Run q0 = run("tables query " + dir + "/s1.h5 --no-ratio 1 --fallback error" + std::string(kTableSets));
  CHECK(q0.status == 2);
  CHECK(q0.err.find("incomplete") != std::string::npos);

  REQUIRE(run("tables merge " + dir + "/all.h5 " + dir + "/s0.h5 " + dir + "/s1.h5").status == 0);
  REQUIRE(run("tables build " + grid + " --out " + dir + "/one.h5").status == 0);
  CHECK(testing::tables_differ(table::read_table(dir + "/all.h5"), table::read_table(dir + "/one.h5")).empty());

  const Run info = run("tables info " + dir + "/all.h5 --json" + std::string(kTableSets));
  REQUIRE(info.status == 0);
  CHECK(vasotone_test::has_value(info.out, "complete", "true"));
  CHECK(vasotone_test::has_value(info.out, "parameters_match", "true"));
  CHECK(vasotone_test::has_value(info.out, "points_total", "8"));

  // Query at a node: the stored fit of that point (source table).
  const auto t = table::read_table(dir + "/all.h5", false);
  const int i = t.grid.index(0, 0, 1);  // healthy, 110 mmHg, N = 1
  const Run q = run("tables query " + dir + "/all.h5 --no-ratio 1 --mean-pressure-mmHg 110 --json" + std::string(kTableSets));
  REQUIRE(q.status == 0);
  CHECK(vasotone_test::has_value(q.out, "source", "\"table\""));
  char a_text[64];
  std::snprintf(a_text, sizeof a_text, "\"a_cm2\": %.12g", t.points[i].fit.a / units::cm2);
  CHECK(q.out.find(std::string(a_text).substr(0, 18)) != std::string::npos);
  // With the default (fine-mesh) parameters the hash differs: refused with --fallback=error.
  const Run qh = run("tables query " + dir + "/all.h5 --no-ratio 1 --fallback error");
  CHECK(qh.status == 2);
  CHECK(qh.err.find("other parameters") != std::string::npos);
  // Truncated file: exit 2 naming it.
  {
    std::ifstream in(dir + "/all.h5", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(dir + "/cut.h5", std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 3));
  }
  const Run qt = run("tables query " + dir + "/cut.h5 --no-ratio 1 --fallback error" + std::string(kTableSets));
  CHECK(qt.status == 2);
  CHECK(qt.err.find("cut.h5") != std::string::npos);
  const Run it = run("tables info " + dir + "/cut.h5");
  CHECK(it.status == 2);
  // Merging a shard with a table of another grid: refused.
  std::ofstream(dir + "/grid2.toml") << std::string(kGrid).replace(std::string(kGrid).find("1.5]"), 4, "2.0]");
  REQUIRE(run("tables build " + dir + "/grid2.toml --out " + dir + "/other.h5 --shard 0/2").status == 0);
  const Run bad = run("tables merge " + dir + "/bad.h5 " + dir + "/s0.h5 " + dir + "/other.h5");
  CHECK(bad.status == 2);
  CHECK(bad.err.find("different grids") != std::string::npos);
  CHECK(!testing::exists(dir + "/bad.h5"));
  fs::remove_all(dir);
}
