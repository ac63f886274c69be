// The table builder (offline/tables/builder.h) with a cheap stand-in point solver: checkpoints and
// resume (also after a torn record), the final file only when complete, shards + merge equal to one
// build, refusal of foreign checkpoints and of merging different builds.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "common/errors.h"
#include "offline/tables/checkpoint.h"
#include "offline/tables/surrogate_grid.h"
#include "table_test_support.h"

using namespace vasotone;
namespace fs = std::filesystem;

namespace {
table::Grid small_grid() {
  table::Grid g;
  g.no_ratio = {0.5, 0.9, 1.0, 1.2, 2.0};
  g.mean_pressure = {80 * units::mmHg, 120 * units::mmHg};
  g.variants = {{Pathology::Healthy, true}, {Pathology::Calcified, true}};
  return g;
}
offline::BuildOptions options(const std::string& out) {
  offline::BuildOptions o;
  o.out = out;
  o.progress_interval = 0;
  return o;
}
offline::CheckpointLayout layout_for(const Parameters& p, const table::Grid& g) {
  const table::TableMesh M = offline::table_mesh(p, g);
  offline::CheckpointLayout L;
  L.n_nodes = M.num_nodes();
  L.n_elements = M.num_elements();
  L.n_sweep = p.sweep.steps + 1;
  L.key = offline::checkpoint_key(table::hashed_canonical(p), g, L.n_nodes, L.n_elements, L.n_sweep);
  return L;
}
void merge_with_refine(const std::string& out, const std::vector<std::string>& in) {
  table::merge_tables(out, in, [](table::TableData& t) { offline::refine_surrogate_lines(t); });
}
}  // namespace

TEST_CASE("builder: an interrupted build resumes from its checkpoint and ends with the same table") {
  const Parameters p = testing::coarse_parameters();
  const table::Grid g = small_grid();
  const std::string dir = testing::temp_dir("resume");
  auto comm = offline::serial_communicator();
  const std::string ref = dir + "/ref.h5", out = dir + "/out.h5";
  const auto S0 = offline::build_table(p, g, testing::stand_in_point, options(ref), *comm);
  CHECK(S0.complete);
  CHECK(S0.computed == g.num_points());
  CHECK(!testing::exists(ref + ".ckpt.0"));  // checkpoints are removed after success

  // A solver that dies after 7 points (as a kill would, minus the torn record: see the next case).
  int calls = 0;
  auto dying = [&](const Parameters& vp, const offline::PointSpec& s) {
    if (++calls > 7) throw SolverError("simulated crash");
    return testing::stand_in_point(vp, s);
  };
  CHECK_THROWS_AS(offline::build_table(p, g, dying, options(out), *comm), SolverError);
  CHECK(!testing::exists(out));  // no file under the final name
  CHECK(offline::checkpoint_record_count(out + ".ckpt.0", layout_for(p, g)) == 7);
  const auto S1 = offline::build_table(p, g, testing::stand_in_point, options(out), *comm);
  CHECK(S1.resumed == 7);
  CHECK(S1.computed == g.num_points() - 7);
  const std::string diff = testing::tables_differ(table::read_table(ref), table::read_table(out));
  INFO(diff);
  CHECK(diff.empty());
  fs::remove_all(dir);
}

TEST_CASE("builder: a torn last record is dropped and recomputed, a foreign checkpoint is refused") {
  const Parameters p = testing::coarse_parameters();
  const table::Grid g = small_grid();
  const std::string dir = testing::temp_dir("torn");
  auto comm = offline::serial_communicator();
  const std::string ref = dir + "/ref.h5", out = dir + "/out.h5";
  offline::build_table(p, g, testing::stand_in_point, options(ref), *comm);
  int calls = 0;
  auto dying = [&](const Parameters& vp, const offline::PointSpec& s) {
    if (++calls > 5) throw SolverError("simulated crash");
    return testing::stand_in_point(vp, s);
  };
  CHECK_THROWS(offline::build_table(p, g, dying, options(out), *comm));
  const std::string ck = out + ".ckpt.0";
  const auto L = layout_for(p, g);
  fs::resize_file(ck, fs::file_size(ck) - L.record_bytes() / 3);  // cut the 5th record
  CHECK(offline::checkpoint_record_count(ck, L) == 4);
  CHECK(offline::read_checkpoint(ck, L).size() == 4);
  // flip a byte inside record 3: records from there on are not trusted
  {
    std::fstream f(ck, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(L.header_bytes() + 2 * L.record_bytes() + 100));
    f.put('\x5a');
  }
  CHECK(offline::read_checkpoint(ck, L).size() == 2);
  const auto S = offline::build_table(p, g, testing::stand_in_point, options(out), *comm);
  CHECK(S.resumed == 2);
  CHECK(testing::tables_differ(table::read_table(ref), table::read_table(out)).empty());

  // A checkpoint of another grid under the same output name: refused, with the way out.
  table::Grid other = g;
  other.no_ratio.push_back(3.0);
  calls = 0;
  CHECK_THROWS(offline::build_table(p, other, dying, options(dir + "/x.h5"), *comm));
  CHECK_THROWS_WITH(offline::build_table(p, g, testing::stand_in_point, options(dir + "/x.h5"), *comm),
                    Catch::Contains("another build") && Catch::Contains("--fresh"));
  auto fresh = options(dir + "/x.h5");
  fresh.fresh = true;
  CHECK(offline::build_table(p, g, testing::stand_in_point, fresh, *comm).complete);
  fs::remove_all(dir);
}

TEST_CASE("builder: shards K/N merged equal one build, merging different builds is refused") {
  const Parameters p = testing::coarse_parameters();
  const table::Grid g = small_grid();
  const std::string dir = testing::temp_dir("shards");
  auto comm = offline::serial_communicator();
  const std::string ref = dir + "/ref.h5";
  offline::build_table(p, g, testing::stand_in_point, options(ref), *comm);
  std::vector<std::string> shards;
  for (int k = 0; k < 3; ++k) {
    auto o = options(dir + "/shard" + std::to_string(k) + ".h5");
    o.shard = k;
    o.shards = 3;
    const auto S = offline::build_table(p, g, testing::stand_in_point, o, *comm);
    CHECK(!S.complete);
    const auto t = table::read_table(o.out, false);
    CHECK(t.shard == std::to_string(k) + "/3");
    CHECK(!t.complete());
    shards.push_back(o.out);
  }
  CHECK(offline::parse_shard("2/3") == std::make_pair(2, 3));
  CHECK_THROWS_AS(offline::parse_shard("3/3"), InputError);
  CHECK_THROWS_AS(offline::parse_shard("1-3"), InputError);
  // Two shards only: still incomplete, no surrogate lines.
  merge_with_refine(dir + "/two.h5", {shards[0], shards[2]});
  CHECK(!table::read_table(dir + "/two.h5", false).complete());
  merge_with_refine(dir + "/all.h5", {dir + "/two.h5", shards[1]});
  const std::string diff = testing::tables_differ(table::read_table(ref), table::read_table(dir + "/all.h5"));
  INFO(diff);
  CHECK(diff.empty());
  // Overlapping inputs that agree are fine; a table of other parameters is refused.
  CHECK_NOTHROW(merge_with_refine(dir + "/again.h5", {dir + "/all.h5", shards[0]}));
  Parameters q = p;
  q.tone.k_lambda = 90;
  auto o = options(dir + "/other.h5");
  offline::build_table(q, g, testing::stand_in_point, o, *comm);
  CHECK_THROWS_WITH(merge_with_refine(dir + "/bad.h5", {ref, o.out}), Catch::Contains("different parameters"));
  CHECK(!testing::exists(dir + "/bad.h5"));
  fs::remove_all(dir);
}

TEST_CASE("builder: regulated_step_responses = false fits the step responses of the unregulated variants only") {
  const Parameters p = testing::coarse_parameters();
  table::Grid g = small_grid();
  g.variants.push_back({Pathology::Healthy, false});
  const std::string dir = testing::temp_dir("no-regulated-steps");
  auto comm = offline::serial_communicator();
  std::vector<offline::PointSpec> asked;
  auto recording = [&](const Parameters& vp, const offline::PointSpec& s) {
    asked.push_back(s);
    return testing::stand_in_point(vp, s);
  };
  offline::BuildOptions all = options(dir + "/all.h5"), some = options(dir + "/some.h5");
  some.regulated_step_responses = false;
  offline::build_table(p, g, recording, all, *comm);
  int with_all = 0;
  for (const auto& s : asked) with_all += s.transient ? 1 : 0;
  CHECK(with_all == 2 * 3 * 2);  // N = 1 and 1.2 on every (variant, p_mean) line
  asked.clear();
  offline::build_table(p, g, recording, some, *comm);
  int with_some = 0;
  for (const auto& s : asked) {
    with_some += s.transient ? 1 : 0;
    if (s.transient) CHECK_FALSE(s.variant.regulation);
  }
  CHECK(with_some == 2 * 2);  // the unregulated variant's two lines only
}
