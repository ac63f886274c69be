// The composed table model (runtime/local/composite_local_model.h) and its hand-over policy
// (runtime/local/hand_over_policy.h): the rules of docs/tables.md section 7 on their own, and the composed model
// with a transient model whose indicator the test sets (the plug-in point of another transient model), on a
// synthetic table and a recognisable stand-in for the full model.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "runtime/local/composite_local_model.h"
#include "table_test_util.h"

using namespace vasotone;

namespace {
const std::vector<double> kN = {0.0, 0.5, 0.9, 1.0, 1.1, 1.25, 1.5, 2.0, 3.0};
const std::vector<double> kP = {60 * units::mmHg, 100 * units::mmHg, 140 * units::mmHg};
constexpr double kTol = 0.005;  // coupling.table_transient_tolerance (the default)

bool said(const std::vector<std::string>& notes, const std::string& part) {
  return std::any_of(notes.begin(), notes.end(), [&](const std::string& n) { return n.find(part) != std::string::npos; });
}

// The stand-in full model's state: a tag (no transient state of the tests starts with it), then the lambda_a field.
constexpr double kFullTag = -7.0;
ChemistryState full_state(double N, const std::vector<double>& lambda_a) {
  ChemistryState s;
  s.no_ratio = N;
  s.mean_pressure = kP[1];
  s.data = {kFullTag};
  s.data.insert(s.data.end(), lambda_a.begin(), lambda_a.end());
  return s;
}
bool is_full_state(const ChemistryState& s) { return !s.data.empty() && s.data[0] == kFullTag; }
std::vector<double> field_of(const ChemistryState& s) {
  return is_full_state(s) ? std::vector<double>(s.data.begin() + 1, s.data.end()) : std::vector<double>{};
}

struct NoIndicator final : TransientModel {
  std::string coverage_gap(int) const override { return {}; }
  bool has_indicator(int) const override { return false; }
  bool owns(const ChemistryState&) const override { return true; }
  std::vector<double> rest_state(int, const LocalQuery& q) const override { return {q.no_ratio}; }
  std::vector<double> state_for(const ChemistryState& o, int, const LocalQuery&) const override { return {o.no_ratio}; }
  double steady_no_ratio(const ChemistryState& s, int) const override { return s.no_ratio; }
  TransientStep advance(const std::vector<double>&, double, int, const LocalQuery&, double, bool) const override {
    return {};
  }
  std::string indicator_text(double x) const override { return "fake indicator " + note_number(x); }
};
}  // namespace

TEST_CASE("Hand-over policy: switch in above the tolerance, decisions kept per start state") {
  std::vector<std::string> notes;
  ModelNotes sink([&](const std::string& s) { notes.push_back(s); });
  HandOverPolicy policy(kTol, sink);
  const NoIndicator model;
  CHECK(policy.enabled(true, true));
  CHECK_FALSE(policy.enabled(false, true));  // no indicator: never hands over
  CHECK_FALSE(policy.enabled(true, false));  // no full model (or --fallback=error)
  std::vector<std::string> quiet;
  ModelNotes quiet_sink([&](const std::string& s) { quiet.push_back(s); });
  CHECK_FALSE(HandOverPolicy(1.0, quiet_sink).enabled(true, true));  // tolerance >= 1: switched off

  ChemistryState start;
  start.no_ratio = 1.0;
  start.mean_pressure = kP[1];
  start.data = {1.0};
  HandOverPolicy::Decision& d = policy.decision_for(start);
  CHECK_FALSE(policy.switch_in(d, kTol, model));  // at the tolerance: stays
  CHECK_FALSE(d.full);
  CHECK(notes.empty());
  CHECK(policy.switch_in(d, 1.01 * kTol, model));
  CHECK(d.full);
  REQUIRE(notes.size() == 1);
  CHECK(notes[0].find("fake indicator 0.00505") != std::string::npos);
  CHECK(notes[0].find("coupling.table_transient_tolerance = 0.005") != std::string::npos);
  // The same start (another Aitken iterate of the step): the decision sticks.
  CHECK(policy.decision_for(start).full);
  // Another start (the next slow step): judged afresh.
  ChemistryState next = start;
  next.data = {1.1};
  CHECK_FALSE(policy.decision_for(next).full);
  CHECK_FALSE(policy.decision_for(next).judged);
}

TEST_CASE("Hand-over policy: a full-model start stays until settled, with hysteresis") {
  std::vector<std::string> notes;
  ModelNotes sink([&](const std::string& s) { notes.push_back(s); });
  HandOverPolicy policy(kTol, sink);
  const double dt = 60.0;
  auto judge = [&](const ChemistryState& s, double departure, double ros_mismatch) {
    HandOverPolicy::Decision& d = policy.decision_for(s);
    policy.judge_full_start(d, s, {true, departure, ros_mismatch, field_of(s)}, dt);
    CHECK(d.judged);
    return d.full;
  };
  // Departure above half the tolerance: stays (even within the tolerance: hysteresis).
  CHECK(judge(full_state(1.0, {0.80}), 0.6 * kTol, 0.0));
  CHECK(field_of(policy.decision_for(full_state(1.0, {0.80})).full_start) == std::vector<double>{0.80});
  // Within half the tolerance but the ROS not yet at the tabulated steady value: stays.
  CHECK(judge(full_state(1.01, {0.81}), 0.4 * kTol, 0.6 * kTol));
  // Field still moving (0.01 per minute > a tenth of the tolerance), departure within half, ROS within half: back.
  CHECK_FALSE(judge(full_state(1.02, {0.82}), 0.4 * kTol, 0.4 * kTol));
  CHECK(said(notes, "back on the table"));
  // After the hand-back no previous field: the stopped-field rule needs a full start judged to stay first.
  CHECK(judge(full_state(1.03, {0.82}), 0.9 * kTol, 0.0));
  // The field stopped moving (change 1e-4 per minute <= 0.1 tol) while within the tolerance: back, though the
  // departure is above half the tolerance (the table's own interpolation error).
  CHECK_FALSE(judge(full_state(1.04, {0.8201}), 0.9 * kTol, 0.0));
  // Again no previous field after that hand-back: stays; then stopped but departing more than the tolerance: stays.
  CHECK(judge(full_state(1.05, {0.8201}), 0.9 * kTol, 0.0));
  CHECK(judge(full_state(1.06, {0.8201}), 1.1 * kTol, 0.0));
  // A judged start is not judged again (another iterate of the same step).
  HandOverPolicy::Decision& d = policy.decision_for(full_state(1.06, {0.8201}));
  policy.judge_full_start(d, full_state(1.06, {0.8201}), {true, 0.0, 0.0, {0.8201}}, dt);
  CHECK(d.full);
  // A state without its lambda_a field: mapped back at once, said.
  HandOverPolicy::Decision& e = policy.decision_for(full_state(1.08, {}));
  policy.judge_full_start(e, full_state(1.08, {}), {false, 0.0, 0.0}, dt);
  CHECK_FALSE(e.full);
  CHECK(said(notes, "without its lambda_a field"));
}

namespace {
// A transient model whose answer is N itself (the state jumps to the end-of-step N) and whose indicator the test
// sets; counts its steps.
struct Control {
  double indicator = 0;
  int transient_steps = 0;
  double full_ros = 1.0;           // media-mean ROS of the full model's states
  std::vector<double> full_starts; // N of the full model's steady states (the starts it was handed)
  int full_advances = 0;
};

struct SetIndicator final : TransientModel {
  Control* c;
  explicit SetIndicator(Control* control) : c(control) {}
  std::string coverage_gap(int) const override { return {}; }
  bool has_indicator(int) const override { return true; }
  bool owns(const ChemistryState& s) const override { return !is_full_state(s) && s.data.size() == 1; }
  std::vector<double> rest_state(int, const LocalQuery& q) const override { return {q.no_ratio}; }
  std::vector<double> state_for(const ChemistryState& o, int, const LocalQuery&) const override {
    return {o.media.no_ratio};
  }
  double steady_no_ratio(const ChemistryState& s, int) const override { return s.data.at(0); }
  TransientStep advance(const std::vector<double>&, double, int, const LocalQuery& q, double,
                        bool with_indicator) const override {
    ++c->transient_steps;
    TransientStep t;
    t.response.surrogate = Surrogate::table4_basal();
    t.response.media.no_ratio = q.no_ratio;
    t.response.source = LocalSource::Table;
    t.state = {q.no_ratio};
    t.indicator = with_indicator ? c->indicator : 0.0;
    return t;
  }
  std::string indicator_text(double x) const override { return "fake indicator " + note_number(x); }
};

struct FakeFull final : LocalModel {
  Control* c;
  explicit FakeFull(Control* control) : c(control) {}
  LocalResponse steady(const LocalQuery&) override {
    LocalResponse r;
    r.source = LocalSource::Full;
    return r;
  }
  ChemistryState steady_state(const LocalQuery& q) override {
    c->full_starts.push_back(q.no_ratio);
    ChemistryState s = full_state(q.no_ratio, {0.8});
    s.media.no_ratio = 1.0;
    s.media.ros_ratio = c->full_ros;
    return s;
  }
  LocalResponse advance(const ChemistryState& start, const LocalQuery& q, double, ChemistryState* end) override {
    ++c->full_advances;
    if (end) {
      // The field moves by 0.02 per step: the stopped-field rule does not apply.
      const std::vector<double> field = field_of(start);
      *end = full_state(q.no_ratio, {field.empty() ? 0.8 : field[0] + 0.02});
      end->media.no_ratio = 1.0;  // the table's N = 1: its ROS there is 1 (SyntheticTruth)
      end->media.ros_ratio = c->full_ros;
    }
    return steady(q);
  }
  bool owns(const ChemistryState& s) const override { return is_full_state(s); }
  std::vector<double> active_stretch(const ChemistryState& s) const override { return field_of(s); }
  std::string describe() const override { return "fake full"; }
};

struct Fixture {
  Parameters p;
  std::string path = testing::temp_path("composite.h5");
  Control control;
  std::vector<std::string> notes;
  Fixture() {
    std::vector<double> w(table::kTransientRates, 0.0);  // one lag
    w[2] = 1.0;
    table::write_table(path, testing::synthetic_table(kN, kP, {{Pathology::Healthy, true}}, p, w));
  }
  ~Fixture() { std::remove(path.c_str()); }
  std::unique_ptr<CompositeLocalModel> model(const Parameters& q, Fallback fallback = Fallback::Full) {
    LocalModelOptions o;
    o.table_path = path;
    o.fallback = fallback;
    o.full_factory = [this](const Parameters&) { return std::make_unique<FakeFull>(&control); };
    o.notify = [this](const std::string& s) { notes.push_back(s); };
    return std::make_unique<CompositeLocalModel>(
        q, o, [this](const TableSteadyModel&) { return std::make_unique<SetIndicator>(&control); });
  }
};
}  // namespace

TEST_CASE("Composite model: switch in after the fixed point, stay with the transient model's estimate, hand back") {
  Fixture F;
  auto m = F.model(F.p);
  const double dt = 60.0, pm = kP[1];
  const ChemistryState s0 = m->steady_state({1.0, pm, Pathology::Healthy});
  CHECK_FALSE(is_full_state(s0));
  CHECK(s0.data == std::vector<double>{1.0});  // the transient model's rest state
  // Indicator within the tolerance: the transient model answers; no estimate is offered for a cheap step.
  ChemistryState s1;
  CHECK(m->advance(s0, {1.1, pm, Pathology::Healthy}, dt, &s1).source == LocalSource::Table);
  CHECK_FALSE(is_full_state(s1));
  CHECK(s1.data == std::vector<double>{1.1});
  CHECK_FALSE(m->advance_estimate(s1, {1.2, pm, Pathology::Healthy}, dt).has_value());
  CHECK_FALSE(m->plan_step(s1, {1.2, pm, Pathology::Healthy}, dt).estimate);
  CHECK_FALSE(m->replan(s0, {1.1, pm, Pathology::Healthy}, dt));  // the accepted step s0 -> s1 within the tolerance
  CHECK(F.control.full_advances == 0);
  // Indicator above: the iterates of the step's fixed point still go to the transient model (the plan), then the
  // re-plan after it moves the step to the full model, from its steady state at the transient state's steady N.
  F.control.indicator = 2 * kTol;
  F.control.full_ros = 1.5;  // far from the table's steady ROS: the full model's states do not settle
  const LocalQuery q2{1.2, pm, Pathology::Healthy};
  CHECK_FALSE(m->plan_step(s1, q2, dt).estimate);
  CHECK(m->advance(s1, q2, dt, nullptr).source == LocalSource::Table);
  CHECK(F.control.full_starts.empty());
  const int measured = F.control.transient_steps;
  CHECK(m->replan(s1, q2, dt));
  CHECK(F.control.transient_steps == measured);  // judged by the indicator of the accepted evaluation at q2
  REQUIRE(F.control.full_starts == std::vector<double>{1.1});
  CHECK(said(F.notes, "the tone is switching (fake indicator 0.01"));
  ChemistryState s2;
  CHECK(m->advance(s1, q2, dt, &s2).source == LocalSource::Full);
  CHECK(is_full_state(s2));
  // Another iterate of the same step, now with a quiet indicator: the decision sticks; no second switch.
  F.control.indicator = 0;
  CHECK(m->advance(s1, {1.19, pm, Pathology::Healthy}, dt, nullptr).source == LocalSource::Full);
  CHECK_FALSE(m->replan(s1, {1.19, pm, Pathology::Healthy}, dt));
  // The next step stays on the full model (its plan offers an estimate); the estimate is the transient model's answer.
  CHECK(m->plan_step(s2, {1.3, pm, Pathology::Healthy}, dt).estimate);
  const int steps_before = F.control.transient_steps;
  const auto estimate = m->advance_estimate(s2, {1.3, pm, Pathology::Healthy}, dt);
  REQUIRE(estimate.has_value());
  CHECK(estimate->source == LocalSource::Table);
  CHECK(estimate->media.no_ratio == 1.3);
  CHECK(F.control.transient_steps == steps_before + 1);
  F.control.full_ros = 1.0;  // from now on the full model's states sit on the table's steady ROS
  ChemistryState s3;
  CHECK(m->advance(s2, {1.3, pm, Pathology::Healthy}, dt, &s3).source == LocalSource::Full);
  CHECK_FALSE(said(F.notes, "back on the table"));
  // s3 has settled: back on the transient model (mapped by its media-mean NO), no estimate.
  CHECK_FALSE(m->plan_step(s3, {1.3, pm, Pathology::Healthy}, dt).estimate);
  CHECK_FALSE(m->advance_estimate(s3, {1.3, pm, Pathology::Healthy}, dt).has_value());
  CHECK(said(F.notes, "back on the table"));
  ChemistryState s4;
  CHECK(m->advance(s3, {1.3, pm, Pathology::Healthy}, dt, &s4).source == LocalSource::Table);
  CHECK(said(F.notes, "mapped onto the table by its media-mean NO"));
  CHECK_FALSE(is_full_state(s4));
  CHECK(s4.data == std::vector<double>{1.3});
}

TEST_CASE("Composite model: tolerance >= 1 or --fallback=error never hands over") {
  Fixture F;
  Parameters off = F.p;
  off.coupling.table_transient_tolerance = 1.0;
  auto m = F.model(off);
  F.control.indicator = std::numeric_limits<double>::infinity();  // e.g. far outside a training envelope
  const ChemistryState s0 = m->steady_state({1.0, kP[1], Pathology::Healthy});
  CHECK(m->advance(s0, {1.5, kP[1], Pathology::Healthy}, 60.0, nullptr).source == LocalSource::Table);
  CHECK(F.control.full_advances == 0);
  // --fallback=error: never the full model; a step the transient model cannot vouch for (indicator beyond the
  // tolerance) is refused, one within it answered by the transient model.
  auto strict = F.model(F.p, Fallback::Error);
  CHECK_THROWS_WITH(strict->advance(s0, {1.5, kP[1], Pathology::Healthy}, 60.0, nullptr),
                    Catch::Contains("cannot vouch for") && Catch::Contains("fake indicator") &&
                        Catch::Contains("--fallback=error forbids the full model"));
  F.control.indicator = 0.5 * F.p.coupling.table_transient_tolerance;
  auto strict2 = F.model(F.p, Fallback::Error);
  CHECK(strict2->advance(s0, {1.5, kP[1], Pathology::Healthy}, 60.0, nullptr).source == LocalSource::Table);
  CHECK(F.control.full_advances == 0);
  F.control.indicator = std::numeric_limits<double>::infinity();
  CHECK_FALSE(strict2->replan(s0, {1.5, kP[1], Pathology::Healthy}, 60.0));
  CHECK_FALSE(m->replan(s0, {1.5, kP[1], Pathology::Healthy}, 60.0));
  // The same step with the default tolerance and fallback is handed over by the re-plan after its fixed point.
  auto on = F.model(F.p);
  CHECK(on->advance(s0, {1.5, kP[1], Pathology::Healthy}, 60.0, nullptr).source == LocalSource::Table);
  CHECK(on->replan(s0, {1.5, kP[1], Pathology::Healthy}, 60.0));
  CHECK(on->advance(s0, {1.5, kP[1], Pathology::Healthy}, 60.0, nullptr).source == LocalSource::Full);
  CHECK(F.control.full_advances == 1);
}
