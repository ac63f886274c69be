// `vasotone network` end to end (the executable): a peer case's CSV against the stored result under the peer's
// rule, the --json summary, --periodic, and a bad file's exit code and message.
#include <sys/wait.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "runtime/network/output.h"
#include "support/peer_cases.h"

namespace {

// The test's files go to a folder of their own under the system's temporary folder (never the working folder).
std::string network_command_scratch(const std::string& name) {
  static const std::string dir = [] {
    const auto d = std::filesystem::temp_directory_path() / "vasotone_network_command_test";
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir + "/" + name;
}

// `tag` keeps the logs of test cases that ctest runs side by side apart.
int run(const std::string& args, std::string& out, const std::string& tag) {
  const std::string log = network_command_scratch("network_command_test_" + tag + ".out");
  const int status = std::system((std::string(VASOTONE_BINARY) + " " + args + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  out = s.str();
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace

TEST_CASE("vasotone network: the CSV of a peer case meets the peer's rule, --json has the summary", "[network][cli]") {
  const std::string name = "pulsatileFlow_R_coronary_varres";
  std::string out;
  REQUIRE(run("network " + vasotone_test::peer_case(name) + " --method generalized-alpha --csv " +
                  network_command_scratch("network_command_test.csv") + " --json",
              out, "csv") == 0);
  const nlohmann::json j = nlohmann::json::parse(out);
  CHECK(j["layout"] == "vessel");
  CHECK(j["summary"]["cycles"] == 30);
  CHECK(j["summary"]["steps"] == 31 + 30 * 200);
  const auto rows = read_csv(network_command_scratch("network_command_test.csv"));
  std::ifstream in(vasotone_test::peer_result(name));
  const nlohmann::json ref = nlohmann::json::parse(in);
  REQUIRE(rows.size() == ref["name"].size() + 1);
  CHECK(rows[0] == std::vector<std::string>{"name", "time", "flow_in", "flow_out", "pressure_in", "pressure_out"});
  CHECK(j["results"]["pressure_in"].size() == ref["name"].size());
  double worst = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::string key = std::to_string(r - 1);
    CHECK(rows[r][0] == ref["name"][key].get<std::string>());
    for (std::size_t c = 2; c < rows[0].size(); ++c) {
      const double b = ref[rows[0][c]][key].get<double>(), a = std::stod(rows[r][c]);
      worst = std::max(worst, std::abs(a - b) / (1 + std::abs(b)));
    }
  }
  CHECK(worst <= 1e-7);
}

TEST_CASE("vasotone network --periodic: the last beat of the periodic state, the beats reported", "[network][cli]") {
  std::string out;
  REQUIRE(run("network " + vasotone_test::peer_case("pulsatileFlow_bifurcationR_RCR_cycle_error") + " --periodic --json", out,
              "periodic") == 0);
  const nlohmann::json j = nlohmann::json::parse(out);
  CHECK(j["summary"]["periodic"] == true);
  CHECK(j["summary"]["cycles"].get<int>() <= 40);
  CHECK(j["summary"]["cycle_change"].get<double>() <= 1e-6);  // the default --periodic-tolerance
  CHECK(j["summary"]["method"] == "radau-iia");
  CHECK(j["results"]["name"].size() == 3 * 5);  // three vessels, pts = 5
}

TEST_CASE("vasotone network: a bad file exits 2 naming the block and the key, and writes no CSV", "[network][cli]") {
  const std::string bad = network_command_scratch("network_command_test_bad.json");
  std::ifstream in(vasotone_test::peer_case("steadyFlow_R_RCR"));
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const auto at = text.find("\"Rd\": 1000.0");
  REQUIRE(at != std::string::npos);
  text.replace(at, 12, "\"Rd\": -1000.0");
  std::ofstream(bad) << text;
  std::remove(network_command_scratch("network_command_test_bad.csv").c_str());
  std::string out;
  CHECK(run("network " + bad + " --csv " + network_command_scratch("network_command_test_bad.csv"), out, "bad") == 2);
  CHECK(out.find("block 'OUT' (RCR): key 'Rd' must be >= 0") != std::string::npos);
  CHECK(!std::ifstream(network_command_scratch("network_command_test_bad.csv")).good());
}

TEST_CASE("network CSV: names with a comma, a quote or a line break are quoted (RFC 4180)", "[network][csv]") {
  vasotone::network::OutputTable t;
  t.columns = {"y"};
  t.names = {"plain:name", "a,b", "say \"hi\"", "two\nlines"};
  t.times = {0.0, 0.5, 1.0, 1.5};
  t.values = {{1.0}, {2.0}, {3.0}, {4.0}};
  const std::string csv = vasotone::network::to_csv(t);
  CHECK(csv == "name,time,y\nplain:name,0,1\n\"a,b\",0.5,2\n\"say \"\"hi\"\"\",1,3\n\"two\nlines\",1.5,4\n");
}
