// The table LocalModel (runtime/local/local_model.h): responses from a table file, the transient lag filter,
// and every refusal / fallback path: truncated file, wrong schema version, missing dataset,
// incomplete table, parameter-hash mismatch, variant / N / p_mean outside the table.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

#include "common/errors.h"
#include "common/h5.h"
#include "runtime/local/local_model_table.h"
#include "table_test_util.h"

using namespace vasotone;

namespace {
const std::vector<double> kN = {0.0, 0.25, 0.5, 0.75, 0.9, 1.0, 1.1, 1.25, 1.5, 2.0, 3.0, 5.0};
const std::vector<double> kP = {60 * units::mmHg, 100 * units::mmHg, 140 * units::mmHg};

// A stand-in for the full FE model: recognisable answers and states, counts its calls.
constexpr double kFullTag = -7.0;
struct FakeFull final : LocalModel {
  int* calls;
  explicit FakeFull(int* c) : calls(c) {}
  LocalResponse steady(const LocalQuery&) override {
    ++*calls;
    LocalResponse r;
    r.surrogate = Surrogate::table4_basal();
    r.source = LocalSource::Full;
    return r;
  }
  ChemistryState steady_state(const LocalQuery& q) override {
    ++*calls;
    ChemistryState s;
    s.no_ratio = q.no_ratio;
    s.media.no_ratio = 1.0;
    s.data = {kFullTag};
    return s;
  }
  bool owns(const ChemistryState& s) const override { return s.data == std::vector<double>{kFullTag}; }
  LocalResponse advance(const ChemistryState&, const LocalQuery& q, double, ChemistryState* end) override {
    if (end) *end = steady_state(q);
    return steady(q);
  }
  std::string describe() const override { return "fake full"; }
};

std::vector<double> weights() {  // a normalised two-lag response
  std::vector<double> w(table::kTransientRates, 0.0);
  w[2] = 0.3;
  w[5] = 0.7;
  return w;
}

struct Fixture {
  Parameters p;
  std::string path = testing::temp_path("table.h5");
  int full_calls = 0;
  std::vector<std::string> notes;
  Fixture() { table::write_table(path, testing::synthetic_table(kN, kP, {{Pathology::Healthy, true}}, p, weights())); }
  ~Fixture() { std::remove(path.c_str()); }
  LocalModelOptions options(Fallback f = Fallback::Full, bool with_full = true) {
    LocalModelOptions o;
    o.table_path = path;
    o.fallback = f;
    if (with_full) o.full_factory = [this](const Parameters&) { return std::make_unique<FakeFull>(&full_calls); };
    o.notify = [this](const std::string& s) { notes.push_back(s); };
    return o;
  }
};
}  // namespace

TEST_CASE("Table model: steady responses equal the tabulated truth at nodes, source 'table'") {
  Fixture F;
  auto m = make_table_local_model(F.p, F.options());
  const testing::SyntheticTruth T;
  for (double N : {0.5, 1.0, 2.0}) {
    const LocalResponse r = m->steady({N, kP[1], Pathology::Healthy});
    CHECK(r.source == LocalSource::Table);
    CHECK(r.surrogate.coefficients.a == Approx(T.a(N, kP[1])).epsilon(1e-12));
    CHECK(r.surrogate.coefficients.b == Approx(T.b(N, kP[1])).epsilon(1e-12));
    CHECK(r.surrogate.coefficients.c == Approx(T.b(N, kP[1]) / T.s(N, kP[1])).epsilon(1e-12));
    CHECK(r.surrogate.coefficients.d == Approx(T.d(N, kP[1])).epsilon(1e-12));
    CHECK(r.media.no_ratio == Approx(T.no_mean(N, kP[1])).epsilon(1e-12));
    CHECK(r.unloaded_radius == Approx(std::sqrt(T.unloaded_area(N, 0) / units::pi)).epsilon(1e-12));
    CHECK(r.max_pressure == Approx(250 * units::mmHg));
  }
  CHECK(F.full_calls == 0);
  CHECK(F.notes.empty());
}

TEST_CASE("Table model: the lag filter relaxes to the steady state with the fitted step response") {
  Fixture F;
  auto m = make_table_local_model(F.p, F.options());
  const double p = kP[1];
  ChemistryState s = m->steady_state({1.0, p, Pathology::Healthy});
  // Constant N from the steady state: nothing moves.
  ChemistryState e;
  LocalResponse r = m->advance(s, {1.0, p, Pathology::Healthy}, 60.0, &e);
  CHECK(r.surrogate.coefficients.a == Approx(m->steady({1.0, p, Pathology::Healthy}).surrogate.coefficients.a).epsilon(1e-14));
  // Step to N = 2 held (ramp over a tiny first step): N_eff follows 1 + sum w_k (1 - exp(-r_k t)).
  const auto& rates = table::transient_rates();
  const auto w = weights();
  ChemistryState cur = s;
  cur.no_ratio = 2.0;  // the ramp starts at 2: a step at t = 0
  double t = 0;
  for (int k = 0; k < 10; ++k) {
    ChemistryState next;
    r = m->advance(cur, {2.0, p, Pathology::Healthy}, 60.0, &next);
    t += 60.0;
    double n_eff = 1.0;
    for (int j = 0; j < table::kTransientRates; ++j) n_eff += w[j] * (1.0 - std::exp(-rates[j] * t));
    const LocalResponse expect = m->steady({n_eff, p, Pathology::Healthy});
    CHECK(r.surrogate.coefficients.a == Approx(expect.surrogate.coefficients.a).epsilon(1e-12));
    CHECK(next.data.size() == static_cast<std::size_t>(table::kTransientRates));  // the lag model's state
    cur = next;
  }
  CHECK(F.full_calls == 0);
}

TEST_CASE("Table model: queries outside the axes or variants fall back to the full model, said once") {
  Fixture F;
  auto m = make_table_local_model(F.p, F.options());
  CHECK(m->steady({6.0, kP[1], Pathology::Healthy}).source == LocalSource::Full);
  CHECK(m->steady({7.0, kP[1], Pathology::Healthy}).source == LocalSource::Full);
  REQUIRE(F.notes.size() == 1);
  CHECK(F.notes[0].find("outside the table's no_ratio axis") != std::string::npos);
  CHECK(m->steady({1.0, 300 * units::mmHg, Pathology::Healthy}).source == LocalSource::Full);
  CHECK(m->steady({1.0, kP[1], Pathology::Calcified}).source == LocalSource::Full);
  CHECK(F.notes.size() == 3);
  CHECK(F.notes[1].find("mean_pressure axis") != std::string::npos);
  CHECK(F.notes[2].find("calcified is not in table") != std::string::npos);
  // Back inside: the table answers again.
  CHECK(m->steady({1.0, kP[1], Pathology::Healthy}).source == LocalSource::Table);
  // Tone regulation off is another variant.
  Parameters q = F.p;
  q.tone.regulation = false;
  auto m2 = make_table_local_model(q, F.options());
  CHECK(m2->steady({1.0, kP[1], Pathology::Healthy}).source == LocalSource::Full);
  // --fallback=error refuses instead, naming the reason.
  auto m3 = make_table_local_model(F.p, F.options(Fallback::Error));
  CHECK_THROWS_WITH(m3->steady({6.0, kP[1], Pathology::Healthy}), Catch::Contains("outside") && Catch::Contains("--fallback=error"));
}

TEST_CASE("Table model: a table built with other parameters is never used silently") {
  Fixture F;
  Parameters other = F.p;
  other.media.smc_stiffness *= 1.01;
  auto m = make_table_local_model(other, F.options());
  CHECK(m->steady({1.0, kP[1], Pathology::Healthy}).source == LocalSource::Full);
  REQUIRE(F.notes.size() == 1);
  CHECK(F.notes[0].find("other parameters") != std::string::npos);
  CHECK(F.notes[0].find("media.") != std::string::npos);  // names the differing key
  CHECK_THROWS_WITH(make_table_local_model(other, F.options(Fallback::Error)), Catch::Contains("other parameters"));
  CHECK_THROWS_AS(make_table_local_model(other, F.options(Fallback::Full, false)), InputError);
  // Keys outside the hashed sections (global model, endothelium incl. alpha_dys) do not matter.
  Parameters global = F.p;
  global.heart.rate *= 2;
  global.endothelium.alpha_dys = 0.9;
  global.coupling.tolerance = 1e-4;
  auto g = make_table_local_model(global, F.options(Fallback::Error));
  CHECK(g->steady({1.0, kP[1], Pathology::Healthy}).source == LocalSource::Table);
}

TEST_CASE("Table files: truncated, wrong schema version, missing dataset, incomplete: clear errors") {
  Fixture F;
  Parameters p;
  auto expect_error = [&](const std::string& path, const std::string& what, bool reader_fails = true) {
    LocalModelOptions o = F.options(Fallback::Error);
    o.table_path = path;
    CHECK_THROWS_WITH(make_table_local_model(p, o), Catch::Contains(what));
    if (reader_fails) CHECK_THROWS_WITH(table::read_table(path, false), Catch::Contains(what));
    // With a full model the table model says why once and answers from the full model.
    o = F.options(Fallback::Full);
    o.table_path = path;
    F.notes.clear();
    auto m = make_table_local_model(p, o);
    CHECK(m->steady({1.0, kP[1], Pathology::Healthy}).source == LocalSource::Full);
    REQUIRE(F.notes.size() == 1);
    CHECK(F.notes[0].find(what) != std::string::npos);
  };
  // Truncated: the first half of a valid file.
  const std::string trunc = testing::temp_path("trunc.h5");
  {
    std::ifstream in(F.path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(trunc, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  expect_error(trunc, "truncated");
  // Wrong schema version, missing dataset: edit a copy with the HDF5 API.
  auto edited = [&](const std::string& name, auto edit) {
    const std::string path = testing::temp_path(name);
    table::write_table(path, testing::synthetic_table(kN, kP, {{Pathology::Healthy, true}}, p, weights()));
    edit(h5::File::open(path, h5::File::Mode::read_write, {}));
    return path;
  };
  const std::string schema = edited("schema.h5", [](const h5::File& f) {
    f.remove_attribute("schema_version");
    f.write_attribute("schema_version", std::int64_t{table::kSchemaVersion + 1});
  });
  expect_error(schema, "schema version " + std::to_string(table::kSchemaVersion + 1));
  const std::string missing = edited("missing.h5", [](const h5::File& f) { f.remove("/points/fit"); });
  expect_error(missing, "/points/fit missing");
  // Incomplete: a table with a point not done (e.g. one shard).
  const std::string partial = testing::temp_path("partial.h5");
  auto t = testing::synthetic_table(kN, kP, {{Pathology::Healthy, true}}, p, weights());
  t.done[3] = 0;
  t.shard = "1/2";
  table::write_table(partial, t);
  expect_error(partial, "incomplete", false);  // readable (tables info, merge), but not for queries
  CHECK(table::read_table(partial, false).points_done() == t.grid.num_points() - 1);
  expect_error(testing::temp_path("does-not-exist.h5"), "no such file");
  for (const auto& s : {trunc, schema, missing, partial}) std::remove(s.c_str());
}

TEST_CASE("Table files round-trip exactly through HDF5") {
  Parameters p;
  const std::string path = testing::temp_path("roundtrip.h5");
  const auto t = testing::synthetic_table(kN, kP, {{Pathology::Healthy, true}, {Pathology::Calcified, false}}, p, weights());
  table::write_table(path, t);
  const auto r = table::read_table(path, true);
  std::remove(path.c_str());
  CHECK(r.grid.canonical() == t.grid.canonical());
  CHECK(r.parameter_hash == t.parameter_hash);
  CHECK(r.mesh.nodes == t.mesh.nodes);
  CHECK(r.mesh.elements == t.mesh.elements);
  CHECK(r.mesh.tissue == t.mesh.tissue);
  REQUIRE(r.points.size() == t.points.size());
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    CHECK(t.points[i].fit.to_array() == r.points[i].fit.to_array());
    CHECK(r.points[i].c_no == t.points[i].c_no);
    CHECK(r.points[i].sweep_area == t.points[i].sweep_area);
    CHECK(r.points[i].has_transient == t.points[i].has_transient);
    CHECK(std::equal(t.points[i].transient_weights, t.points[i].transient_weights + table::kTransientRates,
                     r.points[i].transient_weights));
  }
}
