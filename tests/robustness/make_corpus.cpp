// Generates the robustness corpus (tests/robustness/README.md) at test time: malformed tables made from the
// shipped table, and malformed TOML, grid and CSV inputs. Usage: vasotone_make_corpus SHIPPED_TABLE OUTDIR
//
// good.h5 is the shipped table rewritten by this vasotone (so it carries /data_checksum), its big fields flattened
// (with_flat_fields). Every other table is good.h5 edited one way; "sealed" edits recompute the checksum afterwards
// (a consistently crafted file, so the reader's value checks are what must refuse it), the others leave it stale
// (damage, caught by it).
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/h5.h"
#include "common/table/table_checksum.h"
#include "common/table/table_io.h"
#include "runtime/analysis/sensitivity_analysis.h"

namespace fs = std::filesystem;
using namespace vasotone;

int write_network_corpus(const std::string& dir);  // tests/robustness/network_corpus.cpp

namespace {

std::string out_dir;
int made = 0;

void write_file(const std::string& name, const std::string& text) {
  std::ofstream(out_dir + "/" + name, std::ios::binary) << text;
  ++made;
}

void set_checksum(const h5::File& f, const std::string& value) {
  if (f.has_attribute(table::kChecksumAttribute)) f.remove_attribute(table::kChecksumAttribute);
  f.write_attribute(table::kChecksumAttribute, value, h5::Charset::ascii);
}

// A copy of good.h5 edited by `edit`; the checksum recomputed when `sealed`.
void table_case(const std::string& name, const std::function<void(const h5::File&)>& edit, bool sealed = true) {
  const std::string path = out_dir + "/" + name + ".h5";
  fs::copy_file(out_dir + "/good.h5", path, fs::copy_options::overwrite_existing);
  const h5::File f = h5::File::open(path, h5::File::Mode::read_write, {});
  edit(f);
  if (sealed) set_checksum(f, table::data_checksum(f));
  ++made;
}

// Overwrite element k (flat index) of a dataset with `value` (converted to the dataset's type).
template <class T>
void poke(const h5::File& f, const std::string& name, hsize_t k, T value) {
  f.open(name).write_element(k, value);
}

// Replace a dataset by one of another shape (zeros).
void reshape(const h5::File& f, const std::string& name, const std::vector<hsize_t>& dims) {
  f.remove(name);
  hsize_t n = 1;
  for (auto d : dims) n *= d;
  f.write(name, std::vector<double>(n, 0.0), dims);
}

std::string file_name(const std::string& prefix, const std::string& dataset) {
  std::string s = prefix;
  for (char c : dataset) s += c == '/' ? '_' : c;
  return s;
}

// Flip one bit of the byte `byte` bytes into a dataset's storage (its first chunk if chunked), in the raw file.
void flip_raw(const std::string& name, const std::string& dataset, hsize_t byte) {
  const std::string path = out_dir + "/" + name + ".h5";
  fs::copy_file(out_dir + "/good.h5", path, fs::copy_options::overwrite_existing);
  haddr_t at = 0;
  {
    const h5::File f = h5::File::open(path, h5::File::Mode::read, {});
    const h5::Dataset ds = f.open(dataset);
    at = H5Dget_offset(ds.id());
    if (at == HADDR_UNDEF) {  // chunked: the first chunk
      const hsize_t origin[2] = {0, 0};
      haddr_t addr = 0;
      hsize_t size = 0;
      unsigned mask = 0;
      H5Dget_chunk_info_by_coord(ds.id(), origin, &mask, &addr, &size);
      at = addr;
    }
  }
  std::fstream io(path, std::ios::in | std::ios::out | std::ios::binary);
  io.seekg(static_cast<std::streamoff>(at + byte));
  char c = 0;
  io.read(&c, 1);
  c ^= 0x10;
  io.seekp(static_cast<std::streamoff>(at + byte));
  io.write(&c, 1);
  ++made;
}

void truncated(const std::string& name, double fraction) {
  std::ifstream in(out_dir + "/good.h5", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  write_file(name + ".h5", bytes.substr(0, static_cast<std::size_t>(fraction * bytes.size())));
}

// Each nodal C_NO, C_ROS and element lambda_s field of a table replaced by its mean: the file keeps every dataset
// and shape the reader checks, and its compressed fields shrink from 14.6 MB to a few kB. A corpus of ~150 copies
// of the shipped table took 2.8 GB of the build tree; a CI machine's disk filled while writing it.
table::TableData with_flat_fields(table::TableData t) {
  const auto flatten = [](std::vector<double>& v) {
    if (v.empty()) return;
    double sum = 0;
    for (double x : v) sum += x;
    v.assign(v.size(), sum / static_cast<double>(v.size()));
  };
  for (auto& point : t.points) {
    flatten(point.c_no);
    flatten(point.c_ros);
    flatten(point.lambda_s);
  }
  return t;
}

void make_tables(const std::string& shipped) {
  table::write_table_atomic(out_dir + "/good.h5", with_flat_fields(table::read_table(shipped, true)));
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  // Damage that only the data checksum sees: one bit of a surrogate coefficient (issue 16, defect 1), of a
  // compressed field chunk, of a fit.
  flip_raw("flip_coefficient", "/surrogate/coefficients", 8 * 4 * 3 + 6);
  flip_raw("flip_field", "/points/lambda_a", 100);
  flip_raw("flip_fit", "/points/fit", 8 * 9 + 2);
  truncated("truncated_half", 0.5);
  truncated("truncated_99", 0.99);
  truncated("truncated_1k", 1024.0 / fs::file_size(out_dir + "/good.h5"));
  write_file("empty.h5", "");
  write_file("not_hdf5.h5", std::string(4096, 'x'));
  // NaN and inf in every numeric dataset the reader uses (sealed: the value checks refuse them).
  for (const char* d : {"/grid/no_ratio", "/grid/mean_pressure", "/mesh/nodes", "/points/sweep_pressure",
                        "/points/sweep_area", "/points/fit", "/points/fit_rms", "/points/no_media_mean",
                        "/points/ros_media_mean", "/points/lambda_a_media_mean", "/points/unloaded_area",
                        "/points/no_ratio", "/points/mean_pressure", "/points/c_no", "/points/c_ros",
                        "/points/lambda_a", "/points/lambda_s", "/transient/rates", "/transient/weights",
                        "/transient/rms", "/transient/row_weights", "/surrogate/no_ratio", "/surrogate/coefficients",
                        "/build/point_seconds", "/build/build_seconds"}) {
    table_case(file_name("nan", d), [&](const h5::File& f) { poke(f, d, 0, nan); });
    table_case(file_name("inf", d), [&](const h5::File& f) { poke(f, d, 0, -inf); });
  }
  // NaN without a checksum (schema 2 requires it: refused for the missing checksum before any value is read).
  table_case(
      "legacy_nan_fit",
      [&](const h5::File& f) {
        poke(f, "/points/fit", 5, nan);
        f.remove_attribute(table::kChecksumAttribute);
      },
      false);
  // Out-of-range indices and counts.
  const struct {
    const char* name;
    const char* dataset;
    hsize_t at;
    std::int32_t value;
  } ints[] = {{"kink_start_negative", "/surrogate/kink_start", 1, -1000000},
              {"kink_start_huge", "/surrogate/kink_start", 24, 2000000000},
              {"line_start_negative", "/surrogate/line_start", 3, -5},
              {"line_start_huge", "/surrogate/line_start", 24, 2000000000},
              {"kink_out_of_line", "/surrogate/kinks", 0, 5000},
              {"intima_out_of_range", "/mesh/intima_nodes", 3, 1000000},
              {"intima_negative", "/mesh/intima_nodes", 0, -1},
              {"element_node_negative", "/mesh/elements", 7, -3},
              {"element_node_huge", "/mesh/elements", 7, 99999},
              {"transient_rows_huge", "/transient/rows", 10, 1 << 30},
              {"transient_rows_negative", "/transient/rows", 10, -2},
              {"structure_circumferential", "/mesh/structure", 0, 95},
              {"structure_radial_zero", "/mesh/structure", 1, 0},
              {"structure_media_beyond", "/mesh/structure", 2, 1000},
              {"tissue_tag", "/mesh/tissue", 5, 9},
              {"tissue_negative", "/mesh/tissue", 5, -1},
              {"variant_index", "/points/variant", 3, 7},
              {"iterations_only", "/points/iterations", 0, -1}};
  for (const auto& c : ints) table_case(c.name, [&](const h5::File& f) { poke(f, c.dataset, c.at, c.value); });
  table_case("done_flag", [](const h5::File& f) { poke(f, "/points/done", 2, std::uint8_t(3)); });
  table_case("refit_flag", [](const h5::File& f) { poke(f, "/surrogate/refit", 2, std::uint8_t(9)); });
  table_case("fit_c_negative", [](const h5::File& f) { poke(f, "/points/fit", 2, -40.0); });
  table_case("unloaded_area_zero", [](const h5::File& f) { poke(f, "/points/unloaded_area", 2, 0.0); });
  table_case("no_ratio_unsorted", [](const h5::File& f) { poke(f, "/grid/no_ratio", 1, 99.0); });
  table_case("tissue_no_media", [](const h5::File& f) {
    const h5::Dataset ds = f.open("/mesh/tissue");
    for (hsize_t k = 0; k < ds.size(); ++k) ds.write_element(k, std::int32_t(1));  // every element adventitia
  });
  // Wrong shapes.
  table_case("shape_fit", [](const h5::File& f) { reshape(f, "/points/fit", {720, 3}); });
  table_case("shape_no_ratio_2d", [](const h5::File& f) { reshape(f, "/grid/no_ratio", {30, 2}); });
  table_case("shape_nodes", [](const h5::File& f) { reshape(f, "/mesh/nodes", {1632, 3}); });
  table_case("shape_row_weights", [](const h5::File& f) { reshape(f, "/transient/row_weights", {720, 10}); });
  table_case("shape_structure", [](const h5::File& f) { reshape(f, "/mesh/structure", {2}); });
  table_case(
      "shape_huge_dataspace",
      [](const h5::File& f) {  // declared 2^34 doubles, never allocated
        f.remove("/grid/no_ratio");
        const hsize_t dims[1] = {hsize_t(1) << 34}, chunk[1] = {1024};
        const h5::Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose),
            dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
        H5Pset_chunk(dcpl.get(), 1, chunk);
        const h5::Handle ds(
            H5Dcreate2(f.id(), "/grid/no_ratio", H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
            H5Dclose);
      },
      false);  // not sealed: the checksum itself refuses a dataset that large
  // Missing datasets (every one the reader needs) and attributes.
  for (const char* d : {"/grid/no_ratio", "/grid/mean_pressure", "/grid/variant_pathology", "/grid/variant_regulation",
                        "/mesh/nodes", "/mesh/elements", "/mesh/tissue", "/mesh/intima_nodes", "/mesh/structure",
                        "/parameters/canonical", "/parameters/json", "/parameters/hashed", "/points/done",
                        "/points/sweep_pressure", "/points/sweep_area", "/points/fit", "/points/fit_rms",
                        "/points/no_media_mean", "/points/ros_media_mean", "/points/lambda_a_media_mean",
                        "/points/unloaded_area", "/points/iterations", "/points/no_ratio", "/points/c_no",
                        "/points/lambda_a", "/transient/rates", "/transient/has_weights", "/transient/weights",
                        "/transient/rms", "/transient/rows", "/transient/row_weights", "/surrogate/line_start",
                        "/surrogate/no_ratio", "/surrogate/coefficients", "/surrogate/refit", "/surrogate/kink_start",
                        "/surrogate/kinks", "/mesh", "/points"})
    table_case(file_name("missing", d), [&](const h5::File& f) { f.remove(d); });
  for (const char* a : {"schema_version", "parameter_hash", "complete", "vasotone_version", "build_time", "shard"})
    table_case(std::string("missing_attr_") + a, [&](const h5::File& f) { f.remove_attribute(a); });
  // A forged parameter hash (issue 16, defect 2): another build's hash copied in.
  table_case("forged_hash", [](const h5::File& f) {
    f.remove_attribute("parameter_hash");
    f.write_attribute("parameter_hash", std::string("0123456789abcdef"), h5::Charset::ascii);
  });
  table_case(
      "stale_checksum", [](const h5::File& f) { set_checksum(f, "xxh64:0000000000000000"); }, false);
}

// ---- the reduced transient model (/reduced) of the shipped table, sealed but implausible (issue 27, item 4) -------
// reduced_good.h5 is good.h5 with the shipped table's /reduced (a valid checksum); every case a sealed edit of it.
void reduced_case(const std::string& name, const std::function<void(const h5::File&)>& edit) {
  const std::string path = out_dir + "/" + name + ".h5";
  fs::copy_file(out_dir + "/reduced_good.h5", path, fs::copy_options::overwrite_existing);
  const h5::File f = h5::File::open(path, h5::File::Mode::read_write, {});
  edit(f);
  set_checksum(f, table::data_checksum(f));
  ++made;
}

// A dataset rewritten with fn applied to each value (same shape, float64).
void map_values(const h5::File& f, const std::string& name, const std::function<double(hsize_t, double)>& fn) {
  const h5::Dataset ds = f.open(name);
  const auto dims = ds.dims();
  std::vector<double> v = ds.read<double>();
  for (hsize_t k = 0; k < v.size(); ++k) v[k] = fn(k, v[k]);
  f.remove(name);
  f.write(name, v, dims);
}

void set_variant(const h5::File& f, const std::string& group, double v) {
  const h5::Group g = f.open_group(group);
  g.remove_attribute("variant");
  g.write_attribute("variant", v);
}

// good.h5 with the shipped table's /reduced group copied in, sealed.
void make_reduced_good(const std::string& shipped) {
  const std::string path = out_dir + "/reduced_good.h5";
  fs::copy_file(out_dir + "/good.h5", path, fs::copy_options::overwrite_existing);
  const h5::File source = h5::File::open(shipped, h5::File::Mode::read, {});
  const h5::File f = h5::File::open(path, h5::File::Mode::read_write, {});
  if (H5Ocopy(source.id(), "/reduced", f.id(), "/reduced", H5P_DEFAULT, H5P_DEFAULT) < 0)
    throw std::runtime_error(shipped + ": cannot copy /reduced");
  set_checksum(f, table::data_checksum(f));
  ++made;
}

void make_reduced_tables(const std::string& shipped) {
  make_reduced_good(shipped);
  reduced_case("reduced_zero_weights", [](const h5::File& f) {
    map_values(f, "/reduced/v0/media_weight", [](hsize_t, double) { return 0.0; });
  });
  reduced_case("reduced_int32", [](const h5::File& f) {  // the same values truncated to int32
    const h5::Dataset ds = f.open("/reduced/v0/map_poly_weights");
    const auto dims = ds.dims();
    const std::vector<double> v = ds.read<double>();
    f.remove("/reduced/v0/map_poly_weights");
    f.write("/reduced/v0/map_poly_weights", std::vector<std::int32_t>(v.begin(), v.end()), dims);
  });
  reduced_case("reduced_swapped", [](const h5::File& f) {  // the healthy and calcified models under each other's name
    H5Lmove(f.id(), "/reduced/v0", f.id(), "/reduced/tmp", H5P_DEFAULT, H5P_DEFAULT);
    H5Lmove(f.id(), "/reduced/v1", f.id(), "/reduced/v0", H5P_DEFAULT, H5P_DEFAULT);
    H5Lmove(f.id(), "/reduced/tmp", f.id(), "/reduced/v1", H5P_DEFAULT, H5P_DEFAULT);
    set_variant(f, "/reduced/v0", 0);
    set_variant(f, "/reduced/v1", 1);
  });
  reduced_case("reduced_not_orthonormal", [](const h5::File& f) {  // column 0 of Phi stretched by 1 %
    map_values(f, "/reduced/v0/Phi", [](hsize_t k, double x) { return k % 30 == 0 ? 1.01 * x : x; });
  });
  reduced_case("reduced_residual_huge", [](const h5::File& f) {  // every field "inside" the envelope
    map_values(f, "/reduced/v0/map_scalars", [](hsize_t k, double x) { return k == 1 ? 1e300 : x; });
  });
  reduced_case("reduced_factor_huge", [](const h5::File& f) {
    map_values(f, "/reduced/v0/map_scalars", [](hsize_t k, double x) { return k == 4 ? 1e6 : x; });
  });
  reduced_case("reduced_spacing_edited", [](const h5::File& f) {
    map_values(f, "/reduced/v1/map_scalars", [](hsize_t k, double x) { return k == 2 ? 10 * x : x; });
  });
  reduced_case("reduced_negative_mass", [](const h5::File& f) {
    map_values(f, "/reduced/v0/mass", [](hsize_t k, double x) { return k == 7 ? -x - 1e-9 : x; });
  });
  reduced_case("reduced_steady_shifted", [](const h5::File& f) {  // the states of the next grid point
    const std::size_t n = 60;                                     // r_u + r_v of the shipped table
    std::vector<double> v = f.open("/reduced/v0/steady").read<double>();
    std::rotate(v.begin(), v.begin() + n, v.end());
    f.remove("/reduced/v0/steady");
    f.write("/reduced/v0/steady", v, {1, v.size()});
  });
  reduced_case("reduced_unregulated", [](const h5::File& f) {  // the healthy model filed as healthy/no-regulation
    H5Lmove(f.id(), "/reduced/v0", f.id(), "/reduced/v2", H5P_DEFAULT, H5P_DEFAULT);
    set_variant(f, "/reduced/v2", 2);
  });
  reduced_case("reduced_incomplete", [](const h5::File& f) {  // a shard that carries a reduced model
    poke(f, "/points/done", 5, std::uint8_t(0));
    f.remove_attribute("complete");
    f.write_attribute("complete", std::int64_t(0));
  });
  reduced_case("reduced_other_training", [](const h5::File& f) {  // valid, but another training than reduced_good's
    const h5::Group g = f.open_group("/reduced/v1");
    const double steps = g.attribute_double("training_steps");
    g.remove_attribute("training_steps");
    g.write_attribute("training_steps", steps + 1);
  });
  // Numeric edges of the steady part: a node whose lumen law is negative, or overflows, over the sweep range.
  table_case("surrogate_negative_area", [](const h5::File& f) { poke(f, "/surrogate/coefficients", 3, -1.0); });
  table_case("surrogate_infinite_area", [](const h5::File& f) {
    poke(f, "/surrogate/coefficients", 0, 1.7e308);
    poke(f, "/surrogate/coefficients", 3, 1.7e308);
  });
  // Lag weights that do not sum to 1 (zeros at a fitted point) and variants mislabelled (healthy <-> calcified).
  table_case("transient_weights_zero", [](const h5::File& f) {
    const std::vector<std::uint8_t> has = f.open("/transient/has_weights").read<std::uint8_t>();
    const hsize_t i = static_cast<hsize_t>(std::find(has.begin(), has.end(), 1) - has.begin());
    for (hsize_t k = 0; k < table::kTransientRates; ++k)
      poke(f, "/transient/weights", i * table::kTransientRates + k, 0.0);
  });
  table_case("variants_swapped", [](const h5::File& f) {
    f.remove("/grid/variant_pathology");
    f.write_strings("/grid/variant_pathology", {"calcified", "healthy", "healthy", "calcified"}, h5::Charset::utf8);
  });
}

// Sensitivity checkpoints (issue 27, item 5): one written by this vasotone for a small Ishigami analysis, then
// copies with values that are not numbers, of an older format, and the spec changed under it.
void make_checkpoints() {
  const std::string spec =
      "[sensitivity]\nmodel = \"ishigami\"\nishigami_a = 7.0\nishigami_b = 0.1\nbase_samples = 4\n"
      "[[parameters]]\nkey = \"x1\"\ndistribution = \"uniform\"\nlow = -3.14\nhigh = 3.14\n"
      "[[parameters]]\nkey = \"x2\"\ndistribution = \"uniform\"\nlow = -3.14\nhigh = 3.14\n"
      "[[parameters]]\nkey = \"x3\"\ndistribution = \"uniform\"\nlow = -3.14\nhigh = 3.14\n";
  write_file("ck_spec.toml", spec);
  std::string other = spec;
  other.replace(other.find("7.0"), 3, "6.0");
  write_file("ck_other_spec.toml", other);
  fs::create_directories(out_dir + "/ck_good");
  {
    const sensitivity::Spec sp = sensitivity::read_spec(out_dir + "/ck_spec.toml", {});
    sensitivity::AnalysisOptions ao;
    ao.checkpoint = out_dir + "/ck_good/checkpoint.txt";
    sensitivity::run_analysis(sp, sensitivity::analytic_model(sp), ao);
  }
  std::ifstream in(out_dir + "/ck_good/checkpoint.txt");
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  auto variant = [&](const std::string& dir, const std::function<void(std::vector<std::string>&)>& edit) {
    std::vector<std::string> v = lines;
    edit(v);
    fs::create_directories(out_dir + "/" + dir);
    std::string text;
    for (const auto& l : v) text += l + "\n";
    write_file(dir + "/checkpoint.txt", text);
  };
  auto last_value = [](std::vector<std::string>& v, const std::string& token) {  // the value of the last "ok" record
    std::string& l = v.back();
    l = l.substr(0, l.rfind(' ') + 1) + token;
  };
  variant("ck_garbage", [&](auto& v) { last_value(v, "garbage"); });
  variant("ck_dash", [&](auto& v) { last_value(v, "-"); });
  variant("ck_hex", [&](auto& v) { last_value(v, "0x10"); });
  variant("ck_nan", [&](auto& v) { last_value(v, "nan"); });
  variant("ck_index", [&](auto& v) { v.back() = "-3 ok 1.0"; });
  variant("ck_v1", [&](auto& v) { v[0] = "vasotone-sensitivity-checkpoint 1 0123456789abcdef"; });
  // Numeric edges and guards of the analyses (item 6, 7): outputs whose variance overflows; too many samples.
  write_file("sens_overflow.toml",
             "[sensitivity]\nmodel = \"linear\"\ncoefficients = [1e200, 1e200]\nbase_samples = 16\n"
             "[[parameters]]\nkey = \"x1\"\ndistribution = \"normal\"\nmean = 0\nsd = 10\n"
             "[[parameters]]\nkey = \"x2\"\ndistribution = \"normal\"\nmean = 0\nsd = 10\n");
  write_file("sens_huge_n.toml", spec.substr(0, spec.find("base_samples")) + "base_samples = 67108864\n" +
                                     spec.substr(spec.find("[[parameters]]")));
}

// Calibration inputs (items 6, 7): weights that overflow the weighted sums; 20 000 curves.
void make_calibration_inputs() {
  const std::string spec =
      "residual = \"relative\"\n[optimizer]\nthreads = 2\n[[parameter]]\nname = \"elastin\"\n"
      "keys = [\"media.elastin_shear_modulus_kPa\"]\nfactor = true\nlower = 0.5\nupper = 2.0\n";
  write_file("cal_weights.toml", "data = \"cal_weights.csv\"\n" + spec);
  write_file("cal_weights.csv", "pressure_mmHg,area_cm2,lambda_a,weight\n0,0.40,1.0,1e300\n100,0.60,1.0,1e300\n");
  write_file("cal_curves.toml", "data = \"cal_curves.csv\"\n" + spec);
  std::string csv = "pressure_mmHg,area_cm2,lambda_a,curve\n";
  for (int c = 0; c < 20000; ++c)
    csv += "0,0.40,1.0,c" + std::to_string(c) + "\n100,0.60,1.0,c" + std::to_string(c) + "\n";
  write_file("cal_curves.csv", csv);
  // A scenario of 10^6 slow steps (within scenario's own bound of 1e6).
  write_file("scenario_million_steps.toml",
             "[scenario]\nname = \"million\"\nmode = \"local\"\nduration_min = 1000000\n"
             "[coupling]\nslow_time_step_min = 1\n");
}

void make_text_inputs() {
  // TOML (config / scenario files for `params --config` and `run`).
  std::string deep = "[";
  for (int i = 0; i < 50000; ++i) deep += "a.";
  write_file("deep_header.toml", deep + "b]\nx = 1\n");
  write_file("deep_array.toml", "x = " + std::string(5000, '[') + std::string(5000, ']') + "\n");
  write_file("deep_inline.toml", "x = " + [] {
    std::string s;
    for (int i = 0; i < 3000; ++i) s += "{a = ";
    s += "1";
    for (int i = 0; i < 3000; ++i) s += "}";
    return s;
  }() + "\n");
  write_file("huge_string.toml", "[scenario]\nname = \"" + std::string(3u << 20, 'x') + "\"\n");
  write_file("too_big.toml", "# " + std::string(5u << 20, 'x') + "\n");
  std::string binary;
  for (int i = 0; i < 4096; ++i) binary += static_cast<char>((i * 131 + 7) % 256);
  write_file("binary.toml", binary);
  write_file("duplicate_key.toml", "[heart]\nrate_bpm = 60\nrate_bpm = 70\n");
  write_file("duplicate_table.toml", "[heart]\nrate_bpm = 60\n[heart]\nstroke_volume_mL = 70\n");
  write_file("bad_utf8.toml", "[scenario]\nname = \"\xff\xfe\"\n");
  write_file("nul_bytes.toml", std::string("[heart]\nrate_bpm = 6") + '\0' + "0\n");
  write_file("unknown_key.toml", "[heart]\nrate_bpn = 60\n");
  write_file("wrong_type.toml", "[heart]\nrate_bpm = \"fast\"\n");
  write_file("huge_number.toml", "[heart]\nrate_bpm = 1e400\n");
  write_file("si_overflow.toml", "[coupling]\nslow_time_step_min = 1e307\n");
  write_file("segment_dot.toml", "[network.segments.\"a.b\"]\nfrom = \"heart\"\nto = \"venous\"\nresistance_mmHg_s_per_mL = 1\n"
                                 "compliance_mL_per_mmHg = 0.001\n");
  write_file("segment_comma.toml", "[network.segments.\"a,b\"]\nfrom = \"heart\"\nto = \"venous\"\n"
                                   "resistance_mmHg_s_per_mL = 1\ncompliance_mL_per_mmHg = 0.001\n");
  write_file("segment_empty.toml", "[network.segments.\"\"]\nfrom = \"heart\"\nto = \"venous\"\n"
                                   "resistance_mmHg_s_per_mL = 1\ncompliance_mL_per_mmHg = 0.001\n");
  write_file("scenario_traversal.toml", "[scenario]\nname = \"../../escape\"\n");
  write_file("scenario_overflow.toml", "[scenario]\nmode = \"coupled\"\nduration_min = 3e9\n");
  write_file("scenario_partial_step.toml", "[scenario]\nmode = \"coupled\"\nduration_min = 2.5\n");
  write_file("scenario_coupled_tawss.toml", "[scenario]\nmode = \"coupled\"\nduration_min = 2\n"
                                            "tawss_ratio_times_min = [0]\ntawss_ratio = [1.5]\n");
  // Grid files (`tables build GRID`).
  write_file("grid_unsorted.toml", "no_ratio = [0.5, 0.2]\nmean_pressure_mmHg = [100]\n");
  write_file("grid_negative.toml", "no_ratio = [-1, 1]\nmean_pressure_mmHg = [100]\n");
  write_file("grid_empty.toml", "no_ratio = []\nmean_pressure_mmHg = [100]\n");
  write_file("grid_nan.toml", "no_ratio = [nan, 1]\nmean_pressure_mmHg = [100]\n");
  write_file("grid_unknown.toml", "no_ratio = [1]\nmean_pressure_mmHg = [100]\nsweep = 3\n");
  write_file("grid_pathology.toml", "no_ratio = [1]\nmean_pressure_mmHg = [100]\npathology = [\"stenosed\"]\n");
  write_file("grid_deep.toml", "no_ratio = " + std::string(2000, '[') + std::string(2000, ']') + "\n");
  {
    std::string n = "no_ratio = [", p = "mean_pressure_mmHg = [";
    for (int i = 0; i < 2000; ++i) n += std::to_string(i * 0.001) + ",";
    for (int i = 0; i < 1000; ++i) p += std::to_string(10 + i * 0.1) + ",";
    write_file("grid_too_many_points.toml", n + "]\n" + p + "]\n");
  }
  // Inflow CSV files (heart.waveform_csv).
  write_file("csv_negative.csv", "t_s,Q_mL_per_s\n0,-100\n0.4,-300\n0.8,-50\n1.0,-100\n");
  write_file("csv_nan.csv", "t_s,Q_mL_per_s\n0,100\n0.5,nan\n1,100\n");
  write_file("csv_unsorted.csv", "t_s,Q_mL_per_s\n0,100\n0.5,200\n0.4,100\n");
  write_file("csv_one_row.csv", "t_s,Q_mL_per_s\n0,100\n");
  write_file("csv_text.csv", "t_s,Q_mL_per_s\n0,100\nzero,one\n");
  write_file("csv_binary.csv", binary);
  write_file("csv_one_column.csv", "t_s\n0\n1\n");
  {  // a sparse 100 MB file: refused by its size before anything is read
    const std::string path = out_dir + "/csv_huge.csv";
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0 || ::ftruncate(fd, 100 << 20) != 0) throw std::runtime_error("cannot make " + path);
    ::close(fd);
    ++made;
  }
  const std::string fifo = out_dir + "/fifo";
  std::remove(fifo.c_str());
  if (::mkfifo(fifo.c_str(), 0644) != 0) throw std::runtime_error("cannot make " + fifo);
  ++made;
}

// Issue 27 items 1-3 (the I/O layer): specs for `sensitivity` and `calibrate` that nest deeply, name a FIFO or
// /dev/zero as their data, or carry output expressions that recurse without end; a config whose first line
// looks like a secret (an error must not echo it); names with shell syntax.
void make_io_inputs(const std::string& source_dir) {
  std::string deep_header = "[", deep_key;
  for (int i = 0; i < 50000; ++i) deep_header += "a.", deep_key += "a.";
  write_file("sens_deep_header.toml", "[sensitivity]\nmodel = \"linear\"\n" + deep_header + "b]\nx = 1\n");
  write_file("sens_deep_key.toml", "[sensitivity]\nmodel = \"linear\"\n" + deep_key + "b = 1\n");
  write_file("calib_deep_header.toml", "data = \"x.csv\"\n" + deep_header + "b]\nx = 1\n");
  write_file("calib_deep_key.toml", "data = \"x.csv\"\n" + deep_key + "b = 1\n");
  const std::string parameter =
      "[[parameter]]\nname = \"elastin\"\nkeys = \"media.elastin_shear_modulus_kPa\"\nfactor = true\nlower = 0.5\n"
      "upper = 4\n";
  write_file("calib_fifo_data.toml", "data = \"fifo\"\n" + parameter);
  // One schema (issue 28 item 3): a key or table given twice (toml++ refuses it in every TOML input), a choice
  // that is none of its names (parsed to its enum with the registry's message).
  write_file("sens_duplicate_key.toml", "[sensitivity]\nmodel = \"linear\"\nmodel = \"ishigami\"\n");
  write_file("calib_duplicate_table.toml",
             "data = \"x.csv\"\n[optimizer]\nseed = 1\n[optimizer]\nseed = 2\n" + parameter);
  write_file("grid_duplicate_key.toml", "no_ratio = [1]\nno_ratio = [2]\nmean_pressure_mmHg = [100]\n");
  write_file("sens_bad_model.toml", "[sensitivity]\nmodel = \"sobol\"\n");
  write_file("calib_bad_residual.toml", "data = \"x.csv\"\nresidual = \"squared\"\n" + parameter);
  write_file("calib_zero_data.toml", "data = \"/dev/zero\"\n" + parameter);
  const std::string scenario = "[sensitivity]\nscenario = \"" + source_dir +
                               "/pipelines/scenarios/basal.toml\"\nbase_samples = 4\n"
                               "[[parameters]]\nkey = \"heart.stroke_volume_mL\"\ndistribution = \"uniform\"\n"
                               "low = 80.0\nhigh = 95.0\n[[outputs]]\nname = \"y\"\nexpression = \"";
  auto repeat = [](const std::string& x, int n) {
    std::string r;
    for (int i = 0; i < n; ++i) r += x;
    return r;
  };
  write_file("expr_parens.toml", scenario + repeat("(", 100000) + "tau_b_Pa" + repeat(")", 100000) + "\"\n");
  write_file("expr_minus.toml", scenario + repeat("-", 1000000) + "tau_b_Pa\"\n");
  write_file("expr_sum.toml", scenario + "tau_b_Pa" + repeat("+1", 1000000) + "\"\n");
  write_file("expr_product.toml", scenario + "tau_b_Pa" + repeat("*1", 1000000) + "\"\n");
  write_file("expr_deep_short.toml", scenario + repeat("(", 500) + "tau_b_Pa" + repeat(")", 500) + "\"\n");
  // A file that is not ours, given as config, calibration data or inflow CSV: an error shows at most a short
  // excerpt of it (40 characters), never the secret after them.
  const std::string secret = "root:$6$" + std::string(40, 'x') + "SECRETHASHSECRETHASH:19000:0:99999:7:::\n";
  write_file("secret_config.toml", secret + "second line\n");
  write_file("calib_secret_data.toml", "data = \"secret_config.toml\"\n" + parameter);
  write_file("secret_csv.csv", "t_s,Q_mL_per_s\n0,100\n0.5," + std::string(40, 'x') + "SECRETHASHSECRETHASH\n");
  // A table reached through a symlink: readable, but `tables train` may not replace it (found before training).
  fs::create_symlink("good.h5", out_dir + "/good_link.h5");
  ++made;
  // A spec whose name is shell syntax: the default --out (out/sensitivity/<stem>) carries it to the plot.
  write_file("inj'$(touch MARK1)`touch MARK2`\"x\nl.toml",
             "[sensitivity]\nmodel = \"linear\"\ncoefficients = [1.0]\n"
             "base_samples = 16\nbootstrap = 10\n[[parameters]]\nkey = \"x1\"\ndistribution = \"uniform\"\n"
             "low = 0.0\nhigh = 1.0\n");
  write_file("linear.toml",
             "[sensitivity]\nmodel = \"linear\"\ncoefficients = [1.0, 0.5]\nbase_samples = 16\n"
             "bootstrap = 10\n[[parameters]]\nkey = \"x1\"\ndistribution = \"uniform\"\nlow = 0.0\n"
             "high = 1.0\n[[parameters]]\nkey = \"x2\"\ndistribution = \"uniform\"\nlow = 0.0\n"
             "high = 1.0\n");
}

// The fourth session's probe (2026-12-25): D12, a config file whose inline artery key is unknown (reported with a
// spurious "--set"); D13, a table store holding two tables of one hash (hard links to good.h5: no disk space).
void make_probe4_inputs() {
  write_file(
      "segment_bogus.toml",
      "[network.segments.active]\nactive = true\nlength_cm = 30\n[network.segments.active.geometry]\nbogus = 1\n");
  fs::create_directories(out_dir + "/store_two");
  for (const char* name : {"aaa.h5", "zzz.h5"}) {
    fs::create_hard_link(out_dir + "/good.h5", out_dir + "/store_two/" + name);
    ++made;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SHIPPED_TABLE OUTDIR\n", argv[0]);
    return 2;
  }
  out_dir = argv[2];
  const h5::QuietErrors quiet;
  try {
    fs::remove_all(out_dir);
    fs::create_directories(out_dir);
    make_tables(argv[1]);
    make_reduced_tables(argv[1]);
    make_checkpoints();
    make_calibration_inputs();
    make_text_inputs();
    make_io_inputs(fs::absolute(argv[1]).parent_path().parent_path().string());  // SOURCE/tables/default.h5
    made += write_network_corpus(out_dir);
    make_probe4_inputs();
  } catch (const std::exception& e) {
    std::error_code ec;
    const auto room = fs::space(out_dir, ec);  // a full disk shows as HDF5's "cannot open the file"
    std::fprintf(stderr, "make_corpus: %s (after %d inputs; %.0f MiB free in %s)\n", e.what(), made,
                 ec ? -1.0 : static_cast<double>(room.available) / (1 << 20), out_dir.c_str());
    return 1;
  }
  std::error_code ec;
  std::uintmax_t bytes = 0;
  for (const auto& entry : fs::directory_iterator(out_dir, ec))
    if (entry.is_regular_file(ec)) bytes += entry.file_size(ec);
  std::printf("robustness corpus: %d inputs in %s (%.0f MiB)\n", made, out_dir.c_str(),
              static_cast<double>(bytes) / (1 << 20));
  return 0;
}
