// The slow-time driver with a stand-in local model whose response is known in closed form: the driver's
// plumbing (tau_b, exact basal equilibrium, fixed point per step, schedules, state carrying, failure
// handling) is tested here; the physics of the real local model is tested in tests/offline and
// tests/verification.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <array>
#include <cmath>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <optional>

#include "common/h5.h"
#include "common/tone_maps.h"
#include "common/units.h"
#include "runtime/coupling/scenario_runner.h"
#include "runtime/coupling/slow_step.h"
#include "runtime/global/inflow.h"
#include "runtime/global/network.h"
#include "runtime/global/periodic.h"
#include "runtime/output/run_output.h"
#include "tests/support/stand_in_local_model.h"

using namespace vasotone;

namespace {
// Lumen area law: Table 4's basal surrogate with `a` scaled by (lambda_a(N)/lambda_b)^gain; chemistry that
// relaxes the media NO towards the endothelial value with a first-order time constant tau_c.
std::unique_ptr<vasotone_test::StandInLocal> stand_in(const Parameters& p, double gain, double tau_c) {
  auto response = [p, gain](double media_no) {
    LocalResponse r;
    const double la = active_stretch(p, media_no * p.chemistry.no_basal_concentration);
    r.surrogate = Surrogate::table4_basal();
    r.surrogate.coefficients.a *= std::pow(la / p.tone.lambda_basal, gain);
    r.media.no_ratio = media_no;
    r.media.lambda_a = la;
    r.unloaded_radius = std::sqrt(r.surrogate.area(0) / units::pi);
    return r;
  };
  return std::make_unique<vasotone_test::StandInLocal>(response, tau_c);
}

SegmentParams passive(const std::string& name, const std::string& from, const std::string& to, double R_mmHg_s_per_mL,
                      double C_mL_per_mmHg) {
  SegmentParams s;
  s.name = name;
  s.from = from;
  s.to = to;
  s.resistance = R_mmHg_s_per_mL * units::mmHg_s_per_mL;
  s.compliance = C_mL_per_mmHg * units::mL_per_mmHg;
  return s;
}
SegmentParams active_segment(const std::string& name, const std::string& from, const std::string& to, double length) {
  SegmentParams s;
  s.name = name;
  s.from = from;
  s.to = to;
  s.active = true;
  s.length = length;
  return s;
}

std::vector<double> read_dataset(const h5::File& file, const std::string& path) {
  return file.open(path).read<double>();
}

Parameters heart_rate_study(double alpha) {
  Parameters p;
  p.integration.method = IntegrationMethod::Sdirk3;
  p.scenario.duration = 20 * 60.0;
  p.scenario.heart_rate_times = {0, 300, 600};
  p.scenario.heart_rate_values = {1.0, 1.0, 2.0};
  p.coupling.slow_time_step = 120.0;
  p.endothelium.alpha_dys = alpha;
  // The paper's fixed point, checked to round-off below (one Aitken update lands on the fixed point of a nearly
  // affine g; every periodic solve of a step from the same start and with n_h beats). The defaults (secant,
  // warm starts from the latest evaluation, 1-beat iterates) stop within coupling.tolerance: 2e-8 in N here;
  // tests/runtime/slow_step_test.cpp compares the two paths.
  p.coupling.fixed_point = FixedPointMethod::Aitken;
  p.coupling.iterate_physical_beats = 0;
  p.coupling.periodic_warm_start = PeriodicWarmStart::Step;
  return p;
}
}  // namespace

TEST_CASE("scenario: schedules are piecewise linear and held outside", "[scenario]") {
  const std::vector<double> t{0, 300, 600}, v{1, 1, 2};
  REQUIRE(schedule_value(t, v, -5, 0) == 1);
  REQUIRE(schedule_value(t, v, 450, 0) == Approx(1.5));
  REQUIRE(schedule_value(t, v, 900, 0) == 2);
  REQUIRE(schedule_value({}, {}, 10, 7) == 7);
}

TEST_CASE("scenario: the basal state is an exact equilibrium of the coupled model", "[scenario]") {
  Parameters p;
  p.integration.method = IntegrationMethod::Sdirk3;
  p.scenario.duration = 3 * 60.0;
  const ScenarioResult r = run_scenario(p, [&] { return stand_in(p, 2.0, 300.0); }, nullptr);
  REQUIRE(r.complete);
  REQUIRE(r.steps.size() == 4);
  for (const auto& s : r.steps) {
    const auto& a = s.segments.front();
    // Exact up to the periodic solve's own tolerance (each step re-solves the beats from a warm start; the
    // physical beat is the preliminary beat that passed the test, so step 0's, from the mean-flow start, and
    // the later ones', from the warm start, differ within integration.periodic_tolerance: 1.2e-8 in lambda_a).
    REQUIRE(a.tawss == Approx(r.tau_b).epsilon(1e-7));
    REQUIRE(a.no_endothelial_ratio == Approx(1.0).epsilon(1e-7));
    REQUIRE(a.media.lambda_a == Approx(p.tone.lambda_basal).epsilon(1e-7));
    REQUIRE(s.iterations <= 1);
  }
}

TEST_CASE("scenario: a heart-rate rise raises TAWSS, more with endothelial dysfunction", "[scenario]") {
  double rise[2];
  int idx = 0;
  for (double alpha : {0.0, 0.9}) {
    const Parameters p = heart_rate_study(alpha);
    const ScenarioResult r = run_scenario(p, [&] { return stand_in(p, 2.0, 300.0); }, nullptr);
    REQUIRE(r.complete);
    for (const auto& s : r.steps) REQUIRE(s.converged);
    const auto& last = r.steps.back().segments.front();
    // Every converged step is a fixed point: the TAWSS it reports is what its N was computed from.
    REQUIRE(last.no_endothelial_ratio == Approx(endothelial_no_ratio(p, last.tawss, r.tau_b, alpha)).epsilon(1e-9));
    rise[idx++] = last.tawss / r.tau_b - 1;
    REQUIRE(r.steps.back().heart_rate == Approx(2.0));
  }
  INFO("TAWSS rise: responsive " << rise[0] << ", dysfunctional " << rise[1]);
  REQUIRE(rise[0] > 0);
  REQUIRE(rise[1] > rise[0]);
}

TEST_CASE("scenario: a fixed point that cannot converge leaves a partial, incomplete result", "[scenario]") {
  Parameters p = heart_rate_study(0.0);
  p.coupling.max_iterations = 2;
  p.coupling.tolerance = 1e-14;
  const ScenarioResult r = run_scenario(p, [&] { return stand_in(p, 2.0, 300.0); }, nullptr);
  REQUIRE(!r.complete);
  REQUIRE(!r.failure.empty());
  REQUIRE(!r.steps.empty());
  REQUIRE(!r.steps.back().converged);
}

namespace {
// A scenario with two active segments, each with its own stand-in local model (different gains): every
// converged step must be a fixed point of the coupled problem, which is checked against an independent
// global solve with the reported lumen-area laws.
void check_two_active_segments(Parameters p, double gain_second) {
  p.integration.method = IntegrationMethod::Sdirk3;
  p.scenario.duration = 8 * 60.0;
  p.scenario.heart_rate_times = {0, 120, 360};
  p.scenario.heart_rate_values = {1.0, 1.0, 2.0};
  p.coupling.slow_time_step = 120.0;
  p.endothelium.alpha_dys = 0.5;
  p.coupling.tolerance = 1e-6;
  p.coupling.iterate_physical_beats = 0;  // checked below the periodic solve's tolerance: as heart_rate_study
  int made = 0;
  const ScenarioResult r = run_scenario(
      p,
      [&]() -> std::unique_ptr<LocalModel> {
        return stand_in(p, made++ == 0 ? 2.0 : gain_second, 300.0);
      },
      nullptr);
  REQUIRE(made == 2);  // one local model per active segment
  INFO(r.failure);
  REQUIRE(r.complete);
  REQUIRE(r.active.size() == 2);
  REQUIRE(r.tau_b_segments.size() == 2);
  REQUIRE(r.tau_b_segments[0] == r.tau_b);
  Network net(p);
  const std::vector<int> act = net.active_segments();
  const auto& s0 = r.steps.front();
  for (const auto& step : r.steps) {
    REQUIRE(step.converged);
    REQUIRE(step.segments.size() == 2);
    // Independent check: the global model with the reported A(p) laws gives back the reported TAWSS, and each
    // segment's N is Eq. 24/29 of its own TAWSS against its own tau_b.
    for (int i = 0; i < 2; ++i) net.set_surrogate(act[i], step.segments[i].surrogate);
    const CosinePulse inflow(step.heart_rate, p.heart.stroke_volume);
    const PeriodicSolution sol = solve_periodic(net, inflow, p.integration, step.global.y_start);
    for (int i = 0; i < 2; ++i) {
      const auto& seg = step.segments[i];
      // To the periodic solve's tolerance (1e-5 on the pressures): the re-solve starts from the reported
      // periodic state, the reported beat from its Anderson-mixed start (measured 1.4e-6).
      REQUIRE(sol.segments[act[i]].tawss == Approx(seg.tawss).epsilon(1e-5));
      // N comes from the fixed point tau*, the TAWSS from g(tau*): they agree to the Eq. 33 tolerance.
      const double N_of_tawss = endothelial_no_ratio(p, seg.tawss, r.tau_b_segments[i], p.endothelium.alpha_dys);
      REQUIRE(std::fabs(seg.no_endothelial_ratio - N_of_tawss) < p.coupling.tolerance);
    }
  }
  // At t = 0 both (healthy) segments sit at the basal state; the doubled heart rate raises both TAWSS (less than the flow: the stand-in dilates).
  for (int i = 0; i < 2; ++i) {
    REQUIRE(s0.segments[i].tawss == Approx(r.tau_b_segments[i]).epsilon(1e-7));
    REQUIRE(s0.segments[i].no_endothelial_ratio == Approx(1.0).epsilon(1e-7));
    REQUIRE(r.steps.back().segments[i].tawss > s0.segments[i].tawss);
  }
}
}  // namespace

TEST_CASE("scenario: two active segments in parallel, each its own local model, converge coupled", "[scenario]") {
  Parameters p;
  p.network.segments.clear();
  for (const SegmentParams& s :
       {passive("upstream", "heart", "bifurcation", 0.1, 0.5), active_segment("left", "bifurcation", "left_bed", 0.30),
        active_segment("right", "bifurcation", "right_bed", 0.20), passive("left_runoff", "left_bed", "venous", 2.0, 0.001),
        passive("right_runoff", "right_bed", "venous", 2.5, 0.001)})
    p.network.segments[s.name] = s;
  check_two_active_segments(p, 1.0);
}

TEST_CASE("scenario: two active segments in series (the same flow through both) converge coupled", "[scenario]") {
  Parameters p;
  p.network.segments.clear();
  for (const SegmentParams& s :
       {passive("upstream", "heart", "first_inlet", 0.1, 0.5), active_segment("first", "first_inlet", "middle", 0.30),
        active_segment("second", "middle", "second_outlet", 0.15), passive("downstream", "second_outlet", "venous", 1.0, 0.001)})
    p.network.segments[s.name] = s;
  check_two_active_segments(p, 3.0);
}

TEST_CASE("scenario: results.h5 holds each step's waveforms with that step's lumen-area law", "[scenario][output]") {
  const Parameters p = heart_rate_study(0.9);
  const ScenarioResult r = run_scenario(p, [&] { return stand_in(p, 2.0, 300.0); }, nullptr);
  REQUIRE(r.complete);
  const auto dir = std::filesystem::temp_directory_path() / "vasotone_scenario_output_test";
  std::filesystem::remove_all(dir);
  const RunOutputPaths out = write_run_outputs(dir.string(), r, p, Network(p));
  REQUIRE(out.h5 == (dir / "results.h5").string());
  REQUIRE(!std::filesystem::exists(out.h5 + ".partial"));
  const h5::File f = h5::File::open(out.h5, h5::File::Mode::read, {});
  const auto a = read_dataset(f, "/slow/active/surrogate_a_cm2"), b = read_dataset(f, "/slow/active/surrogate_b"),
             c = read_dataset(f, "/slow/active/surrogate_c_mmHg"), d = read_dataset(f, "/slow/active/surrogate_d_cm2");
  const auto r_mean = read_dataset(f, "/slow/active/r_mean_mm"), tawss = read_dataset(f, "/slow/active/tawss_Pa");
  REQUIRE(a.size() == r.steps.size());
  for (std::size_t k : {std::size_t{0}, r.steps.size() - 1}) {
    char g[64];
    std::snprintf(g, sizeof g, "/fast/step_%04zu/active/", k);
    const auto t = read_dataset(f, std::string(g).substr(0, 16) + "t_s");
    const auto pp = read_dataset(f, std::string(g) + "p_mmHg"), rr = read_dataset(f, std::string(g) + "r_mm"),
               tt = read_dataset(f, std::string(g) + "tau_Pa");
    REQUIRE(rr.size() == t.size());
    // r = sqrt(A(p)/pi) with Eq. 27 written out from the stored coefficients (cm^2 -> mm^2: x 100).
    double r_int = 0, tau_int = 0;
    for (std::size_t n = 0; n < t.size(); ++n) {
      const double A = a[k] / (1 + std::exp(-b[k] * (pp[n] / c[k] - 1))) + d[k];
      REQUIRE(rr[n] == Approx(std::sqrt(100 * A / units::pi)).epsilon(1e-12));
      if (n) {
        r_int += 0.5 * (rr[n] + rr[n - 1]) * (t[n] - t[n - 1]);
        tau_int += 0.5 * (tt[n] + tt[n - 1]) * (t[n] - t[n - 1]);
      }
    }
    // Time means over the physical beats reproduce the slow series (same samples, trapezoidal rule).
    REQUIRE(r_int / (t.back() - t.front()) == Approx(r_mean[k]).epsilon(1e-6));
    REQUIRE(tau_int / (t.back() - t.front()) == Approx(tawss[k]).epsilon(1e-6));
  }
  std::filesystem::remove_all(dir);
}

namespace {
std::string slurp_file(const std::filesystem::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
// Equal element by element, NaN equal to NaN (the /fast series of segments without a law hold NaN).
bool same_values(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!(a[k] == b[k] || (std::isnan(a[k]) && std::isnan(b[k])))) return false;
  return true;
}
ino_t inode_of(const std::filesystem::path& f) {
  struct stat st {};
  REQUIRE(::stat(f.c_str(), &st) == 0);
  return st.st_ino;
}
}  // namespace

TEST_CASE("run checkpoint: appended step by step, equal to the whole result", "[runtime][scenario][output]") {
  const Parameters p = heart_rate_study(0.9);
  const Network net(p);
  const ScenarioResult r = run_scenario(p, [&] { return stand_in(p, 2.0, 300.0); }, nullptr);
  REQUIRE(r.complete);
  REQUIRE(r.steps.size() > 6);
  const auto dir = std::filesystem::temp_directory_path() / "vasotone_run_checkpoint_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto whole = write_run_outputs(dir.string(), r, p, net);  // the reference: written whole, complete
  const auto first_rows = [&r](std::size_t n) {
    ScenarioResult part = r;
    part.steps.resize(n);
    part.complete = false;
    return part;
  };
  const auto h5_path = dir / "results-incomplete.h5", csv_path = dir / "slow-incomplete.csv";
  {
    RunCheckpoint cp(dir.string(), p, net);
    cp.append(first_rows(2));
    CHECK_FALSE(std::filesystem::exists(whole.h5));  // the earlier complete pair goes with the first checkpoint
    const auto part0 = dir / "results-incomplete.parts/part_0000.h5";
    const ino_t inode = inode_of(part0);
    const std::string part0_bytes = slurp_file(part0), csv_then = slurp_file(csv_path);
    cp.append(first_rows(5));
    cp.append(first_rows(5));  // nothing new: nothing written
    cp.append(r);
    CHECK(cp.steps_written() == r.steps.size());
    // Appended, never rewritten: the first part file as it was (same inode, same bytes), two more parts, and the
    // earlier CSV rows as they were.
    CHECK(inode_of(part0) == inode);
    CHECK(slurp_file(part0) == part0_bytes);
    CHECK(std::filesystem::exists(dir / "results-incomplete.parts/part_0002.h5"));
    CHECK_FALSE(std::filesystem::exists(dir / "results-incomplete.parts/part_0003.h5"));
    CHECK(slurp_file(csv_path).compare(0, csv_then.size(), csv_then) == 0);
  }
  // Every /slow dataset and every /fast step equals the whole write's (written above, then replaced: write again).
  ScenarioResult done = r;
  const auto ref_dir = dir / "ref";
  const auto ref = write_run_outputs(ref_dir.string(), done, p, net);
  const h5::File a = h5::File::open(h5_path.string(), h5::File::Mode::read, {}),
                 b = h5::File::open(ref.h5, h5::File::Mode::read, {});
  CHECK(a.attribute_double("complete") == 0.0);
  CHECK(a.attribute_string("failure") ==
        "run still going or killed after slow step " + std::to_string(r.steps.size() - 1) +
            " (a checkpoint of a running vasotone)");
  std::size_t compared = 0;
  const h5::QuietErrors quiet;  // the groups among the links fail to open as datasets
  for (const std::string& name : b.link_names()) {
    if (name.rfind("slow/", 0) != 0 && name.rfind("fast/", 0) != 0) continue;
    std::vector<double> want;
    try {
      want = read_dataset(b, "/" + name);
    } catch (const std::exception&) {
      continue;  // a group, not a dataset
    }
    INFO(name);
    CHECK(same_values(read_dataset(a, "/" + name), want));
    ++compared;
  }
  CHECK(compared > 20);
  // The CSV: the checkpoint's rows are the whole file's rows.
  const std::string ref_csv = slurp_file(ref.csv), cp_csv = slurp_file(csv_path);
  CHECK(cp_csv.substr(cp_csv.find('\n') + 1) == ref_csv);
  CHECK(cp_csv.rfind("# INCOMPLETE RUN: run still going or killed after its last row", 0) == 0);
  // The run's end replaces the checkpoint: the pair written whole, the parts gone.
  write_run_outputs(dir.string(), done, p, net);
  CHECK_FALSE(std::filesystem::exists(h5_path));
  CHECK_FALSE(std::filesystem::exists(dir / "results-incomplete.parts"));
  std::filesystem::remove_all(dir);
}

namespace {
// A local model that answers as `a` (source table) and, from the re-plan after the fixed point in which it made its
// `switch_at`-th transient evaluation of the run, as `b` (source full, a 5 % larger lumen), as the table path does
// when it hands a switching wall to the full model; while on `b` its plan offers `a`'s answer as the estimate
// (LocalModel::advance_estimate). It counts the fixed points whose evaluations it answered with both.
class SwitchingLocal final : public LocalModel {
 public:
  struct Counts {
    int plans = 0, estimates = 0;   // plan_step calls, and the estimates given
    int replans = 0, switches = 0;  // replan calls, and those that moved the step to `b`
    int mixed = 0;                  // fixed points answered by both `a` and `b`
  };
  SwitchingLocal(const Parameters& p, int switch_at, Counts* counts)
      : a_(stand_in(p, 2.0, 300.0)), b_(stand_in(p, 2.0, 300.0)), switch_at_(switch_at), counts_(counts) {}
  LocalResponse steady(const LocalQuery& q) override { return a_->steady(q); }
  ChemistryState steady_state(const LocalQuery& q) override { return a_->steady_state(q); }
  StepPlan plan_step(const ChemistryState&, const LocalQuery&, double) override {
    ++counts_->plans;
    answered_ = {false, false};
    StepPlan plan;
    plan.estimate = on_b_;
    return plan;
  }
  bool replan(const ChemistryState&, const LocalQuery&, double) override {
    ++counts_->replans;
    if (answered_[0] && answered_[1]) ++counts_->mixed;
    answered_ = {false, false};
    if (on_b_ || evaluations_ < switch_at_) return false;
    on_b_ = true;
    ++counts_->switches;
    return true;
  }
  LocalResponse advance(const ChemistryState& start, const LocalQuery& q, double dt, ChemistryState* end) override {
    ++evaluations_;
    answered_[on_b_ ? 1 : 0] = true;
    if (!on_b_) return a_->advance(start, q, dt, end);
    LocalResponse r = b_->advance(start, q, dt, end);
    r.surrogate.coefficients.a *= 1.05;
    r.surrogate.coefficients.d *= 1.05;
    r.source = LocalSource::Full;
    return r;
  }
  std::optional<LocalResponse> advance_estimate(const ChemistryState& start, const LocalQuery& q, double dt) override {
    if (!on_b_) return std::nullopt;
    ++counts_->estimates;
    return a_->advance(start, q, dt, nullptr);
  }
  std::string describe() const override { return "switching stand-in"; }

 private:
  std::unique_ptr<LocalModel> a_, b_;
  int switch_at_, evaluations_ = 0;
  bool on_b_ = false;
  std::array<bool, 2> answered_{};  // by a, by b: since the last plan or re-plan
  Counts* counts_;
};
}  // namespace

TEST_CASE("scenario: a local model that re-plans a step after its fixed point is solved again on the new model",
          "[scenario]") {
  const Parameters p = heart_rate_study(0.0);
  int switched_runs = 0;
  // Wherever the switch falls (an early iterate, the last Aitken update, the closing evaluation), every fixed point
  // is answered by one model, the step is planned once and re-planned once per fixed point, and every committed
  // step is a fixed point of the model that answered it: the network's TAWSS with the committed lumen law gives
  // back the committed N.
  for (int switch_at = 1; switch_at <= 12; ++switch_at) {
    INFO("switch at transient evaluation " << switch_at);
    SwitchingLocal::Counts counts;
    const ScenarioResult r = run_scenario(p, [&] { return std::make_unique<SwitchingLocal>(p, switch_at, &counts); }, nullptr);
    INFO(r.failure);
    REQUIRE(r.complete);
    bool switched = false;
    for (const auto& s : r.steps) {
      REQUIRE(s.converged);
      const SegmentStep& seg = s.segments.front();
      CHECK(seg.no_endothelial_ratio == Approx(endothelial_no_ratio(p, seg.tawss, r.tau_b, 0.0)).margin(2e-4));
      switched = switched || seg.local_source == LocalSource::Full;
    }
    CHECK(r.steps.front().segments.front().local_source == LocalSource::Table);  // k = 0: steady, never switched
    CHECK(counts.mixed == 0);
    CHECK(counts.plans == static_cast<int>(r.steps.size()) - 1);
    CHECK(counts.switches <= 1);
    CHECK(counts.replans == counts.plans + counts.switches);  // one more fixed point per switch
    if (!switched) continue;
    ++switched_runs;
    CHECK(r.steps.back().segments.front().local_source == LocalSource::Full);
    CHECK(counts.estimates > 0);  // the steps on the full model started from the estimates' fixed point
  }
  CHECK(switched_runs >= 10);
  // Local mode (TAWSS prescribed) has no fixed point: every step is planned and evaluated once, once more after the
  // re-plan that switches (at the second transient evaluation, step 2); no estimate is asked for.
  Parameters local = p;
  local.scenario.mode = ScenarioMode::Local;
  local.scenario.tawss_ratio_times = {0, 300};
  local.scenario.tawss_ratio_values = {1.0, 1.2};
  SwitchingLocal::Counts counts;
  const ScenarioResult r = run_scenario(local, [&] { return std::make_unique<SwitchingLocal>(local, 2, &counts); }, nullptr);
  REQUIRE(r.complete);
  REQUIRE(r.steps.size() > 3);
  CHECK(counts.plans == static_cast<int>(r.steps.size()) - 1);
  CHECK(counts.replans == counts.plans);
  CHECK(counts.switches == 1);
  CHECK(counts.mixed == 0);
  CHECK(counts.estimates == 0);
  CHECK(r.steps[1].segments.front().local_source == LocalSource::Table);
  CHECK(r.steps[2].segments.front().local_source == LocalSource::Full);  // the re-evaluation on the new model
  CHECK(r.steps.back().segments.front().local_source == LocalSource::Full);
}
