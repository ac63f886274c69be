// HDF5 reading and writing of local-model tables (common/table/table_io.h, docs/tables.md).
#include "common/table/table_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <sys/stat.h>

#include "common/config.h"
#include "common/errors.h"
#include "common/hash.h"
#include "common/h5.h"
#include "common/h5_image.h"
#include "common/table/table_checksum.h"
#include "common/text.h"
#include "common/units.h"

namespace vasotone::table {

// ---- hashing --------------------------------------------------------------------------------------
const std::vector<std::string>& hashed_sections() {
  static const std::vector<std::string> s = {"geometry",  "media",         "adventitia", "mechanics", "tone",
                                             "chemistry", "calcification", "sweep"};
  return s;
}

std::string hashed_canonical(const Parameters& p_in) {
  Parameters p = p_in;
  p.calcification.enabled = false;  // set per point by the variant axis
  p.tone.regulation = true;
  return "vasotone-local-model\n" + parameters_canonical(p, hashed_sections());
}

std::string parameter_hash(const Parameters& p) { return hash::fnv1a_hex(hashed_canonical(p)); }

// ---- grid -----------------------------------------------------------------------------------------
std::string Variant::name() const { return to_string(pathology) + std::string(regulation ? "" : "/no-regulation"); }

Pathology grid_pathology(const std::string& name) {
  try {
    return parse_pathology(name);
  } catch (const InputError& e) {
    throw InputError(std::string("grid: ") + e.what());
  }
}

void Grid::validate() const {
  auto increasing = [](const std::vector<double>& v, const std::string& what) {
    if (v.empty()) throw InputError("grid: " + what + " needs at least one value");
    for (double x : v)
      if (!std::isfinite(x)) throw InputError("grid: " + what + " values must be finite");
    for (std::size_t i = 1; i < v.size(); ++i)
      if (!(v[i] > v[i - 1]))
        throw InputError("grid: " + what + " must be strictly increasing (entry " + std::to_string(i) + ")");
  };
  increasing(no_ratio, "no_ratio");
  increasing(mean_pressure, "mean_pressure_mmHg");
  if (no_ratio.front() < 0) throw InputError("grid: no_ratio must be >= 0 (it is C_NO,e / C_NO^b)");
  if (!(mean_pressure.front() > 0)) throw InputError("grid: mean_pressure_mmHg must be > 0");
  if (variants.empty()) throw InputError("grid: no variant (pathology x regulation) to tabulate");
  const double points = double(variants.size()) * double(mean_pressure.size()) * double(no_ratio.size());
  if (points > 1e6)
    throw InputError("grid: " + std::to_string(static_cast<long long>(points)) +
                     " points (variants x mean_pressure x no_ratio), more than 1e6: at ~3 s of FE work each that is "
                     "over 800 CPU hours, and the table would not fit in memory");
  for (std::size_t i = 0; i < variants.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j)
      if (variants[i] == variants[j]) throw InputError("grid: variant " + variants[i].name() + " listed twice");
  }
}

std::string Grid::canonical() const {
  std::string s = "no_ratio=";
  for (double x : no_ratio) s += text::exact(x) + ",";
  s += "\nmean_pressure=";
  for (double x : mean_pressure) s += text::exact(x) + ",";
  s += "\nvariants=";
  for (const auto& v : variants) s += v.name() + ",";
  return s + "\n";
}

const std::vector<double>& transient_rates() {
  static const std::vector<double> r = [] {
    std::vector<double> v(kTransientRates);
    for (int k = 0; k < kTransientRates; ++k) v[k] = 1e-3 * std::pow(1e4, k / double(kTransientRates - 1));
    return v;
  }();
  return r;
}

int TableData::points_done() const {
  return static_cast<int>(std::count(done.begin(), done.end(), static_cast<std::uint8_t>(1)));
}

// ---- HDF5 helpers (common/h5.h) -----------------------------------------------------------------------
namespace {

h5::Report write_report(const std::string& path) {
  return {h5::Report::Kind::io, "table " + path + ": cannot write ", " (disk full?)"};
}
h5::Report read_report(const std::string& path) { return {h5::Report::Kind::input, "table " + path + ": ", ""}; }

// Every dataset of a table: no timestamps (equal data give equal files), a `units` and a `description`.
struct Writer {
  const h5::File& file;

  void attr(const std::string& name, const std::string& value) const { file.write_attribute(name, value); }
  void attr(const std::string& name, long long value) const {
    file.write_attribute(name, static_cast<std::int64_t>(value));
  }
  h5::Group group(const std::string& name) const { return file.create_group(name); }

  // Dataset of rows x cols (cols = 0: 1-D of `rows`).
  template <class T>
  void dataset(const std::string& name, const std::vector<T>& v, hsize_t rows, hsize_t cols, const std::string& units,
               const std::string& doc, bool compress = false) const {
    const std::vector<hsize_t> dims = cols == 0 ? std::vector<hsize_t>{rows} : std::vector<hsize_t>{rows, cols};
    const h5::Dataset ds = file.write(name, v, dims, {false, compress});
    ds.write_attribute("units", units);
    if (!doc.empty()) ds.write_attribute("description", doc);
  }
  void doubles(const std::string& name, const std::vector<double>& v, hsize_t rows, hsize_t cols,
               const std::string& units, const std::string& doc, bool compress = false) const {
    dataset(name, v, rows, cols, units, doc, compress);
  }
  void ints(const std::string& name, const std::vector<int>& v, hsize_t rows, hsize_t cols,
            const std::string& doc) const {
    dataset(name, std::vector<std::int32_t>(v.begin(), v.end()), rows, cols, "1", doc);
  }
  void bytes(const std::string& name, const std::vector<std::uint8_t>& v, const std::string& doc) const {
    dataset(name, v, v.size(), 0, "1", doc);
  }
  // One variable-length UTF-8 string per entry (1-D), or a scalar text dataset when `scalar`.
  void strings(const std::string& name, const std::vector<std::string>& v, const std::string& doc,
               bool scalar = false) const {
    const h5::Dataset ds = file.write_strings(name, v, h5::Charset::utf8, {false, false}, scalar);
    ds.write_attribute("units", "1");
    if (!doc.empty()) ds.write_attribute("description", doc);
  }
};

struct Reader {
  const h5::File& file;

  const std::string& path() const { return file.name(); }
  [[noreturn]] void fail(const std::string& what) const { file.fail(what); }
  bool exists(const std::string& name) const { return file.exists(name); }
  h5::Dataset open(const std::string& name) const {
    if (!exists(name)) fail("dataset " + name + " missing (schema " + std::to_string(kSchemaVersion) + ", see docs/tables.md)");
    return file.open(name);
  }
  // Read a numeric dataset, checking its shape (cols = 0: 1-D).
  template <class T>
  std::vector<T> read(const std::string& name, hsize_t rows, hsize_t cols) const {
    const h5::Dataset ds = open(name);
    const auto d = ds.dims();
    const bool shape_ok = cols == 0 ? (d.size() == 1 && d[0] == rows) : (d.size() == 2 && d[0] == rows && d[1] == cols);
    if (!shape_ok)
      fail("dataset " + name + " has shape " + ds.shape() + ", expected " + std::to_string(rows) +
           (cols ? " x " + std::to_string(cols) : ""));
    if (double(rows) * double(std::max<hsize_t>(cols, 1)) * sizeof(T) > double(kMaxDatasetBytes))
      fail("dataset " + name + " is larger than " + std::to_string(kMaxDatasetBytes >> 20) + " MiB");
    return ds.read<T>();
  }
  std::vector<double> doubles(const std::string& name, hsize_t rows, hsize_t cols = 0) const {
    return read<double>(name, rows, cols);
  }
  std::vector<int> ints(const std::string& name, hsize_t rows, hsize_t cols = 0) const {
    return read<std::int32_t>(name, rows, cols);
  }
  hsize_t length(const std::string& name) const {
    const auto d = open(name).dims();
    if (d.size() != 1) fail("dataset " + name + " must be 1-D");
    return d[0];
  }
  std::vector<std::string> strings(const std::string& name) const { return open(name).read_strings(); }
  std::string text(const std::string& name) const {
    const auto v = strings(name);
    return v.empty() ? std::string() : v.front();
  }
  bool has_attr(const std::string& name) const { return file.has_attribute(name); }
  std::string attr_string(const std::string& name) const { return file.attribute_string(name); }
  long long attr_int(const std::string& name) const { return file.attribute_int(name); }
};

}  // namespace

// ---- write ----------------------------------------------------------------------------------------
namespace {

void write_root_attributes(Writer& w, const TableData& t) {
  w.attr("schema_version", static_cast<long long>(t.schema_version));
  w.attr("vasotone_version", t.vasotone_version);
  w.attr("build_time", t.build_time);
  w.attr("parameter_hash", t.parameter_hash);
  w.attr("complete", static_cast<long long>(t.complete() ? 1 : 0));
  w.attr("points_done", static_cast<long long>(t.points_done()));
  w.attr("points_total", static_cast<long long>(t.grid.num_points()));
  w.attr("shard", t.shard);
  w.attr("point_index", std::string("i = (variant * n_mean_pressure + j_pressure) * n_no_ratio + j_no"));
}

void write_parameters_group(Writer& w, const TableData& t) {
  auto g = w.group("/parameters");
  w.strings("/parameters/canonical", {t.parameters_canonical}, "all parameters, config units (key names carry them)", true);
  w.strings("/parameters/json", {t.parameters_json}, "the same as JSON, with derived values", true);
  w.strings("/parameters/hashed", {t.hashed_canonical}, "the text whose FNV-1a 64 is /parameter_hash", true);
}

void write_grid_group(Writer& w, const Grid& G) {
  auto g = w.group("/grid");
  w.doubles("/grid/no_ratio", G.no_ratio, G.no_ratio.size(), 0, "1", "endothelial NO ratio N = C_NO,e / C_NO^b (Eq. 24a)");
  w.doubles("/grid/mean_pressure", G.mean_pressure, G.mean_pressure.size(), 0, "Pa",
            "cycle-mean segment pressure at which the chemistry's configuration is taken");
  std::vector<std::string> path_names, names;
  std::vector<std::uint8_t> reg;
  for (const auto& v : G.variants) {
    path_names.push_back(to_string(v.pathology));
    reg.push_back(v.regulation ? 1 : 0);
    names.push_back(v.name());
  }
  w.strings("/grid/variant_pathology", path_names, "pathology of each variant");
  w.bytes("/grid/variant_regulation", reg, "tone.regulation of each variant (1 = on)");
  w.strings("/grid/variant_name", names, "");
}

void write_mesh_group(Writer& w, const TableMesh& M) {
  auto g = w.group("/mesh");
  std::vector<double> nodes(2 * M.num_nodes());
  for (int a = 0; a < M.num_nodes(); ++a) {
    nodes[2 * a] = M.nodes(0, a);
    nodes[2 * a + 1] = M.nodes(1, a);
  }
  w.doubles("/mesh/nodes", nodes, M.num_nodes(), 2, "m", "reference (unloaded) node coordinates x, y");
  std::vector<int> el(4 * M.num_elements());
  for (int e = 0; e < M.num_elements(); ++e)
    for (int k = 0; k < 4; ++k) el[4 * e + k] = M.elements(k, e);
  w.ints("/mesh/elements", el, M.num_elements(), 4, "bilinear quadrilaterals, node indices, counter-clockwise");
  std::vector<int> tissue;
  for (const auto& tv : M.tissue) tissue.insert(tissue.end(), tv.begin(), tv.end());
  w.ints("/mesh/tissue", tissue, M.tissue.size(), M.num_elements(), "per variant and element: 0 media, 1 adventitia, 2 calcified");
  w.ints("/mesh/intima_nodes", M.intima_nodes, M.intima_nodes.size(), 0, "lumen boundary nodes, counter-clockwise");
  w.ints("/mesh/structure", {M.n_circumferential, M.n_radial, M.n_radial_media}, 3, 0,
         "n_circumferential, n_radial, n_radial_media (node (i,j) = j * n_circumferential + i)");
}

// The per-point fields of a table as the columns of /points and /transient (rows of points not done are zero).
struct PointColumns {
  std::vector<double> no, pm, c_no, c_ros, la, ls, sp, sa, fit, rms, nom, rosm, lam, ua;
  std::vector<int> var, stats;
  std::vector<double> tw, trms, trw;
  std::vector<int> trows;
  std::vector<std::uint8_t> has_tr;

  PointColumns(int np, int nn, int ne, int ns)
      : no(np), pm(np), c_no(std::size_t(np) * nn, 0.0), c_ros(c_no.size(), 0.0), la(std::size_t(np) * ne, 0.0),
        ls(la.size(), 0.0), sp(std::size_t(np) * ns, 0.0), sa(sp.size(), 0.0), fit(std::size_t(np) * 4, 0.0),
        rms(np, 0.0), nom(np, 0.0), rosm(np, 0.0), lam(np, 0.0), ua(np, 0.0), var(np),
        stats(std::size_t(np) * kStatsColumns, 0), tw(std::size_t(np) * kTransientRates, 0.0), trms(np, 0.0),
        trw(std::size_t(np) * kMaxTransientRows * kTransientRates, 0.0), trows(np, 0), has_tr(np, 0) {}

  // Row i from point P (nn nodes, ne elements, ns sweep points).
  void set(int i, const PointData& P, int nn, int ne, int ns) {
    auto copy = [&](const std::vector<double>& src, std::vector<double>& dst, int n, const char* what) {
      if (static_cast<int>(src.size()) != n)
        throw InternalError(std::string("write_table: point field ") + what + " has the wrong size");
      std::copy(src.begin(), src.end(), dst.begin() + std::size_t(i) * n);
    };
    copy(P.c_no, c_no, nn, "c_no");
    copy(P.c_ros, c_ros, nn, "c_ros");
    copy(P.lambda_a, la, ne, "lambda_a");
    copy(P.lambda_s, ls, ne, "lambda_s");
    copy(P.sweep_pressure, sp, ns, "sweep_pressure");
    copy(P.sweep_area, sa, ns, "sweep_area");
    const Eq27::Array f = P.fit.to_array();
    std::copy(f.begin(), f.end(), fit.begin() + 4 * i);
    rms[i] = P.fit_rms;
    nom[i] = P.media.no_ratio;
    rosm[i] = P.media.ros_ratio;
    lam[i] = P.media.lambda_a;
    ua[i] = P.unloaded_area;
    const int s[kStatsColumns] = {P.stats.tone_iterations, P.stats.chem_iterations, P.stats.fe_iterations,
                                  P.stats.fit_evaluations};
    std::copy(s, s + kStatsColumns, stats.begin() + kStatsColumns * i);
    has_tr[i] = P.has_transient ? 1 : 0;
    std::copy(P.transient_weights, P.transient_weights + kTransientRates, tw.begin() + std::size_t(kTransientRates) * i);
    trms[i] = P.transient_rms;
    trows[i] = P.transient_rows;
    std::copy(&P.transient_row_weights[0][0], &P.transient_row_weights[0][0] + kMaxTransientRows * kTransientRates,
              trw.begin() + std::size_t(kMaxTransientRows * kTransientRates) * i);
  }
};

PointColumns point_columns(const TableData& t) {
  const Grid& G = t.grid;
  const int np = G.num_points(), nn = t.mesh.num_nodes(), ne = t.mesh.num_elements(), ns = t.n_sweep;
  PointColumns c(np, nn, ne, ns);
  for (int i = 0; i < np; ++i) {
    c.no[i] = G.no_ratio[G.no_of(i)];
    c.pm[i] = G.mean_pressure[G.pressure_of(i)];
    c.var[i] = G.variant_of(i);
    if (t.done[i]) c.set(i, t.points[i], nn, ne, ns);
  }
  return c;
}

// /points and, while /points is open, /transient.
void write_points_groups(Writer& w, const TableData& t) {
  auto g = w.group("/points");
  const int np = t.grid.num_points(), nn = t.mesh.num_nodes(), ne = t.mesh.num_elements(), ns = t.n_sweep;
  const PointColumns c = point_columns(t);
  w.bytes("/points/done", t.done, "1 = the point was computed (rows of points not done are zero)");
  w.doubles("/points/no_ratio", c.no, np, 0, "1", "N of each point");
  w.doubles("/points/mean_pressure", c.pm, np, 0, "Pa", "p_mean of each point");
  w.ints("/points/variant", c.var, np, 0, "variant index of each point (into /grid/variant_*)");
  w.doubles("/points/c_no", c.c_no, np, nn, "mol/m^3", "steady NO concentration C_NO at the nodes (material, Eq. 22a)", true);
  w.doubles("/points/c_ros", c.c_ros, np, nn, "mol/m^3", "steady ROS concentration C_ROS at the nodes (Eq. 22b)", true);
  w.doubles("/points/lambda_a", c.la, np, ne, "1", "SMC active stretch per element (Eq. 25; 1 without SMC)", true);
  w.doubles("/points/lambda_s", c.ls, np, ne, "1", "collagen inelastic stretch per element (Eq. 26)", true);
  w.doubles("/points/sweep_pressure", c.sp, np, ns, "Pa", "sweep pressures p_k = k p_max / n_p");
  w.doubles("/points/sweep_area", c.sa, np, ns, "m^2", "FE lumen area at p_k");
  w.doubles("/points/fit", c.fit, np, 4, "m^2, 1, Pa, m^2", "Eq. 27 coefficients a, b, c, d (columns)");
  w.doubles("/points/fit_rms", c.rms, np, 0, "m^2", "rms of A_fit(p_k) - A_k");
  w.doubles("/points/no_media_mean", c.nom, np, 0, "1", "area mean of C_NO / C_NO^b over the healthy media");
  w.doubles("/points/ros_media_mean", c.rosm, np, 0, "1", "area mean of C_ROS / C_ROS^b over the healthy media");
  w.doubles("/points/lambda_a_media_mean", c.lam, np, 0, "1", "area mean of lambda_a over the healthy media");
  w.doubles("/points/unloaded_area", c.ua, np, 0, "m^2", "FE lumen area at p = 0");
  w.ints("/points/iterations", c.stats, np, kStatsColumns,
         "tone fixed-point iterations, chemistry Newton iterations, FE Newton iterations, fit evaluations");
  auto gt = w.group("/transient");
  w.doubles("/transient/rates", transient_rates(), kTransientRates, 0, "1/s", "rates r_k of the first-order lags");
  w.bytes("/transient/has_weights", c.has_tr, "1 = the point holds a step-response fit (one per variant and p_mean)");
  w.doubles("/transient/weights", c.tw, np, kTransientRates, "1",
            "weights w_k (sum 1) of the normalised media-mean NO step response sum_k w_k (1 - exp(-r_k t))");
  w.doubles("/transient/rms", c.trms, np, 0, "1", "rms misfit of that fit (normalised response)");
  w.ints("/transient/rows", c.trows, np, 0, "radial media element rows with their own lag weights");
  w.doubles("/transient/row_weights", c.trw, np, kMaxTransientRows * kTransientRates, "1",
            "per row j (intima j = 0) the weights w_jk of its mean element NO step response, j-major");
}

void write_surrogate_group(Writer& w, const TableData& t) {
  const Grid& G = t.grid;
  if (t.lines.size() != G.variants.size() * G.mean_pressure.size())
    throw InternalError("write_table: one surrogate line per variant and p_mean node expected");
  auto g = w.group("/surrogate");
  std::vector<int> start = {0}, kstart = {0}, kinks;
  std::vector<double> no, coef;
  std::vector<std::uint8_t> refit;
  for (const auto& L : t.lines) {
    for (std::size_t k = 0; k < L.no_ratio.size(); ++k) {
      no.push_back(L.no_ratio[k]);
      coef.insert(coef.end(), L.coef[k].begin(), L.coef[k].end());
      refit.push_back(L.refit[k]);
    }
    start.push_back(static_cast<int>(no.size()));
    kinks.insert(kinks.end(), L.kinks.begin(), L.kinks.end());
    kstart.push_back(static_cast<int>(kinks.size()));
  }
  w.ints("/surrogate/line_start", start, start.size(), 0,
         "line l = variant * n_mean_pressure + j_pressure holds nodes line_start[l] .. line_start[l+1]-1");
  w.doubles("/surrogate/no_ratio", no, no.size(), 0, "1", "N of each node of the lines");
  w.doubles("/surrogate/coefficients", coef, no.size(), 4, "m^2, 1, 1/Pa, m^2",
            "constrained Eq. 27 fit as a, b, s = b/c, d (A = a / (1 + exp(b - s p)) + d)");
  w.bytes("/surrogate/refit", refit, "0 = FE node (the full model's fit), 1 = fit of PCHIP-interpolated FE sweep areas");
  w.ints("/surrogate/kink_start", kstart, kstart.size(), 0, "kinks of line l: kinks[kink_start[l] .. kink_start[l+1]-1]");
  w.ints("/surrogate/kinks", kinks, kinks.size(), 0,
         "node index within its line where b reaches its bound (c > 0 constraint active on one side)");
}

void write_build_group(Writer& w, const TableData& t) {
  const int np = t.grid.num_points();
  auto g = w.group("/build");
  std::vector<double> sec = t.point_seconds;
  sec.resize(np, 0.0);
  w.doubles("/build/point_seconds", sec, np, 0, "s", "wall time per point (machine dependent, not reproducible)");
  w.doubles("/build/build_seconds", {t.build_seconds}, 1, 0, "s", "wall time of the build (not reproducible)");
}

}  // namespace

void write_table(const std::string& path, const TableData& t) {
  h5::QuietErrors quiet;
  const int np = t.grid.num_points();
  if (static_cast<int>(t.points.size()) != np || static_cast<int>(t.done.size()) != np)
    throw InternalError("write_table: points/done sizes differ from the grid");
  const h5::Handle fapl = in_memory_fapl();  // assembled in memory, saved by save_h5_image (checked writes)
  const h5::File file =
      h5::File::create(path, write_report(path),
                       "table " + path + ": cannot create the file (directory missing or not writable?)", fapl.get());
  Writer w{file};
  write_root_attributes(w, t);
  write_parameters_group(w, t);
  write_grid_group(w, t.grid);
  write_mesh_group(w, t.mesh);
  write_points_groups(w, t);
  if (!t.lines.empty()) write_surrogate_group(w, t);
  write_build_group(w, t);
  file.flush("table " + path + ": flush failed (out of memory?)");
  w.attr(kChecksumAttribute, data_checksum(file));  // over the datasets as stored
  save_h5_image(file, path, "table " + path);
}

// ---- read -----------------------------------------------------------------------------------------
namespace {

constexpr long long kMaxPoints = 10'000'000;  // grid points a table may declare (crafted axes)

h5::File open_table_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError("table " + path + ": no such file (build one with `vasotone tables build`)");
  if (!S_ISREG(st.st_mode)) throw InputError("table " + path + ": not a regular file");
  if (!h5::is_hdf5(path)) throw InputError("table " + path + ": not an HDF5 file, or truncated (no valid superblock)");
  return h5::File::open(path, h5::File::Mode::read, read_report(path),
                        "table " + path + ": cannot open as HDF5 (truncated or damaged file?)");
}

// The data checksum (when present: accept_table_without_checksum) and the parameter hash recomputed from the
// stored parameter text, which must also agree with the full parameter text of the build.
void verify_integrity(const Reader& r, const TableData& t) {
  if (r.has_attr(kChecksumAttribute)) {
    const std::string stored = r.attr_string(kChecksumAttribute), actual = data_checksum(r.file);
    if (stored != actual)
      r.fail("data checksum mismatch (stored " + stored + ", data " + actual + "): the file was damaged or edited");
  } else if (!accept_table_without_checksum()) {
    r.fail(std::string("attribute /") + kChecksumAttribute + " missing (rebuild the table with this vasotone)");
  }
  if (hash::fnv1a_hex(t.hashed_canonical) != t.parameter_hash)
    r.fail("attribute /parameter_hash " + t.parameter_hash + " is not the hash of /parameters/hashed (" +
           hash::fnv1a_hex(t.hashed_canonical) + "): forged or damaged");
  // Every hashed line is a line of the build's full parameter text, except the two keys the variant axis sets.
  std::istringstream hashed(t.hashed_canonical);
  std::string line;
  std::getline(hashed, line);  // "vasotone-local-model"
  const std::string all = "\n" + t.parameters_canonical;
  while (std::getline(hashed, line)) {
    if (line.rfind("calcification.enabled=", 0) == 0 || line.rfind("tone.regulation=", 0) == 0) continue;
    if (all.find("\n" + line + "\n") == std::string::npos)
      r.fail("/parameters/hashed line '" + line + "' is not in /parameters/canonical: forged or damaged");
  }
}

void read_grid(const Reader& r, Grid& G) {
  G.no_ratio = r.doubles("/grid/no_ratio", r.length("/grid/no_ratio"));
  G.mean_pressure = r.doubles("/grid/mean_pressure", r.length("/grid/mean_pressure"));
  const auto path_names = r.strings("/grid/variant_pathology");
  const hsize_t nv = path_names.size();
  const auto reg = r.read<std::uint8_t>("/grid/variant_regulation", nv, 0);
  try {
    for (hsize_t v = 0; v < nv; ++v) G.variants.push_back({grid_pathology(path_names[v]), reg[v] != 0});
    G.validate();
  } catch (const InputError& e) {
    r.fail(std::string("invalid axes: ") + e.what());
  }
  if (double(nv) * double(G.mean_pressure.size()) * double(G.no_ratio.size()) > double(kMaxPoints))
    r.fail("the axes declare more than " + std::to_string(kMaxPoints) + " points");
}

void read_mesh(const Reader& r, TableMesh& M, hsize_t nv) {
  const auto structure = r.ints("/mesh/structure", 3);
  M.n_circumferential = structure[0];
  M.n_radial = structure[1];
  M.n_radial_media = structure[2];
  {
    const auto d = r.open("/mesh/nodes").dims();
    if (d.size() != 2 || d[1] != 2) r.fail("dataset /mesh/nodes must be n_nodes x 2");
    const auto nodes = r.doubles("/mesh/nodes", d[0], 2);
    M.nodes.resize(2, static_cast<Eigen::Index>(d[0]));
    for (hsize_t a = 0; a < d[0]; ++a) {
      M.nodes(0, a) = nodes[2 * a];
      M.nodes(1, a) = nodes[2 * a + 1];
    }
    if (!M.nodes.allFinite()) r.fail("dataset /mesh/nodes holds a non-finite coordinate");
  }
  {
    const auto d = r.open("/mesh/elements").dims();
    if (d.size() != 2 || d[1] != 4) r.fail("dataset /mesh/elements must be n_elements x 4");
    const auto el = r.ints("/mesh/elements", d[0], 4);
    M.elements.resize(4, static_cast<Eigen::Index>(d[0]));
    for (hsize_t e = 0; e < d[0]; ++e)
      for (int k = 0; k < 4; ++k) {
        M.elements(k, e) = el[4 * e + k];
        if (el[4 * e + k] < 0 || el[4 * e + k] >= M.num_nodes()) r.fail("dataset /mesh/elements: node index out of range");
      }
  }
  const int nc = M.n_circumferential, nr = M.n_radial;
  const long long nn = M.num_nodes(), ne = M.num_elements();
  // element e lies in radial row e / nc; nodes: a periodic ring (nc per row) or an open strip (nc + 1 per row)
  if (nc < 1 || nr < 1 || M.n_radial_media < 1 || M.n_radial_media > nr || ne != (long long)nc * nr ||
      (nn != (long long)nc * (nr + 1) && nn != (long long)(nc + 1) * (nr + 1)))
    r.fail("dataset /mesh/structure (" + std::to_string(nc) + ", " + std::to_string(nr) + ", " +
           std::to_string(M.n_radial_media) + ") does not describe the " + std::to_string(nn) + " nodes and " +
           std::to_string(ne) + " elements of /mesh");
  const auto tissue = r.ints("/mesh/tissue", nv, static_cast<hsize_t>(ne));
  M.tissue.assign(nv, std::vector<int>(ne));
  for (hsize_t v = 0; v < nv; ++v) {
    std::copy(tissue.begin() + v * ne, tissue.begin() + (v + 1) * ne, M.tissue[v].begin());
    int media = 0;
    for (long long e = 0; e < ne; ++e) {
      if (M.tissue[v][e] < 0 || M.tissue[v][e] > 2) r.fail("dataset /mesh/tissue: tag not 0, 1 or 2");
      media += M.tissue[v][e] == 0 && e / nc < M.n_radial_media;
    }
    if (media == 0) r.fail("dataset /mesh/tissue: variant " + std::to_string(v) + " has no media element");
  }
  M.intima_nodes = r.ints("/mesh/intima_nodes", r.length("/mesh/intima_nodes"));
  for (int a : M.intima_nodes)
    if (a < 0 || a >= nn) r.fail("dataset /mesh/intima_nodes: node index " + std::to_string(a) + " out of range");
}

void read_points(const Reader& r, TableData& t, bool with_fields) {
  const int np = t.grid.num_points(), nn = t.mesh.num_nodes(), ne = t.mesh.num_elements();
  t.done = r.read<std::uint8_t>("/points/done", np, 0);
  for (auto d : t.done)
    if (d > 1) r.fail("dataset /points/done holds a value other than 0 or 1");
  {
    const auto d = r.open("/points/sweep_pressure").dims();
    if (d.size() != 2 || d[0] != static_cast<hsize_t>(np) || d[1] < 2 || d[1] > 100000)
      r.fail("dataset /points/sweep_pressure must be n_points x n_sweep (2 <= n_sweep <= 100000)");
    t.n_sweep = static_cast<int>(d[1]);
  }
  const int ns = t.n_sweep;
  const auto sp = r.doubles("/points/sweep_pressure", np, ns), sa = r.doubles("/points/sweep_area", np, ns),
             fit = r.doubles("/points/fit", np, 4), rms = r.doubles("/points/fit_rms", np),
             nom = r.doubles("/points/no_media_mean", np), rosm = r.doubles("/points/ros_media_mean", np),
             lam = r.doubles("/points/lambda_a_media_mean", np), ua = r.doubles("/points/unloaded_area", np);
  const auto stats = r.ints("/points/iterations", np, kStatsColumns);
  {  // the per-point copies of the axes must be the grid's (they are what h5py users read)
    const auto no = r.doubles("/points/no_ratio", np), pm = r.doubles("/points/mean_pressure", np);
    const auto var = r.ints("/points/variant", np);
    const Grid& G = t.grid;
    for (int i = 0; i < np; ++i)
      if (!(no[i] == G.no_ratio[G.no_of(i)]) || !(pm[i] == G.mean_pressure[G.pressure_of(i)]) || var[i] != G.variant_of(i))
        r.fail("datasets /points/no_ratio, mean_pressure, variant disagree with /grid at point " + std::to_string(i));
  }
  std::vector<double> c_no, c_ros, la, ls;
  if (with_fields) {
    c_no = r.doubles("/points/c_no", np, nn);
    c_ros = r.doubles("/points/c_ros", np, nn);
    la = r.doubles("/points/lambda_a", np, ne);
    ls = r.doubles("/points/lambda_s", np, ne);
  } else {
    for (const char* name : {"/points/c_no", "/points/c_ros", "/points/lambda_a", "/points/lambda_s"}) r.open(name);
  }
  t.points.resize(np);
  for (int i = 0; i < np; ++i) {
    PointData& P = t.points[i];
    P.sweep_pressure.assign(sp.begin() + std::size_t(i) * ns, sp.begin() + std::size_t(i + 1) * ns);
    P.sweep_area.assign(sa.begin() + std::size_t(i) * ns, sa.begin() + std::size_t(i + 1) * ns);
    P.fit = Eq27::from_array({fit[4 * i], fit[4 * i + 1], fit[4 * i + 2], fit[4 * i + 3]});
    P.fit_rms = rms[i];
    P.media.no_ratio = nom[i];
    P.media.ros_ratio = rosm[i];
    P.media.lambda_a = lam[i];
    P.unloaded_area = ua[i];
    P.stats = {stats[kStatsColumns * i], stats[kStatsColumns * i + 1], stats[kStatsColumns * i + 2],
               stats[kStatsColumns * i + 3]};
    if (with_fields) {
      P.c_no.assign(c_no.begin() + std::size_t(i) * nn, c_no.begin() + std::size_t(i + 1) * nn);
      P.c_ros.assign(c_ros.begin() + std::size_t(i) * nn, c_ros.begin() + std::size_t(i + 1) * nn);
      P.lambda_a.assign(la.begin() + std::size_t(i) * ne, la.begin() + std::size_t(i + 1) * ne);
      P.lambda_s.assign(ls.begin() + std::size_t(i) * ne, ls.begin() + std::size_t(i + 1) * ne);
    }
  }
}

void read_transient(const Reader& r, TableData& t) {
  const int np = t.grid.num_points();
  const auto rates = r.doubles("/transient/rates", r.length("/transient/rates"));
  if (rates != transient_rates())
    r.fail("dataset /transient/rates differs from this vasotone's lag rates (schema " + std::to_string(kSchemaVersion) + ")");
  const auto has = r.read<std::uint8_t>("/transient/has_weights", np, 0);
  const auto tw = r.doubles("/transient/weights", np, kTransientRates);
  const auto trms = r.doubles("/transient/rms", np);
  const auto trows = r.ints("/transient/rows", np);
  const auto trw = r.doubles("/transient/row_weights", np, kMaxTransientRows * kTransientRates);
  for (int i = 0; i < np; ++i) {
    PointData& P = t.points[i];
    P.has_transient = has[i] != 0;
    std::copy(tw.begin() + std::size_t(kTransientRates) * i, tw.begin() + std::size_t(kTransientRates) * (i + 1),
              P.transient_weights);
    P.transient_rms = trms[i];
    if (trows[i] < 0 || trows[i] > kMaxTransientRows)
      r.fail("dataset /transient/rows: " + std::to_string(trows[i]) + " at point " + std::to_string(i) +
             " is outside 0.." + std::to_string(kMaxTransientRows));
    P.transient_rows = trows[i];
    std::copy(trw.begin() + std::size_t(kMaxTransientRows * kTransientRates) * i,
              trw.begin() + std::size_t(kMaxTransientRows * kTransientRates) * (i + 1), &P.transient_row_weights[0][0]);
  }
}

// An index dataset of n_lines + 1 offsets: starts at 0, non-decreasing (checked before anything is indexed).
std::vector<int> read_offsets(const Reader& r, const std::string& name, hsize_t n_lines) {
  const auto start = r.ints(name, n_lines + 1);
  if (start.front() != 0) r.fail("dataset " + name + " must start at 0");
  for (std::size_t l = 1; l < start.size(); ++l)
    if (start[l] < start[l - 1]) r.fail("dataset " + name + " must be non-decreasing (entry " + std::to_string(l) + ")");
  return start;
}

void read_surrogate(const Reader& r, TableData& t) {
  const hsize_t n_lines = t.grid.variants.size() * t.grid.mean_pressure.size();
  const auto start = read_offsets(r, "/surrogate/line_start", n_lines);
  const hsize_t total = static_cast<hsize_t>(start.back());
  const auto no = r.doubles("/surrogate/no_ratio", total);
  const auto coef = r.doubles("/surrogate/coefficients", total, 4);
  const auto refit = r.read<std::uint8_t>("/surrogate/refit", total, 0);
  const auto kstart = read_offsets(r, "/surrogate/kink_start", n_lines);
  const auto kinks = r.ints("/surrogate/kinks", static_cast<hsize_t>(kstart.back()));
  for (hsize_t l = 0; l < n_lines; ++l) {
    SurrogateLine L;
    if (start[l + 1] - start[l] < 1) r.fail("surrogate line " + std::to_string(l) + " is empty");
    for (int k = start[l]; k < start[l + 1]; ++k) {
      L.no_ratio.push_back(no[k]);
      L.coef.push_back({coef[4 * k], coef[4 * k + 1], coef[4 * k + 2], coef[4 * k + 3]});
      if (refit[k] > 1) r.fail("dataset /surrogate/refit holds a value other than 0 or 1");
      L.refit.push_back(refit[k]);
      if (k > start[l] && !(no[k] > no[k - 1])) r.fail("surrogate line " + std::to_string(l) + ": N not increasing");
    }
    for (int k = kstart[l]; k < kstart[l + 1]; ++k) {
      if (kinks[k] < 0 || kinks[k] >= start[l + 1] - start[l]) r.fail("surrogate kink index out of range");
      L.kinks.push_back(kinks[k]);
    }
    t.lines.push_back(std::move(L));
  }
}

// Every value a reader uses is finite; the ones it divides by or takes logs of are positive.
void validate_values(const Reader& r, const TableData& t) {
  auto finite = [&](const std::vector<double>& v, const std::string& name, int i) {
    for (double x : v)
      if (!std::isfinite(x))
        r.fail("dataset " + name + ": non-finite value" + (i >= 0 ? " at point " + std::to_string(i) : std::string()));
  };
  for (int i = 0; i < t.grid.num_points(); ++i) {
    const PointData& P = t.points[i];
    const std::string at = " at point " + std::to_string(i);
    finite(P.sweep_pressure, "/points/sweep_pressure", i);
    finite(P.sweep_area, "/points/sweep_area", i);
    finite(P.c_no, "/points/c_no", i);
    finite(P.c_ros, "/points/c_ros", i);
    finite(P.lambda_a, "/points/lambda_a", i);
    finite(P.lambda_s, "/points/lambda_s", i);
    finite({P.fit.a, P.fit.b, P.fit.c, P.fit.d}, "/points/fit", i);
    finite({P.fit_rms, P.unloaded_area}, "/points/fit_rms or /points/unloaded_area", i);
    finite({P.media.no_ratio, P.media.ros_ratio, P.media.lambda_a}, "/points/*_media_mean", i);
    finite({P.transient_rms}, "/transient/rms", i);
    finite(std::vector<double>(P.transient_weights, P.transient_weights + kTransientRates), "/transient/weights", i);
    finite(std::vector<double>(&P.transient_row_weights[0][0], &P.transient_row_weights[0][0] + kMaxTransientRows * kTransientRates),
           "/transient/row_weights", i);
    if (!t.done[i]) continue;
    if (!(P.fit.c > 0)) r.fail("dataset /points/fit: c <= 0" + at);
    if (P.media.no_ratio < 0 || P.media.ros_ratio < 0 || !(P.media.lambda_a > 0))
      r.fail("dataset /points/*_media_mean: negative NO/ROS ratio or lambda_a <= 0" + at);
    if (!(P.unloaded_area > 0)) r.fail("dataset /points/unloaded_area: not positive" + at);
  }
  finite(t.point_seconds, "/build/point_seconds", -1);
  finite({t.build_seconds}, "/build/build_seconds", -1);
  for (std::size_t l = 0; l < t.lines.size(); ++l) {
    finite(t.lines[l].no_ratio, "/surrogate/no_ratio (line " + std::to_string(l) + ")", -1);
    for (const auto& c : t.lines[l].coef)
      finite({c[0], c[1], c[2], c[3]}, "/surrogate/coefficients (line " + std::to_string(l) + ")", -1);
  }
}

// Values that are finite but cannot be what a build writes (a sealed but implausible table): the variants' tissue
// against their pathology, the lag weights (non-negative, summing to 1 where fitted), the sweep (pressures from 0,
// increasing; areas positive) and every surrogate node's lumen law positive and finite over the sweep range.
void validate_plausible(const Reader& r, const TableData& t) {
  const Grid& G = t.grid;
  for (std::size_t v = 0; v < G.variants.size(); ++v) {  // (a calcified wall may tabulate without its stiff sector)
    const auto& tissue = t.mesh.tissue[v];
    if (G.variants[v].pathology == Pathology::Healthy && std::count(tissue.begin(), tissue.end(), 2) > 0)
      r.fail("dataset /mesh/tissue: variant " + std::to_string(v) + " (" + G.variants[v].name() +
             ") has calcified elements (variants swapped or mislabelled?)");
  }
  auto weights = [&](const double* w, const std::string& name, int i) {
    double sum = 0;
    for (int k = 0; k < kTransientRates; ++k) {
      if (w[k] < 0) r.fail("dataset " + name + ": negative weight at point " + std::to_string(i));
      sum += w[k];
    }
    if (!(std::abs(sum - 1.0) <= 1e-6))
      r.fail("dataset " + name + ": weights sum to " + std::to_string(sum) + ", not 1, at point " + std::to_string(i));
  };
  double p_max = 0;
  for (int i = 0; i < G.num_points(); ++i) {
    const PointData& P = t.points[i];
    if (!t.done[i]) continue;
    if (P.has_transient) {
      weights(P.transient_weights, "/transient/weights", i);
      for (int j = 0; j < P.transient_rows; ++j) weights(P.transient_row_weights[j], "/transient/row_weights", i);
    }
    for (std::size_t k = 0; k < P.sweep_pressure.size(); ++k) {
      if (k == 0 ? P.sweep_pressure[0] != 0 : !(P.sweep_pressure[k] > P.sweep_pressure[k - 1]))
        r.fail("dataset /points/sweep_pressure: not 0, p_1, ... increasing at point " + std::to_string(i));
      if (!(P.sweep_area[k] > 0)) r.fail("dataset /points/sweep_area: area <= 0 at point " + std::to_string(i));
    }
    p_max = std::max(p_max, P.sweep_pressure.empty() ? 0.0 : P.sweep_pressure.back());
  }
  for (std::size_t l = 0; l < t.lines.size(); ++l)
    for (const auto& c : t.lines[l].coef)
      for (double p : {0.0, p_max}) {  // A(p) = a / (1 + exp(b - s p)) + d, monotone in p
        const double A = c[0] / (1.0 + std::exp(c[1] - c[2] * p)) + c[3];
        if (!(A > 0) || !std::isfinite(A))
          r.fail("dataset /surrogate/coefficients (line " + std::to_string(l) + "): the lumen area at " +
                 std::to_string(p / units::mmHg) + " mmHg is " + (std::isfinite(A) ? "not positive" : "not finite") +
                 " (" + std::to_string(A) + " m^2)");
      }
}

}  // namespace

std::vector<double> read_point_field(const std::string& path, const std::string& name, int n_points, int columns) {
  h5::QuietErrors quiet;
  const h5::File file = open_table_file(path);
  const Reader r{file};
  auto v = r.doubles(name, static_cast<hsize_t>(n_points), static_cast<hsize_t>(columns));
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k])) r.fail("dataset " + name + ": non-finite value at point " + std::to_string(k / std::max(columns, 1)));
  return v;
}

TableData read_table(const std::string& path, bool with_fields) {
  h5::QuietErrors quiet;
  const h5::File file = open_table_file(path);
  const Reader r{file};
  TableData t;
  if (!r.has_attr("schema_version")) r.fail("attribute /schema_version missing: not a vasotone table");
  t.schema_version = static_cast<int>(r.attr_int("schema_version"));
  if (t.schema_version != kSchemaVersion)
    r.fail("schema version " + std::to_string(t.schema_version) + ", this vasotone reads version " +
           std::to_string(kSchemaVersion) + " (rebuild the table with this version)");
  t.vasotone_version = r.attr_string("vasotone_version");
  t.build_time = r.attr_string("build_time");
  t.parameter_hash = r.attr_string("parameter_hash");
  t.shard = r.attr_string("shard");
  t.parameters_canonical = r.text("/parameters/canonical");
  t.parameters_json = r.text("/parameters/json");
  t.hashed_canonical = r.text("/parameters/hashed");
  read_grid(r, t.grid);
  read_mesh(r, t.mesh, t.grid.variants.size());
  read_points(r, t, with_fields);
  read_transient(r, t);
  if (r.exists("/surrogate/line_start")) {
    read_surrogate(r, t);
  } else if (t.complete()) {
    r.fail("dataset /surrogate/line_start missing (schema " + std::to_string(kSchemaVersion) + ", see docs/tables.md)");
  }
  const int np = t.grid.num_points();
  if (r.exists("/build/point_seconds")) t.point_seconds = r.doubles("/build/point_seconds", np);
  if (r.exists("/build/build_seconds")) t.build_seconds = r.doubles("/build/build_seconds", 1)[0];
  verify_integrity(r, t);  // after the structure (a missing dataset is named as such), before the values
  validate_values(r, t);
  validate_plausible(r, t);
  const long long complete = r.attr_int("complete");
  if ((complete != 0) != t.complete())
    r.fail("attribute /complete = " + std::to_string(complete) + " contradicts /points/done (" +
           std::to_string(t.points_done()) + " of " + std::to_string(np) + " points done)");
  return t;
}

}  // namespace vasotone::table
