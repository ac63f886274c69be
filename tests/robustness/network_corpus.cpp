// Broken network files for `vasotone network` (tests/robustness/README.md): a good file and one variant per
// mistake, written by vasotone_make_corpus as network_<name>.json; the cases are in cases.txt (gen_cases.py).
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

namespace {

// A three-vessel bifurcation with a FLOW inlet and RCR / RESISTANCE outlets; `edit` replaces one marked part.
std::string network(std::map<std::string, std::string> edit = {}) {
  auto part = [&](const std::string& key, const std::string& text) {
    auto it = edit.find(key);
    return it == edit.end() ? text : it->second;
  };
  return "{" + part("top", "") + R"("simulation_parameters": {)" +
         part("sim", R"("number_of_cardiac_cycles": 2, "number_of_time_pts_per_cardiac_cycle": 11)") + R"(},
 "vessels": [
  {"vessel_id": 0, "vessel_name": "v0", "zero_d_element_type": )" +
         part("type", "\"BloodVessel\"") + R"(, "zero_d_element_values": )" +
         part("values", R"({"R_poiseuille": 100.0, "C": 1e-4})") + R"(, "boundary_conditions": )" +
         part("bc0", R"({"inlet": "IN"})") + part("vessel_extra", "") + R"(},
  {"vessel_id": )" +
         part("id1", "1") + R"(, "vessel_name": )" + part("name1", "\"v1\"") +
         R"(, "zero_d_element_type": "BloodVessel", "zero_d_element_values": )" +
         part("values1", R"({"R_poiseuille": 200.0})") + R"(, "boundary_conditions": )" +
         part("bc1", R"({"outlet": "OUT1"})") + R"(},
  {"vessel_id": 2, "vessel_name": "v2", "zero_d_element_type": "BloodVessel", "zero_d_element_values": )" +
         part("values2", R"({"R_poiseuille": 300.0})") + R"(, "boundary_conditions": )" +
         part("bc2", R"({"outlet": "OUT2"})") + "}" + part("more_vessels", "") + R"(],
 "junctions": [{"junction_name": "J0", "junction_type": "NORMAL_JUNCTION", )" +
         part("junction_ends", R"("inlet_vessels": [0], "outlet_vessels": [1, 2])") + R"(}],
 "boundary_conditions": [
  {"bc_name": "IN", "bc_type": "FLOW", "bc_values": )" +
         part("flow", R"({"Q": [5.0, 7.0, 5.0], "t": [0.0, 0.5, 1.0]})") + R"(},
  {"bc_name": "OUT1", "bc_type": "RCR", "bc_values": )" +
         part("rcr", R"({"Rp": 100.0, "C": 1e-4, "Rd": 1000.0, "Pd": 0.0})") +
         R"(},
  {"bc_name": "OUT2", "bc_type": )" +
         part("bc_type2", "\"PRESSURE\"") + R"(, "bc_values": )" +
         part("pressure", R"({"P": [10.0, 10.0], "t": [0.0, 1.0]})") + "}" + part("more_bcs", "") + "]" +
         part("tail", "") + "}\n";
}

// A chain of n BloodVessels (R, C) joined by NORMAL_JUNCTIONs, FLOW in, RESISTANCE out: a valid file of about
// 4 n unknowns with the given cycles and points per cycle.
std::string chain(int n, int cycles, int points) {
  std::string v, j;
  for (int k = 0; k < n; ++k) {
    std::string bc = k == 0 ? R"("inlet": "IN")" : "";
    if (k == n - 1) bc += std::string(bc.empty() ? "" : ", ") + R"("outlet": "OUT")";
    v += std::string(k ? ",\n" : "") + R"({"vessel_id": )" + std::to_string(k) + R"(, "vessel_name": "v)" +
         std::to_string(k) + R"(", "zero_d_element_type": "BloodVessel", "zero_d_element_values": {"R_poiseuille": 1.0, "C": 1e-5}, "boundary_conditions": {)" +
         bc + "}}";
    if (k + 1 < n)
      j += std::string(k ? ",\n" : "") + R"({"junction_name": "J)" + std::to_string(k) +
           R"(", "junction_type": "NORMAL_JUNCTION", "inlet_vessels": [)" + std::to_string(k) +
           "], \"outlet_vessels\": [" + std::to_string(k + 1) + "]}";
  }
  return R"({"simulation_parameters": {"number_of_cardiac_cycles": )" + std::to_string(cycles) +
         R"(, "number_of_time_pts_per_cardiac_cycle": )" + std::to_string(points) + "},\n\"vessels\": [" + v +
         "],\n\"junctions\": [" + j + R"(],
"boundary_conditions": [{"bc_name": "IN", "bc_type": "FLOW", "bc_values": {"Q": [5.0, 7.0, 5.0], "t": [0.0, 0.5, 1.0]}},
 {"bc_name": "OUT", "bc_type": "RESISTANCE", "bc_values": {"R": 100.0, "Pd": 0.0}}]})";
}

}  // namespace

// Writes the files into `dir`; returns how many.
int write_network_corpus(const std::string& dir) {
  const std::map<std::string, std::string> files = {
      {"good", network()},
      {"unknown_type", network({{"type", "\"BloodVesel\""}})},
      {"unknown_key", network({{"values", R"({"R_poiseuille": 100.0, "Cc": 1e-4})"}})},
      {"missing_key", network({{"values", R"({"C": 1e-4})"}})},
      {"wrong_type", network({{"values", R"({"R_poiseuille": "fast"})"}})},
      {"unknown_top_key", network({{"top", R"("vessel": [], )"}})},
      {"unknown_vessel_key", network({{"vessel_extra", R"(, "lenght": 3.0)"}})},
      {"unknown_sim_key", network({{"sim", R"("number_of_cardiac_cycles": 2, "number_of_time_pts": 11)"}})},
      {"dangling", network({{"bc1", R"({"outlet": "OUT9"})"}})},
      {"one_sided", network({{"junction_ends", R"("inlet_vessels": [0], "outlet_vessels": [2])"}})},
      {"unused_bc",
       network(
           {{"more_bcs", R"(, {"bc_name": "EXTRA", "bc_type": "RESISTANCE", "bc_values": {"R": 1.0, "Pd": 0.0}})"}})},
      {"duplicate_name", network({{"name1", "\"v0\""}})},
      {"duplicate_id", network({{"id1", "0"}})},
      {"bad_junction_id", network({{"junction_ends", R"("inlet_vessels": [0], "outlet_vessels": [1, 7])"}})},
      {"spans", network({{"pressure", R"({"P": [10.0, 12.0], "t": [0.0, 2.0]})"}})},
      {"t_unsorted", network({{"flow", R"({"Q": [5.0, 7.0, 5.0], "t": [0.0, 0.7, 0.5]})"}})},
      {"t_length", network({{"flow", R"({"Q": [5.0, 7.0, 5.0], "t": [0.0, 1.0]})"}})},
      {"negative_R", network({{"values", R"({"R_poiseuille": -100.0})"}})},
      {"negative_C", network({{"rcr", R"({"Rp": 100.0, "C": -1e-4, "Rd": 1000.0})"}})},
      {"non_finite", network({{"values", R"({"R_poiseuille": 1e400})"}})},
      {"nan_text", network({{"values", R"({"R_poiseuille": NaN})"}})},
      {"zero_cycles",
       network({{"sim", R"("number_of_cardiac_cycles": 0, "number_of_time_pts_per_cardiac_cycle": 11)"}})},
      {"lossless_loop",
       network(
           {{"values1", R"({"R_poiseuille": 0.0})"},
            {"values2", R"({"R_poiseuille": 0.0})"},
            {"bc1", "{}"},
            {"bc2", "{}"},
            {"junction_ends",
             R"("inlet_vessels": [0], "outlet_vessels": [1, 2]}, {"junction_name": "J1", "junction_type": "NORMAL_JUNCTION", "inlet_vessels": [1, 2], "outlet_vessels": [3, 4])"},
            {"more_vessels",
             R"(, {"vessel_id": 3, "vessel_name": "v3", "zero_d_element_type": "BloodVessel", "zero_d_element_values": {"R_poiseuille": 1.0}, "boundary_conditions": {"outlet": "OUT1"}},
  {"vessel_id": 4, "vessel_name": "v4", "zero_d_element_type": "BloodVessel", "zero_d_element_values": {"R_poiseuille": 1.0}, "boundary_conditions": {"outlet": "OUT2"}})"}})},
      {"unsupported_section", network({{"tail", R"(, "valves": [])"}})},
      {"truncated", network().substr(0, 200)},
      {"not_json", "vessels: [v0, v1]\n"},
      {"empty", ""},
      {"deep", std::string(100000, '[') + std::string(100000, ']')},
      // No periodic state: a net inflow into a closed compliance drifts every beat (--periodic refuses it).
      {"drifting",
       R"({"simulation_parameters": {"number_of_cardiac_cycles": 2, "number_of_time_pts_per_cardiac_cycle": 11},
 "vessels": [{"vessel_id": 0, "vessel_name": "v0", "zero_d_element_type": "BloodVessel",
   "zero_d_element_values": {"R_poiseuille": 100.0, "C": 1e-4}, "boundary_conditions": {"inlet": "IN", "outlet": "OUT"}}],
 "boundary_conditions": [{"bc_name": "IN", "bc_type": "FLOW", "bc_values": {"Q": [5.0, 5.0], "t": [0.0, 1.0]}},
   {"bc_name": "OUT", "bc_type": "FLOW", "bc_values": {"Q": [0.0, 0.0], "t": [0.0, 1.0]}}]}
)"},
      // Within the reader's limits but estimated at far over an hour (a 2000-vessel chain): refused up front.
      {"long", chain(2000, 1000, 100000)},
      // A key twice in one object, in a block and at the top level (a JSON parser keeps the last silently; D12).
      {"duplicate_key", network({{"values", R"({"R_poiseuille": 100.0, "R_poiseuille": 300.0, "C": 1e-4})"}})},
      {"duplicate_top", network({{"tail", R"(, "simulation_parameters": {"number_of_cardiac_cycles": 9})"}})},
      // A tolerance every first iterate meets (exit 0 with zeros once), and a time series spanning past a double.
      {"huge_tolerance",
       network(
           {{"sim",
             R"("number_of_cardiac_cycles": 2, "number_of_time_pts_per_cardiac_cycle": 11, "absolute_tolerance": 1e300)"}})},
      {"span_overflow", network({{"flow", R"({"Q": [5.0, 5.0], "t": [-1e308, 1e308]})"}})},
      // use_cycle_to_cycle_error with Rd C = 1e9 s: the derived cycle count (once an int wrapped to -2^31, exit 0).
      {"slow_windkessel",
       network(
           {{"sim",
             R"("number_of_cardiac_cycles": 2, "number_of_time_pts_per_cardiac_cycle": 11, "use_cycle_to_cycle_error": true)"},
            {"rcr", R"({"Rp": 100.0, "C": 1e6, "Rd": 1000.0, "Pd": 0.0})"}})},
      {"long_periodic", chain(2000, 1, 100000)},
      // The fourth session's probe (2026-12-25). D7: FLOW at both ends, balanced: every pressure level is a periodic
      // state (--periodic refuses it; a plain run takes the level from the initial condition).
      {"flow_both_ends",
       R"({"simulation_parameters": {"number_of_cardiac_cycles": 2, "number_of_time_pts_per_cardiac_cycle": 11},
 "vessels": [{"vessel_id": 0, "vessel_name": "v0", "zero_d_element_type": "BloodVessel",
   "zero_d_element_values": {"R_poiseuille": 100.0, "C": 1e-4}, "boundary_conditions": {"inlet": "IN", "outlet": "OUT"}}],
 "boundary_conditions": [{"bc_name": "IN", "bc_type": "FLOW", "bc_values": {"Q": [5.0, 7.0, 5.0], "t": [0.0, 0.5, 1.0]}},
   {"bc_name": "OUT", "bc_type": "FLOW", "bc_values": {"Q": [6.0, 6.0], "t": [0.0, 1.0]}}]}
)"},
      // A pressure reference, and still no periodic state: an inductance between two pressures accelerates the flow
      // every beat (the drift check of periodic_state).
      {"inductor_drift",
       R"({"simulation_parameters": {"number_of_cardiac_cycles": 2, "number_of_time_pts_per_cardiac_cycle": 11},
 "vessels": [{"vessel_id": 0, "vessel_name": "v0", "zero_d_element_type": "BloodVessel",
   "zero_d_element_values": {"R_poiseuille": 0.0, "L": 1.0}, "boundary_conditions": {"inlet": "IN", "outlet": "OUT"}}],
 "boundary_conditions": [{"bc_name": "IN", "bc_type": "PRESSURE", "bc_values": {"P": [10.0, 10.0], "t": [0.0, 1.0]}},
   {"bc_name": "OUT", "bc_type": "PRESSURE", "bc_values": {"P": [0.0, 0.0], "t": [0.0, 1.0]}}]}
)"},
      // D12: 2^64 - 1 points per cycle (reported as "got -1").
      {"uint_overflow",
       network({{"sim",
                 R"("number_of_cardiac_cycles": 2, "number_of_time_pts_per_cardiac_cycle": 18446744073709551615)"}})},
      // D13: given as its own --csv.
      {"csv_self", network()},
      // A block type with terminal control sequences and 5000 characters: the error line shows them escaped and cut.
      {"escape_type", network({{"type", "\"\\u001b]0;title\\u0007" + std::string(5000, 'B') + "\""}})},
  };
  int n = 0;
  for (const auto& [name, text] : files) {
    std::ofstream(dir + "/network_" + name + ".json", std::ios::binary) << text;
    ++n;
  }
  // A million vessels (empty objects: the count is refused before any is read) and a file over the size limit
  // (sparse: no disk space used).
  {
    std::ofstream f(dir + "/network_million.json", std::ios::binary);
    f << R"({"simulation_parameters": {"number_of_cardiac_cycles": 1, "number_of_time_pts_per_cardiac_cycle": 2}, "vessels": [)";
    for (int k = 0; k < 1000000; ++k) f << (k ? ",{}" : "{}");
    f << R"(], "boundary_conditions": []})";
    ++n;
  }
  {
    const std::string huge = dir + "/network_huge.json";
    std::ofstream(huge, std::ios::binary) << "{";
    std::filesystem::resize_file(huge, 40u << 20);
    ++n;
  }
  return n;
}
