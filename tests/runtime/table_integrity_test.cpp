// Table integrity (common/table/table_io.h, docs/tables.md "Integrity"): the data checksum written by every writer
// and verified by every read, the parameter hash recomputed from the stored text, and the reader's checks of
// every shape, index and value before use. Each case edits a valid file with the HDF5 API; cases that test a
// value check recompute the checksum afterwards (a consistently crafted file), so the value check itself is
// what refuses it.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <vector>

#include "common/errors.h"
#include "common/h5.h"
#include "common/table/table_checksum.h"
#include "table_test_util.h"

using namespace vasotone;

namespace {

const std::vector<double> kIntegrityN = {0.0, 0.5, 1.0, 1.5, 2.0};
const std::vector<double> kIntegrityP = {60 * units::mmHg, 100 * units::mmHg, 140 * units::mmHg};

std::vector<double> integrity_weights() {
  std::vector<double> w(table::kTransientRates, 0.0);
  w[2] = 0.4;
  w[6] = 0.6;
  return w;
}

void write_string_attr(const h5::File& f, const char* name, const std::string& value) {
  if (f.has_attribute(name)) f.remove_attribute(name);
  f.write_attribute(name, value, h5::Charset::ascii);
}

// Overwrite element k of a dataset (converted from T to the dataset's type).
template <class T>
void poke(const h5::File& f, const char* name, hsize_t k, T value) {
  f.open(name).write_element(k, value);
}

struct Edited {
  std::string path;
  ~Edited() { std::remove(path.c_str()); }
};

// A valid synthetic table, edited by `edit`; the checksum is recomputed afterwards when `reseal`.
template <class Edit>
std::string edited(const std::string& name, Edit edit, bool reseal) {
  const std::string path = testing::temp_path(name);
  Parameters p;
  table::write_table(path, testing::synthetic_table(kIntegrityN, kIntegrityP, {{Pathology::Healthy, true}}, p,
                                                    integrity_weights()));
  const h5::File f = h5::File::open(path, h5::File::Mode::read_write, {});
  edit(f);
  if (reseal) write_string_attr(f, table::kChecksumAttribute, table::data_checksum(f));
  return path;
}

}  // namespace

TEST_CASE("Every table writer stores a data checksum that the reader verifies") {
  Parameters p;
  const Edited ok{edited(
      "ck_ok.h5", [](const h5::File&) {}, false)};
  const std::string sum = [&] {
    const h5::File f = h5::File::open(ok.path, h5::File::Mode::read, {});
    REQUIRE(f.has_attribute(table::kChecksumAttribute));
    return table::data_checksum(f);
  }();
  CHECK(sum.rfind("xxh64:", 0) == 0);
  CHECK(sum.size() == 6 + 16);
  CHECK_NOTHROW(table::read_table(ok.path, true));
  // One coefficient changed by one ulp (the silent corruption of issue 16): refused, naming the file.
  const Edited flipped{edited(
      "ck_flip.h5", [](const h5::File& h) { poke(h, "/surrogate/coefficients", 5, std::nextafter(1.0, 2.0)); }, false)};
  CHECK_THROWS_WITH(table::read_table(flipped.path, false),
                    Catch::Contains(flipped.path) && Catch::Contains("data checksum mismatch"));
  // A compressed field (checksummed as its stored chunks).
  const Edited field{edited(
      "ck_field.h5", [](const h5::File& h) { poke(h, "/points/c_no", 3, 0.5); }, false)};
  CHECK_THROWS_WITH(table::read_table(field.path, false), Catch::Contains("data checksum mismatch"));
  // Without the attribute (tables that predate it): accepted, in one place.
  const Edited legacy{edited(
      "ck_legacy.h5", [](const h5::File& h) { h.remove_attribute(table::kChecksumAttribute); }, false)};
  if (table::accept_table_without_checksum()) {
    CHECK_NOTHROW(table::read_table(legacy.path, false));
  } else {
    CHECK_THROWS_WITH(table::read_table(legacy.path, false), Catch::Contains("data_checksum missing"));
  }
}

TEST_CASE("A forged parameter hash is refused: it is recomputed from the stored parameter text") {
  Parameters other;
  other.media.elastin_shear_modulus *= 1.1;
  const std::string other_hash = table::parameter_hash(other);
  // The table claims another build's hash.
  const Edited forged{edited(
      "forged.h5", [&](const h5::File& h) { write_string_attr(h, "parameter_hash", other_hash); }, true)};
  CHECK_THROWS_WITH(table::read_table(forged.path, false), Catch::Contains("not the hash of /parameters/hashed"));
}

TEST_CASE("The table reader validates shapes, indices and values before use") {
  struct Case {
    const char* name;
    std::function<void(const h5::File&)> edit;
    const char* message;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases = {
      {"kink_start_negative", [](const h5::File& h) { poke(h, "/surrogate/kink_start", 1, -1000000); },
       "/surrogate/kink_start must be non-decreasing"},
      {"kink_start_first", [](const h5::File& h) { poke(h, "/surrogate/kink_start", 0, -5); },
       "/surrogate/kink_start must start at 0"},
      {"line_start_huge", [](const h5::File& h) { poke(h, "/surrogate/line_start", 3, 2000000000); }, "/surrogate/"},
      {"intima_out_of_range", [](const h5::File& h) { poke(h, "/mesh/intima_nodes", 1, 99); },
       "/mesh/intima_nodes: node index 99 out of range"},
      {"intima_negative", [](const h5::File& h) { poke(h, "/mesh/intima_nodes", 0, -7); },
       "/mesh/intima_nodes: node index -7"},
      {"transient_rows_huge", [](const h5::File& h) { poke(h, "/transient/rows", 2, 1 << 30); }, "/transient/rows"},
      {"structure", [](const h5::File& h) { poke(h, "/mesh/structure", 0, 5); }, "/mesh/structure"},
      {"structure_media", [](const h5::File& h) { poke(h, "/mesh/structure", 2, 0); }, "/mesh/structure"},
      {"tissue_tag", [](const h5::File& h) { poke(h, "/mesh/tissue", 0, 7); }, "/mesh/tissue: tag"},
      {"tissue_no_media", [](const h5::File& h) { poke(h, "/mesh/tissue", 0, 1); }, "has no media element"},
      {"nan_fit", [=](const h5::File& h) { poke(h, "/points/fit", 6, nan); }, "/points/fit: non-finite"},
      {"inf_media_mean", [=](const h5::File& h) { poke(h, "/points/no_media_mean", 4, inf); },
       "non-finite value at point 4"},
      {"nan_coefficients", [=](const h5::File& h) { poke(h, "/surrogate/coefficients", 2, nan); },
       "/surrogate/coefficients"},
      {"nan_nodes", [=](const h5::File& h) { poke(h, "/mesh/nodes", 1, nan); }, "/mesh/nodes"},
      {"nan_row_weights", [=](const h5::File& h) { poke(h, "/transient/row_weights", 9, nan); },
       "/transient/row_weights"},
      {"nan_lambda_a", [=](const h5::File& h) { poke(h, "/points/lambda_a", 0, nan); }, "/points/lambda_a"},
      {"done_value", [](const h5::File& h) { poke(h, "/points/done", 0, std::uint8_t(7)); }, "/points/done"},
      {"fit_c_zero", [](const h5::File& h) { poke(h, "/points/fit", 2, 0.0); }, "c <= 0"},
  };
  for (const auto& c : cases) {
    SECTION(c.name) {
      const Edited e{edited(std::string(c.name) + ".h5", c.edit, true)};
      CHECK_THROWS_WITH(table::read_table(e.path, true), Catch::Contains(e.path) && Catch::Contains(c.message));
    }
  }
  SECTION("read_point_field refuses non-finite fields") {
    const Edited e{edited(
        "field_nan.h5", [=](const h5::File& h) { poke(h, "/points/lambda_a", 0, nan); }, true)};
    CHECK_THROWS_WITH(table::read_point_field(e.path, "/points/lambda_a", 15, 1), Catch::Contains("non-finite"));
  }
}
