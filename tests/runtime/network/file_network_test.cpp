// Studies on a network file (runtime/global/file_network.h, docs/network.md "Studies on a network file"): the ActiveVessel
// law against Eq. 1 in SI, pipelines/networks/paper.json against the TOML default network (the same model: basal
// TAWSS and tau_b within 1e-9 with backward Euler on both), the inflow's heart-rate scaling, and bad keys.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include "common/config.h"
#include "common/errors.h"
#include "common/input_file.h"
#include "runtime/global/file_network.h"
#include "runtime/global/inflow.h"
#include "runtime/local/local_model.h"
#include "runtime/global/network.h"
#include "runtime/network/active_vessel.h"
#include "runtime/network/factory.h"
#include "runtime/global/periodic.h"
#include "runtime/coupling/scenario_runner.h"

using namespace vasotone;

namespace {

const std::string kPaper = std::string(VASOTONE_SOURCE_DIR) + "/pipelines/networks/paper.json";
const std::string kTable = std::string(VASOTONE_SOURCE_DIR) + "/tables/default.h5";

// The default parameters with backward Euler (its steps on the file's inflow samples: T/2000 is every fourth of
// the 8001 samples) and a periodic tolerance at round-off, so that both networks converge to the same beat.
Parameters fixed_step(const std::string& toml) {
  Parameters p;
  apply_toml_text(p, "[integration]\nmethod = \"backward-euler\"\nperiodic_tolerance = 1e-12\n" + toml, "test");
  validate(p);
  return p;
}

Parameters paper_file() {
  return fixed_step("[network]\nfile = \"" + kPaper + "\"\n[network.segments.active]\nactive = true\n");
}

double relative(double a, double b) { return std::abs(a - b) / std::abs(b); }

std::unique_ptr<Inflow> inflow_of(const Parameters& p, const Network& net) {
  return net.from_file() ? std::unique_ptr<Inflow>(net.file_network().inflow_at(p.heart.rate, p.heart))
                         : make_inflow(p);
}

SegmentSummary global_active(const Parameters& p) {
  Network net(p);
  const int s = net.segment_index("active");
  net.set_surrogate(s, Surrogate::table4_basal());
  return solve_periodic(net, *inflow_of(p, net), p.integration).segments[s];
}

}  // namespace

TEST_CASE("network file: ActiveVessel's R(p), C(p) are Eq. 1 of the lumen law, converted to the file's units",
          "[network][file]") {
  network::BlockValues v("act", "ActiveVessel",
                         {{"length_m", {{0.3}}}, {"viscosity_Pa_s", {{4e-3}}}});  // units: mmHg, mL/s (defaults)
  const auto e = network::make_element(v);
  auto& act = dynamic_cast<network::ActiveVessel&>(*e);
  const Surrogate law = Surrogate::table4_basal();
  act.set_law(law);
  for (double p_mmHg : {40.0, 93.9, 150.0}) {
    double R, dR, C, dC;
    act.laws(p_mmHg, R, dR, C, dC);
    const double p = p_mmHg * units::mmHg, A = law.area(p);
    CHECK(relative(R, segment_resistance(4e-3, 0.3, A) / units::mmHg_s_per_mL) < 1e-14);
    CHECK(relative(C, segment_compliance(0.3, law.darea_dp(p)) / units::mL_per_mmHg) < 1e-14);
    // the slopes against central differences in the file's pressure unit
    const double h = 1e-3;
    double Rp, Rm, Cp, Cm, x;
    act.laws(p_mmHg + h, Rp, x, Cp, x);
    act.laws(p_mmHg - h, Rm, x, Cm, x);
    CHECK(std::abs(dR - (Rp - Rm) / (2 * h)) < 1e-6 * std::abs(dR));
    CHECK(std::abs(dC - (Cp - Cm) / (2 * h)) < 1e-6 * std::abs(dC));
  }
}

TEST_CASE("network file: paper.json gives the TOML default network's basal TAWSS within 1e-9", "[network][file]") {
  const SegmentSummary file = global_active(paper_file()), toml = global_active(fixed_step(""));
  INFO("TAWSS file " << file.tawss << " Pa, TOML " << toml.tawss << " Pa");
  CHECK(relative(file.tawss, toml.tawss) < 1e-9);
  CHECK(relative(file.p_mean, toml.p_mean) < 1e-9);
  CHECK(relative(file.p_max, toml.p_max) < 1e-9);
  CHECK(relative(file.r_mean, toml.r_mean) < 1e-9);
  CHECK(relative(file.R_mean, toml.R_mean) < 1e-9);
  CHECK(relative(file.C_mean, toml.C_mean) < 1e-9);
  CHECK(relative(file.q_mean, toml.q_mean) < 1e-9);
}

TEST_CASE("network file: paper.json gives the TOML default's tau_b (run's basal state, table path) within 1e-9",
          "[network][file]") {
  LocalModelOptions o;
  o.table_path = kTable;
  o.fallback = Fallback::Error;
  const auto tau_b = [&](const Parameters& p) {
    return basal_tawss(p, [&]() { return make_table_local_model(p, o); }).tau_b;
  };
  const double file = tau_b(paper_file()), toml = tau_b(fixed_step(""));
  INFO("tau_b file " << file << " Pa, TOML " << toml << " Pa");
  CHECK(relative(file, toml) < 1e-9);
}

TEST_CASE("network file: the heart rate time-scales the file's inflow, stroke volume or cardiac output held",
          "[network][file]") {
  Parameters p = paper_file();
  const FileNetwork net(p);
  const auto base = net.inflow_at(1.0, p.heart);
  const double volume = base->mean_flow() * base->period();
  CHECK(std::abs(volume / (5.6e-3 / 60.0) - 1) < 1e-6);  // Eq. 31's V_h, sampled at 8001 points
  const auto fast = net.inflow_at(2.0, p.heart);
  CHECK(fast->period() == Approx(0.5).epsilon(1e-15));
  CHECK(relative(fast->mean_flow() * fast->period(), volume) < 1e-12);  // stroke volume held
  CHECK(fast->flow(0.1) == Approx(2.0 * base->flow(0.2)).epsilon(1e-14));
  p.heart.held_constant = HeldConstant::CardiacOutput;
  const auto co = net.inflow_at(2.0, p.heart);
  CHECK(relative(co->mean_flow(), base->mean_flow()) < 1e-12);  // cardiac output held
}

TEST_CASE("network file: a segment that is no vessel of the file is refused naming its key", "[network][file]") {
  const auto refused = [](const std::string& segment) {
    Parameters p =
        fixed_step("[network]\nfile = \"" + kPaper + "\"\n[network.segments." + segment + "]\nactive = true\n");
    try {
      Network net(p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK_THAT(refused("nosuch"), Catch::Contains("network.segments.nosuch") && Catch::Contains("has no vessel"));
  CHECK_THAT(refused("heart"), Catch::Contains("network.segments.heart") && Catch::Contains("of type FLOW"));
  CHECK_THAT(refused("active_inlet"),
             Catch::Contains("network.segments.active_inlet") && Catch::Contains("NORMAL_JUNCTION"));
}

TEST_CASE("network file: paper.json written in SI and in cgs units gives the same TAWSS (file_units)", "[network][file]") {
  // R, L in pressure s (s^2) per volume, C in volume per pressure, Q in volume per s, P in pressure: SI (Pa, m^3) and
  // cgs (dyn/cm^2 = 0.1 Pa, mL), from the file's mmHg and mL.
  const auto rewrite = [](double pressure_unit_Pa, double volume_unit_m3, const std::string& name) {
    nlohmann::json j = nlohmann::json::parse(read_bounded_file(kPaper, "test", 64u << 20));
    const double P = units::mmHg / pressure_unit_Pa, V = 1e-6 / volume_unit_m3;  // file units per mmHg, per mL
    for (auto& v : j["vessels"]) {
      auto& e = v["zero_d_element_values"];
      e["R_poiseuille"] = e["R_poiseuille"].get<double>() * P / V;
      e["C"] = e["C"].get<double>() * V / P;
      if (volume_unit_m3 == 1.0) v["vessel_length"] = v["vessel_length"].get<double>() * 0.01;  // cm -> m
    }
    for (auto& bc : j["boundary_conditions"]) {
      auto& values = bc["bc_values"];
      for (const char* k : {"Q", "P"})
        if (values.contains(k))
          for (auto& x : values[k]) x = x.get<double>() * (k[0] == 'Q' ? V : P);
    }
    const std::string path = (std::filesystem::temp_directory_path() / name).string();
    std::ofstream(path) << j.dump();
    return path;
  };
  const double mmHg_file = global_active(paper_file()).tawss;
  for (const auto& [units_name, p_unit, v_unit] :
       {std::tuple<std::string, double, double>{"SI", 1.0, 1.0}, {"cgs", 0.1, 1e-6}}) {
    const std::string path = rewrite(p_unit, v_unit, "vasotone-paper-" + units_name + ".json");
    const Parameters p = fixed_step("[network]\nfile = \"" + path + "\"\nfile_units = \"" + units_name +
                                    "\"\n[network.segments.active]\nactive = true\n");
    const double tawss = global_active(p).tawss;
    std::filesystem::remove(path);
    INFO(units_name << ": TAWSS " << tawss << " Pa, mmHg-mL-s file " << mmHg_file << " Pa");
    CHECK(relative(tawss, mmHg_file) < 1e-9);
  }
}

TEST_CASE("network file: a heart-rate schedule on paper.json follows the TOML default's, stroke volume or cardiac "
          "output held", "[network][file]") {
  // 60 -> 90 -> 120 bpm: the file's inflow time-scaled and scaled against Eq. 31 at each rate (backward Euler steps
  // stay on the samples: T/2000 is every fourth of the 8001 samples whatever T).
  LocalModelOptions o;
  o.table_path = kTable;
  o.fallback = Fallback::Error;
  for (const std::string held : {"stroke_volume", "cardiac_output"}) {
    const std::string schedule = "[scenario]\nduration_min = 2\nheart_rate_times_min = [0, 1, 2]\n"
                                 "heart_rate_bpm = [60, 90, 120]\n[heart]\nheld_constant = \"" + held + "\"\n";
    const auto run = [&](const std::string& network) {
      const Parameters p = fixed_step(schedule + network);
      return run_scenario(p, [&]() { return make_table_local_model(p, o); }, {});
    };
    const ScenarioResult file = run("[network]\nfile = \"" + kPaper + "\"\n[network.segments.active]\nactive = true\n");
    const ScenarioResult toml = run("");
    REQUIRE(file.complete);
    REQUIRE(toml.complete);
    REQUIRE(file.steps.size() == 3);
    for (std::size_t k = 0; k < 3; ++k) {
      const SegmentStep &a = file.steps[k].segments.at(0), &b = toml.steps[k].segments.at(0);
      INFO(held << ", step " << k << ": TAWSS " << a.tawss << " / " << b.tawss << " Pa, p " << a.p_mean << " / "
                << b.p_mean << " Pa");
      CHECK(file.steps[k].heart_rate == Approx(toml.steps[k].heart_rate).epsilon(1e-14));
      CHECK(relative(a.tawss, b.tawss) < 1e-9);
      CHECK(relative(a.p_mean, b.p_mean) < 1e-9);
      CHECK(relative(a.pulse_pressure, b.pulse_pressure) < 1e-9);
      CHECK(relative(a.media.lambda_a, b.media.lambda_a) < 1e-9);
    }
  }
}

// An active vessel without length_cm takes the file's vessel_length (file units: cm, m in SI); length_cm wins; the
// canonical text leaves the default out, so that reading it back gives the same lengths.
TEST_CASE("network file: an active vessel's length defaults to the file's vessel_length", "[network][file]") {
  nlohmann::json j = nlohmann::json::parse(read_bounded_file(kPaper, "test", 64u << 20));
  for (auto& v : j["vessels"])
    if (v["vessel_name"] == "active") v["vessel_length"] = 15.0;
  const std::string path = (std::filesystem::temp_directory_path() / "vasotone-paper-length.json").string();
  std::ofstream(path) << j.dump();
  const std::string file = "[network]\nfile = \"" + path + "\"\n[network.segments.active]\nactive = true\n";
  const Parameters from_file = fixed_step(file);
  CHECK(FileNetwork(from_file).lengths().at(0) == Approx(0.15).epsilon(1e-15));
  const std::string canonical = parameters_canonical(from_file, {});
  CHECK(canonical.find("network.segments.active.length_cm") == std::string::npos);
  Parameters again;
  std::istringstream lines(canonical);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) apply_override(again, line);
  CHECK(FileNetwork(again).lengths().at(0) == Approx(0.15).epsilon(1e-15));

  const Parameters given = fixed_step(file + "length_cm = 20\n");
  CHECK(FileNetwork(given).lengths().at(0) == Approx(0.20).epsilon(1e-15));
  CHECK(parameters_canonical(given, {}).find("network.segments.active.length_cm=20") != std::string::npos);
  Parameters set = from_file;
  apply_override(set, "network.segments.active.length_cm=25");
  CHECK(FileNetwork(set).lengths().at(0) == Approx(0.25).epsilon(1e-15));

  for (auto& v : j["vessels"])
    if (v["vessel_name"] == "active") v["vessel_length"] = 0.0;
  std::ofstream(path) << j.dump();
  try {
    FileNetwork bad(fixed_step(file));
    FAIL("a vessel_length of 0 was accepted");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()),
               Catch::Contains("network.segments.active") && Catch::Contains("vessel_length") && Catch::Contains("length_cm"));
  }
  CHECK(FileNetwork(fixed_step(file + "length_cm = 20\n")).lengths().at(0) == Approx(0.20).epsilon(1e-15));
  std::filesystem::remove(path);
}

// Probe 2026-12-25, D6: a lumen law whose area falls with the pressure, or is not positive at p = 0, is refused.
TEST_CASE("network file: an ActiveVessel's lumen law must be positive and non-decreasing", "[network][file]") {
  const auto made = [](double a, double b, double d) {
    network::BlockValues v("act", "ActiveVessel",
                           {{"length_m", {{0.3}}}, {"viscosity_Pa_s", {{4e-3}}}, {"a_m2", {{a}}}, {"b", {{b}}},
                            {"c_Pa", {{1e4}}}, {"d_m2", {{d}}}});
    try {
      network::make_element(v);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK(made(1e-4, 2.0, 1e-5) == "accepted");
  CHECK_THAT(made(1e-4, -5.0, 1e-5), Catch::Contains("'b'") && Catch::Contains("negative compliance"));
  CHECK_THAT(made(-1e-3, 2.0, 0.0), Catch::Contains("'b'"));
  CHECK_THAT(made(0.0, 2.0, 0.0), Catch::Contains("'d_m2'") && Catch::Contains("not positive"));
  CHECK_THAT(made(1e-4, 2.0, -1e-4), Catch::Contains("'d_m2'"));
}
