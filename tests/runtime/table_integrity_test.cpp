// Table integrity (common/table_io.h, docs/tables.md "Integrity"): the data checksum written by every writer
// and verified by every read, the parameter hash recomputed from the stored text, and the reader's checks of
// every shape, index and value before use. Each case edits a valid file with the HDF5 API; cases that test a
// value check recompute the checksum afterwards (a consistently crafted file), so the value check itself is
// what refuses it.
#include <catch2/catch.hpp>

#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <vector>

#include "common/errors.h"
#include "common/table_checksum.h"
#include "table_test_util.h"

using namespace vasotone;

namespace {

const std::vector<double> kN = {0.0, 0.5, 1.0, 1.5, 2.0};
const std::vector<double> kP = {60 * units::mmHg, 100 * units::mmHg, 140 * units::mmHg};

std::vector<double> weights() {
  std::vector<double> w(table::kTransientRates, 0.0);
  w[2] = 0.4;
  w[6] = 0.6;
  return w;
}

void write_string_attr(hid_t f, const char* name, const std::string& value) {
  if (H5Aexists(f, name) > 0) H5Adelete(f, name);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size());
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value.data());
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

// Overwrite element k of a dataset (native type T).
template <class T>
void poke(hid_t f, const char* name, hsize_t k, T value, hid_t mem) {
  const hid_t ds = H5Dopen2(f, name, H5P_DEFAULT);
  REQUIRE(ds >= 0);
  const hid_t fs = H5Dget_space(ds);
  const int rank = H5Sget_simple_extent_ndims(fs);
  hsize_t dims[2] = {1, 1};
  H5Sget_simple_extent_dims(fs, dims, nullptr);
  hsize_t start[2] = {rank == 2 ? k / dims[1] : k, rank == 2 ? k % dims[1] : 0}, one[2] = {1, 1};
  H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, one, nullptr);
  const hid_t ms = H5Screate_simple(1, one, nullptr);
  REQUIRE(H5Dwrite(ds, mem, ms, fs, H5P_DEFAULT, &value) >= 0);
  H5Sclose(ms);
  H5Sclose(fs);
  H5Dclose(ds);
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
  table::write_table(path, testing::synthetic_table(kN, kP, {{"healthy", true}}, p, weights()));
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(f >= 0);
  edit(f);
  if (reseal) write_string_attr(f, table::kChecksumAttribute, table::data_checksum(f, path));
  H5Fclose(f);
  return path;
}

}  // namespace

TEST_CASE("Every table writer stores a data checksum that the reader verifies") {
  Parameters p;
  const Edited ok{edited("ck_ok.h5", [](hid_t) {}, false)};
  const hid_t f = H5Fopen(ok.path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(H5Aexists(f, table::kChecksumAttribute) > 0);
  const std::string sum = table::data_checksum(f, ok.path);
  H5Fclose(f);
  CHECK(sum.rfind("xxh64:", 0) == 0);
  CHECK(sum.size() == 6 + 16);
  CHECK_NOTHROW(table::read_table(ok.path, true));
  // One coefficient changed by one ulp (the silent corruption of issue 16): refused, naming the file.
  const Edited flipped{edited("ck_flip.h5", [](hid_t h) {
    poke(h, "/surrogate/coefficients", 5, std::nextafter(1.0, 2.0), H5T_NATIVE_DOUBLE);
  }, false)};
  CHECK_THROWS_WITH(table::read_table(flipped.path, false),
                    Catch::Contains(flipped.path) && Catch::Contains("data checksum mismatch"));
  // A compressed field (checksummed as its stored chunks).
  const Edited field{edited("ck_field.h5", [](hid_t h) { poke(h, "/points/c_no", 3, 0.5, H5T_NATIVE_DOUBLE); }, false)};
  CHECK_THROWS_WITH(table::read_table(field.path, false), Catch::Contains("data checksum mismatch"));
  // Without the attribute (tables that predate it): accepted, in one place.
  const Edited legacy{edited("ck_legacy.h5", [](hid_t h) { H5Adelete(h, table::kChecksumAttribute); }, false)};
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
  const Edited forged{edited("forged.h5", [&](hid_t h) { write_string_attr(h, "parameter_hash", other_hash); }, true)};
  CHECK_THROWS_WITH(table::read_table(forged.path, false), Catch::Contains("not the hash of /parameters/hashed"));
}

TEST_CASE("The table reader validates shapes, indices and values before use") {
  struct Case {
    const char* name;
    std::function<void(hid_t)> edit;
    const char* message;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases = {
      {"kink_start_negative", [](hid_t h) { poke(h, "/surrogate/kink_start", 1, -1000000, H5T_NATIVE_INT); },
       "/surrogate/kink_start must be non-decreasing"},
      {"kink_start_first", [](hid_t h) { poke(h, "/surrogate/kink_start", 0, -5, H5T_NATIVE_INT); },
       "/surrogate/kink_start must start at 0"},
      {"line_start_huge", [](hid_t h) { poke(h, "/surrogate/line_start", 3, 2000000000, H5T_NATIVE_INT); },
       "/surrogate/"},
      {"intima_out_of_range", [](hid_t h) { poke(h, "/mesh/intima_nodes", 1, 99, H5T_NATIVE_INT); },
       "/mesh/intima_nodes: node index 99 out of range"},
      {"intima_negative", [](hid_t h) { poke(h, "/mesh/intima_nodes", 0, -7, H5T_NATIVE_INT); },
       "/mesh/intima_nodes: node index -7"},
      {"transient_rows_huge", [](hid_t h) { poke(h, "/transient/rows", 2, 1 << 30, H5T_NATIVE_INT); },
       "/transient/rows"},
      {"structure", [](hid_t h) { poke(h, "/mesh/structure", 0, 5, H5T_NATIVE_INT); }, "/mesh/structure"},
      {"structure_media", [](hid_t h) { poke(h, "/mesh/structure", 2, 0, H5T_NATIVE_INT); }, "/mesh/structure"},
      {"tissue_tag", [](hid_t h) { poke(h, "/mesh/tissue", 0, 7, H5T_NATIVE_INT); }, "/mesh/tissue: tag"},
      {"tissue_no_media", [](hid_t h) { poke(h, "/mesh/tissue", 0, 1, H5T_NATIVE_INT); }, "has no media element"},
      {"nan_fit", [=](hid_t h) { poke(h, "/points/fit", 6, nan, H5T_NATIVE_DOUBLE); }, "/points/fit: non-finite"},
      {"inf_media_mean", [=](hid_t h) { poke(h, "/points/no_media_mean", 4, inf, H5T_NATIVE_DOUBLE); },
       "non-finite value at point 4"},
      {"nan_coefficients", [=](hid_t h) { poke(h, "/surrogate/coefficients", 2, nan, H5T_NATIVE_DOUBLE); },
       "/surrogate/coefficients"},
      {"nan_nodes", [=](hid_t h) { poke(h, "/mesh/nodes", 1, nan, H5T_NATIVE_DOUBLE); }, "/mesh/nodes"},
      {"nan_row_weights", [=](hid_t h) { poke(h, "/transient/row_weights", 9, nan, H5T_NATIVE_DOUBLE); },
       "/transient/row_weights"},
      {"nan_lambda_a", [=](hid_t h) { poke(h, "/points/lambda_a", 0, nan, H5T_NATIVE_DOUBLE); }, "/points/lambda_a"},
      {"done_value", [](hid_t h) { poke(h, "/points/done", 0, std::uint8_t(7), H5T_NATIVE_UINT8); }, "/points/done"},
      {"fit_c_zero", [](hid_t h) { poke(h, "/points/fit", 2, 0.0, H5T_NATIVE_DOUBLE); }, "c <= 0"},
  };
  for (const auto& c : cases) {
    SECTION(c.name) {
      const Edited e{edited(std::string(c.name) + ".h5", c.edit, true)};
      CHECK_THROWS_WITH(table::read_table(e.path, true), Catch::Contains(e.path) && Catch::Contains(c.message));
    }
  }
  SECTION("read_point_field refuses non-finite fields") {
    const Edited e{edited("field_nan.h5", [=](hid_t h) { poke(h, "/points/lambda_a", 0, nan, H5T_NATIVE_DOUBLE); }, true)};
    CHECK_THROWS_WITH(table::read_point_field(e.path, "/points/lambda_a", 15, 1), Catch::Contains("non-finite"));
  }
}
