// HDF5 reading and writing of the reduced transient model (runtime/reduced_transient_data.h).
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "common/errors.h"
#include "common/h5_image.h"
#include "common/table_checksum.h"
#include "common/table_io.h"
#include "runtime/reduced_transient_data.h"

namespace vasotone {

namespace {
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Handle {  // closes an HDF5 object
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id >= 0 && close) close(id);
  }
  bool ok() const { return id >= 0; }
};

struct Out {
  std::string path;
  void fail(const std::string& what) const { throw IoError("table " + path + ": cannot write /reduced " + what); }
  void matrix(hid_t g, const std::string& name, const Eigen::MatrixXd& m, const char* units) const {
    const RowMatrix r = m;
    const hsize_t dims[2] = {static_cast<hsize_t>(r.rows()), static_cast<hsize_t>(r.cols())};
    Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose);
    Handle d(H5Dcreate2(g, name.c_str(), H5T_IEEE_F64LE, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
    if (!d.ok() || (r.size() > 0 && H5Dwrite(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r.data()) < 0))
      fail("dataset " + name);
    string_attr(d.id, "units", units);
  }
  void vector(hid_t g, const std::string& name, const std::vector<double>& v, const char* units) const {
    matrix(g, name, Eigen::Map<const Eigen::MatrixXd>(v.data(), 1, static_cast<Eigen::Index>(v.size())), units);
  }
  void string_attr(hid_t obj, const char* name, const std::string& value) const {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.id, std::max<std::size_t>(1, value.size()));
    H5Tset_strpad(type.id, H5T_STR_NULLTERM);
    H5Tset_cset(type.id, H5T_CSET_UTF8);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle a(H5Acreate2(obj, name, type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    std::string buf = value;
    buf.resize(std::max<std::size_t>(1, value.size()), '\0');
    if (!a.ok() || H5Awrite(a.id, type.id, buf.data()) < 0) fail(std::string("attribute ") + name);
  }
  void double_attr(hid_t obj, const char* name, double value) const {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle a(H5Acreate2(obj, name, H5T_IEEE_F64LE, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!a.ok() || H5Awrite(a.id, H5T_NATIVE_DOUBLE, &value) < 0) fail(std::string("attribute ") + name);
  }
};

std::vector<double> flatten(const std::vector<Eigen::VectorXd>& v) {
  std::vector<double> out;
  for (const auto& x : v) out.insert(out.end(), x.data(), x.data() + x.size());
  return out;
}

void write_variant(const Out& o, hid_t root, const ReducedVariant& r) {
  const std::string name = "v" + std::to_string(r.variant);
  Handle g(H5Gcreate2(root, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.ok()) o.fail("group " + name);
  const ReducedChemistryBasis& B = r.basis;
  o.double_attr(g.id, "variant", r.variant);
  o.double_attr(g.id, "training_steps", r.training_steps);
  o.double_attr(g.id, "training_seconds", r.training_seconds);
  o.vector(g.id, "constants", {B.D_no, B.D_ros, B.eta, B.K_r, B.K_n, B.media_no_lift}, "m^2/s, m^2/s, 1/s, 1/s, 1/s, 1");
  o.matrix(g.id, "C", B.C, "1");
  o.vector(g.id, "T_u", B.T_u, "1/m^2");
  o.vector(g.id, "T_v", B.T_v, "1/m^2");
  o.matrix(g.id, "beta_u", B.beta_u.transpose(), "1/s");
  o.matrix(g.id, "beta_v", B.beta_v.transpose(), "1/s");
  o.matrix(g.id, "element_no", B.element_no, "1");
  o.matrix(g.id, "element_no_lift", B.element_no_lift.transpose(), "1");
  o.matrix(g.id, "media_no", B.media_no, "1");
  o.matrix(g.id, "media_ros", B.media_ros, "1");
  o.matrix(g.id, "Phi", r.Phi, "1/m");
  o.matrix(g.id, "Psi", r.Psi, "1/m");
  o.matrix(g.id, "mass", r.mass.transpose(), "m^2");
  o.matrix(g.id, "lift", r.lift.transpose(), "1");
  o.matrix(g.id, "media_weight", r.media_weight.transpose(), "1");
  std::vector<Eigen::VectorXd> su, sv, sg;
  for (const auto& d : r.diffusion) {
    su.push_back(Eigen::Map<const Eigen::VectorXd>(d.S_u.data(), d.S_u.size()));
    sv.push_back(Eigen::Map<const Eigen::VectorXd>(d.S_v.data(), d.S_v.size()));
    sg.push_back(d.s_g);
  }
  o.vector(g.id, "diffusion_S_u", flatten(su), "1/m^2");
  o.vector(g.id, "diffusion_S_v", flatten(sv), "1/m^2");
  o.vector(g.id, "diffusion_s_g", flatten(sg), "1/m^2");
  o.vector(g.id, "steady", flatten(r.steady), "m");
  const LambdaAreaMap& M = r.map;
  std::vector<double> el(M.elements.begin(), M.elements.end());
  o.vector(g.id, "map_elements", el, "1");
  o.matrix(g.id, "map_mean", M.mean.transpose(), "1");
  o.matrix(g.id, "map_modes", M.modes, "1");
  o.matrix(g.id, "map_centers", M.centers, "1");
  o.matrix(g.id, "map_rbf_weights", M.rbf_weights, "m^2");
  o.matrix(g.id, "map_poly_weights", M.poly_weights, "m^2");
  o.vector(g.id, "map_scalars", {M.length_scale, M.max_training_residual, M.max_center_spacing, M.residual_factor,
                                 M.distance_factor}, "1");
}
}  // namespace

void write_reduced(const std::string& path, const std::vector<ReducedVariant>& variants) {
  const Out o{path};
  const hid_t fapl = in_memory_fapl();
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl), H5Fclose);
  H5Pclose(fapl);
  if (!file.ok()) throw InputError("table " + path + ": cannot open to add the reduced transient model");
  if (H5Lexists(file.id, "/reduced", H5P_DEFAULT) > 0 && H5Ldelete(file.id, "/reduced", H5P_DEFAULT) < 0) o.fail("(old group)");
  {
    Handle root(H5Gcreate2(file.id, "/reduced", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!root.ok()) o.fail("group");
    o.double_attr(root.id, "reduced_version", kReducedVersion);
    for (const ReducedVariant& r : variants) write_variant(o, root.id, r);
  }
  if (H5Aexists(file.id, table::kChecksumAttribute) > 0) H5Adelete(file.id, table::kChecksumAttribute);
  if (H5Fflush(file.id, H5F_SCOPE_GLOBAL) < 0) o.fail("(flush)");
  o.string_attr(file.id, table::kChecksumAttribute, table::data_checksum(file.id, path));
  const std::string partial = path + ".reduced.partial";
  std::filesystem::remove(partial);
  save_h5_image(file.id, partial, path);
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) throw IoError("table " + path + ": cannot replace it (" + ec.message() + ")");
}

// ---- read ----
namespace {
struct In {
  std::string path;
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError("table " + path + ": /reduced " + what + " (rebuild it with `vasotone tables train`)");
  }
  Eigen::MatrixXd matrix(hid_t g, const std::string& name, Eigen::Index rows = -1, Eigen::Index cols = -1) const {
    if (H5Lexists(g, name.c_str(), H5P_DEFAULT) <= 0) fail("dataset " + name + " missing");
    Handle d(H5Dopen2(g, name.c_str(), H5P_DEFAULT), H5Dclose);
    Handle space(H5Dget_space(d.id), H5Sclose);
    if (!d.ok() || !space.ok() || H5Sget_simple_extent_ndims(space.id) != 2) fail("dataset " + name + " is not a matrix");
    hsize_t dims[2] = {0, 0};
    H5Sget_simple_extent_dims(space.id, dims, nullptr);
    if (dims[0] > 100'000'000ULL || dims[1] > 100'000'000ULL || dims[0] * dims[1] > 200'000'000ULL)
      fail("dataset " + name + " is too large");
    const auto r = static_cast<Eigen::Index>(dims[0]), c = static_cast<Eigen::Index>(dims[1]);
    if ((rows >= 0 && r != rows) || (cols >= 0 && c != cols))
      fail("dataset " + name + " has shape " + std::to_string(r) + " x " + std::to_string(c));
    RowMatrix m(r, c);
    if (m.size() > 0 && H5Dread(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, m.data()) < 0)
      fail("dataset " + name + " unreadable");
    if (!m.allFinite()) fail("dataset " + name + " holds NaN or inf");
    return m;
  }
  std::vector<double> vector(hid_t g, const std::string& name, Eigen::Index n = -1) const {
    const Eigen::MatrixXd m = matrix(g, name, 1, n);
    return std::vector<double>(m.data(), m.data() + m.size());
  }
  double double_attr(hid_t obj, const char* name) const {
    if (H5Aexists(obj, name) <= 0) fail(std::string("attribute ") + name + " missing");
    Handle a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
    double v = 0;
    if (!a.ok() || H5Aread(a.id, H5T_NATIVE_DOUBLE, &v) < 0 || !std::isfinite(v)) fail(std::string("attribute ") + name);
    return v;
  }
};

std::vector<Eigen::VectorXd> split(const std::vector<double>& flat, std::size_t n, const In& in, const char* name) {
  if (n == 0 || flat.size() % n != 0) in.fail(std::string("dataset ") + name + " does not split into entries");
  std::vector<Eigen::VectorXd> out;
  for (std::size_t k = 0; k < flat.size(); k += n)
    out.emplace_back(Eigen::Map<const Eigen::VectorXd>(flat.data() + k, static_cast<Eigen::Index>(n)));
  return out;
}

ReducedVariant read_variant(const In& in, hid_t g) {
  ReducedVariant r;
  r.variant = static_cast<int>(in.double_attr(g, "variant"));
  r.training_steps = static_cast<int>(in.double_attr(g, "training_steps"));
  r.training_seconds = in.double_attr(g, "training_seconds");
  ReducedChemistryBasis& B = r.basis;
  const std::vector<double> c = in.vector(g, "constants", 6);
  B.D_no = c[0], B.D_ros = c[1], B.eta = c[2], B.K_r = c[3], B.K_n = c[4], B.media_no_lift = c[5];
  B.C = in.matrix(g, "C");
  const Eigen::Index ru = B.C.rows(), rv = B.C.cols();
  if (ru < 1 || rv < 1 || ru > 200 || rv > 200) in.fail("mode counts out of range");
  B.T_u = in.vector(g, "T_u", ru * ru * rv);
  B.T_v = in.vector(g, "T_v", rv * ru * rv);
  B.beta_u = in.matrix(g, "beta_u", 1, ru).transpose();
  B.beta_v = in.matrix(g, "beta_v", 1, rv).transpose();
  B.element_no = in.matrix(g, "element_no", -1, ru);
  B.element_no_lift = in.matrix(g, "element_no_lift", 1, B.element_no.rows()).transpose();
  B.media_no = in.matrix(g, "media_no", 1, ru);
  B.media_ros = in.matrix(g, "media_ros", 1, rv);
  B.check();
  r.Phi = in.matrix(g, "Phi", -1, ru);
  r.Psi = in.matrix(g, "Psi", r.Phi.rows(), rv);
  r.mass = in.matrix(g, "mass", 1, r.Phi.rows()).transpose();
  r.lift = in.matrix(g, "lift", 1, r.Phi.rows()).transpose();
  r.media_weight = in.matrix(g, "media_weight", 1, B.element_no.rows()).transpose();
  const auto su = split(in.vector(g, "diffusion_S_u"), static_cast<std::size_t>(ru * ru), in, "diffusion_S_u");
  const auto sv = split(in.vector(g, "diffusion_S_v"), static_cast<std::size_t>(rv * rv), in, "diffusion_S_v");
  const auto sg = split(in.vector(g, "diffusion_s_g"), static_cast<std::size_t>(ru), in, "diffusion_s_g");
  r.steady = split(in.vector(g, "steady"), static_cast<std::size_t>(ru + rv), in, "steady");
  if (su.size() != sv.size() || su.size() != sg.size() || su.size() != r.steady.size()) in.fail("point counts differ");
  for (std::size_t k = 0; k < su.size(); ++k)
    r.diffusion.push_back({Eigen::Map<const Eigen::MatrixXd>(su[k].data(), ru, ru),
                           Eigen::Map<const Eigen::MatrixXd>(sv[k].data(), rv, rv), sg[k]});
  LambdaAreaMap& M = r.map;
  for (double e : in.vector(g, "map_elements")) {
    if (!(e >= 0 && e < B.element_no.rows())) in.fail("map element index out of range");
    M.elements.push_back(static_cast<int>(e));
  }
  const auto ne = static_cast<Eigen::Index>(M.elements.size());
  M.mean = in.matrix(g, "map_mean", 1, ne).transpose();
  M.modes = in.matrix(g, "map_modes", ne, -1);
  M.centers = in.matrix(g, "map_centers", -1, M.modes.cols());
  M.rbf_weights = in.matrix(g, "map_rbf_weights", M.centers.rows(), -1);
  M.poly_weights = in.matrix(g, "map_poly_weights", M.modes.cols() + 1, M.rbf_weights.cols());
  const std::vector<double> s = in.vector(g, "map_scalars", 5);
  M.length_scale = s[0], M.max_training_residual = s[1], M.max_center_spacing = s[2], M.residual_factor = s[3];
  M.distance_factor = s[4];
  if (!(M.length_scale > 0)) in.fail("map length scale must be > 0");
  return r;
}
}  // namespace

std::vector<ReducedVariant> read_reduced(const std::string& path) {
  const In in{path};
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) throw InputError("table " + path + ": cannot open");
  std::vector<ReducedVariant> out;
  if (H5Lexists(file.id, "/reduced", H5P_DEFAULT) <= 0) return out;
  Handle root(H5Gopen2(file.id, "/reduced", H5P_DEFAULT), H5Gclose);
  if (static_cast<int>(in.double_attr(root.id, "reduced_version")) != kReducedVersion)
    in.fail("version differs from this vasotone's " + std::to_string(kReducedVersion));
  for (int v = 0; v < 64; ++v) {
    const std::string name = "v" + std::to_string(v);
    if (H5Lexists(root.id, name.c_str(), H5P_DEFAULT) <= 0) continue;
    Handle g(H5Gopen2(root.id, name.c_str(), H5P_DEFAULT), H5Gclose);
    out.push_back(read_variant(in, g.id));
    if (out.back().variant != v) in.fail("group " + name + " holds variant " + std::to_string(out.back().variant));
  }
  return out;
}

ReducedVariant truncate_chemistry(const ReducedVariant& in, int r_u, int r_v) {
  const int ru0 = in.basis.r_u(), rv0 = in.basis.r_v();
  const int ru = std::clamp(r_u, 1, ru0), rv = std::clamp(r_v, 1, rv0);
  if (ru == ru0 && rv == rv0) return in;
  ReducedVariant r = in;
  ReducedChemistryBasis& B = r.basis;
  B.C = in.basis.C.topLeftCorner(ru, rv);
  B.T_u.assign(static_cast<std::size_t>(ru * ru * rv), 0.0);
  B.T_v.assign(static_cast<std::size_t>(rv * ru * rv), 0.0);
  for (int i = 0; i < ru; ++i)
    for (int j = 0; j < ru; ++j)
      for (int k = 0; k < rv; ++k)
        B.T_u[static_cast<std::size_t>((i * ru + j) * rv + k)] = in.basis.T_u[static_cast<std::size_t>((i * ru0 + j) * rv0 + k)];
  for (int i = 0; i < rv; ++i)
    for (int j = 0; j < ru; ++j)
      for (int k = 0; k < rv; ++k)
        B.T_v[static_cast<std::size_t>((i * ru + j) * rv + k)] = in.basis.T_v[static_cast<std::size_t>((i * ru0 + j) * rv0 + k)];
  B.beta_u = in.basis.beta_u.head(ru);
  B.beta_v = in.basis.beta_v.head(rv);
  B.element_no = in.basis.element_no.leftCols(ru);
  B.media_no = in.basis.media_no.head(ru);
  B.media_ros = in.basis.media_ros.head(rv);
  r.Phi = in.Phi.leftCols(ru);
  r.Psi = in.Psi.leftCols(rv);
  for (std::size_t k = 0; k < r.diffusion.size(); ++k) {
    r.diffusion[k].S_u = in.diffusion[k].S_u.topLeftCorner(ru, ru);
    r.diffusion[k].S_v = in.diffusion[k].S_v.topLeftCorner(rv, rv);
    r.diffusion[k].s_g = in.diffusion[k].s_g.head(ru);
    Eigen::VectorXd ab(ru + rv);
    ab << in.steady[k].head(ru), in.steady[k].segment(ru0, rv);
    r.steady[k] = ab;
  }
  B.check();
  return r;
}

}  // namespace vasotone
