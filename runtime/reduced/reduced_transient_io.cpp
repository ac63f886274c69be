// HDF5 reading and writing of the reduced transient model (runtime/reduced/reduced_transient_data.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/h5.h"
#include "common/h5_image.h"
#include "common/table/table_checksum.h"
#include "common/table/table_io.h"
#include "runtime/reduced/reduced_transient_data.h"

namespace vasotone {

namespace {
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Datasets of /reduced (timestamps kept, as before the layer) with their `units`.
void write_matrix(const h5::Group& g, const std::string& name, const Eigen::MatrixXd& m, const char* units) {
  const RowMatrix r = m;
  const std::vector<double> v(r.data(), r.data() + r.size());
  g.write(name, v, {static_cast<hsize_t>(r.rows()), static_cast<hsize_t>(r.cols())}).write_attribute("units", units);
}
void write_vector(const h5::Group& g, const std::string& name, const std::vector<double>& v, const char* units) {
  write_matrix(g, name, Eigen::Map<const Eigen::MatrixXd>(v.data(), 1, static_cast<Eigen::Index>(v.size())), units);
}

std::vector<double> flatten(const std::vector<Eigen::VectorXd>& v) {
  std::vector<double> out;
  for (const auto& x : v) out.insert(out.end(), x.data(), x.data() + x.size());
  return out;
}

void write_variant(const h5::Group& root, const ReducedVariant& r) {
  const h5::Group g = root.create_group("v" + std::to_string(r.variant));
  const ReducedChemistryBasis& B = r.basis;
  g.write_attribute("variant", double(r.variant));
  g.write_attribute("training_steps", double(r.training_steps));
  g.write_attribute("training_seconds", r.training_seconds);
  write_vector(g, "constants", {B.D_no, B.D_ros, B.eta, B.K_r, B.K_n, B.media_no_lift},
               "m^2/s, m^2/s, 1/s, 1/s, 1/s, 1");
  write_matrix(g, "C", B.C, "1");
  write_vector(g, "T_u", B.T_u, "1/m^2");
  write_vector(g, "T_v", B.T_v, "1/m^2");
  write_matrix(g, "beta_u", B.beta_u.transpose(), "1/s");
  write_matrix(g, "beta_v", B.beta_v.transpose(), "1/s");
  write_matrix(g, "element_no", B.element_no, "1");
  write_matrix(g, "element_no_lift", B.element_no_lift.transpose(), "1");
  write_matrix(g, "media_no", B.media_no, "1");
  write_matrix(g, "media_ros", B.media_ros, "1");
  write_matrix(g, "Phi", r.Phi, "1/m");
  write_matrix(g, "Psi", r.Psi, "1/m");
  write_matrix(g, "mass", r.mass.transpose(), "m^2");
  write_matrix(g, "lift", r.lift.transpose(), "1");
  write_matrix(g, "media_weight", r.media_weight.transpose(), "1");
  std::vector<Eigen::VectorXd> su, sv, sg;
  for (const auto& d : r.diffusion) {
    su.push_back(Eigen::Map<const Eigen::VectorXd>(d.S_u.data(), d.S_u.size()));
    sv.push_back(Eigen::Map<const Eigen::VectorXd>(d.S_v.data(), d.S_v.size()));
    sg.push_back(d.s_g);
  }
  write_vector(g, "diffusion_S_u", flatten(su), "1/m^2");
  write_vector(g, "diffusion_S_v", flatten(sv), "1/m^2");
  write_vector(g, "diffusion_s_g", flatten(sg), "1/m^2");
  write_vector(g, "steady", flatten(r.steady), "m");
  const LambdaAreaMap& M = r.map;
  std::vector<double> el(M.elements.begin(), M.elements.end());
  write_vector(g, "map_elements", el, "1");
  write_matrix(g, "map_mean", M.mean.transpose(), "1");
  write_matrix(g, "map_modes", M.modes, "1");
  write_matrix(g, "map_centers", M.centers, "1");
  write_matrix(g, "map_rbf_weights", M.rbf_weights, "m^2");
  write_matrix(g, "map_poly_weights", M.poly_weights, "m^2");
  write_vector(g, "map_scalars",
               {M.length_scale, M.max_training_residual, M.max_center_spacing, M.residual_factor, M.distance_factor},
               "1");
}
}  // namespace

void write_reduced(const std::string& path, const std::vector<ReducedVariant>& variants) {
  h5::QuietErrors quiet;
  if (!h5::is_hdf5(path)) throw InputError("table " + path + ": cannot open to add the reduced transient model");
  const h5::Handle fapl = in_memory_fapl();
  const h5::File file =
      h5::File::open(path, h5::File::Mode::read_write, {h5::Report::Kind::io, "table " + path + ": cannot write ", ""},
                     "table " + path + ": cannot open to add the reduced transient model", fapl.get());
  if (file.exists("/reduced")) file.remove("/reduced");
  {
    const h5::Group root = file.create_group("/reduced");
    root.write_attribute("reduced_version", double(kReducedVersion));
    for (const ReducedVariant& r : variants) write_variant(root, r);
  }
  if (file.has_attribute(table::kChecksumAttribute)) file.remove_attribute(table::kChecksumAttribute);
  file.flush("table " + path + ": cannot write /reduced (flush)");
  file.write_attribute(table::kChecksumAttribute, table::data_checksum(file));
  AtomicFile out(path, "table " + path);  // a fresh temporary beside it, renamed when whole
  save_h5_image(file, out.temp_path(), path);
  out.commit();
}

// ---- read ----
namespace {
// Failures name the object (and say how to fix the table); `what` of a group: "/reduced/v0: ...".
[[noreturn]] void fail(const h5::Group& g, const std::string& what) { g.fail(g.path() + ": " + what); }

Eigen::MatrixXd read_matrix(const h5::Group& g, const std::string& name, Eigen::Index rows = -1,
                            Eigen::Index cols = -1) {
  const h5::Dataset d = g.open(name);
  const std::string at = "dataset " + d.path();
  const std::vector<hsize_t> dims = d.dims();
  if (dims.size() != 2) g.fail(at + " is not a matrix");
  if (dims[0] > 100'000'000ULL || dims[1] > 100'000'000ULL || dims[0] * dims[1] > 200'000'000ULL)
    g.fail(at + " is too large");
  const auto r = static_cast<Eigen::Index>(dims[0]), c = static_cast<Eigen::Index>(dims[1]);
  if ((rows >= 0 && r != rows) || (cols >= 0 && c != cols))
    g.fail(at + " has shape " + std::to_string(r) + " x " + std::to_string(c));
  const std::vector<double> v = d.read<double>();
  const Eigen::MatrixXd m = Eigen::Map<const RowMatrix>(v.data(), r, c);
  if (!m.allFinite()) g.fail(at + " holds NaN or inf");
  return m;
}

std::vector<double> read_vector(const h5::Group& g, const std::string& name, Eigen::Index n = -1) {
  const Eigen::MatrixXd m = read_matrix(g, name, 1, n);
  return std::vector<double>(m.data(), m.data() + m.size());
}

double read_double_attr(const h5::Group& g, const char* name) {
  const double v = g.attribute_double(name);
  if (!std::isfinite(v)) g.fail("attribute " + g.attribute_path(name) + " is not finite");
  return v;
}

std::vector<Eigen::VectorXd> split(const std::vector<double>& flat, std::size_t n, const h5::Group& g,
                                   const char* name) {
  if (n == 0 || flat.size() % n != 0) g.fail("dataset " + g.child_path(name) + " does not split into entries");
  std::vector<Eigen::VectorXd> out;
  for (std::size_t k = 0; k < flat.size(); k += n)
    out.emplace_back(Eigen::Map<const Eigen::VectorXd>(flat.data() + k, static_cast<Eigen::Index>(n)));
  return out;
}

ReducedVariant read_variant(const h5::Group& g) {
  ReducedVariant r;
  r.variant = static_cast<int>(read_double_attr(g, "variant"));
  r.training_steps = static_cast<int>(read_double_attr(g, "training_steps"));
  r.training_seconds = read_double_attr(g, "training_seconds");
  ReducedChemistryBasis& B = r.basis;
  const std::vector<double> c = read_vector(g, "constants", 6);
  B.D_no = c[0], B.D_ros = c[1], B.eta = c[2], B.K_r = c[3], B.K_n = c[4], B.media_no_lift = c[5];
  B.C = read_matrix(g, "C");
  const Eigen::Index ru = B.C.rows(), rv = B.C.cols();
  if (ru < 1 || rv < 1 || ru > 200 || rv > 200) fail(g, "mode counts out of range");
  B.T_u = read_vector(g, "T_u", ru * ru * rv);
  B.T_v = read_vector(g, "T_v", rv * ru * rv);
  B.beta_u = read_matrix(g, "beta_u", 1, ru).transpose();
  B.beta_v = read_matrix(g, "beta_v", 1, rv).transpose();
  B.element_no = read_matrix(g, "element_no", -1, ru);
  B.element_no_lift = read_matrix(g, "element_no_lift", 1, B.element_no.rows()).transpose();
  B.media_no = read_matrix(g, "media_no", 1, ru);
  B.media_ros = read_matrix(g, "media_ros", 1, rv);
  B.check();
  r.Phi = read_matrix(g, "Phi", -1, ru);
  r.Psi = read_matrix(g, "Psi", r.Phi.rows(), rv);
  r.mass = read_matrix(g, "mass", 1, r.Phi.rows()).transpose();
  r.lift = read_matrix(g, "lift", 1, r.Phi.rows()).transpose();
  r.media_weight = read_matrix(g, "media_weight", 1, B.element_no.rows()).transpose();
  const auto su = split(read_vector(g, "diffusion_S_u"), static_cast<std::size_t>(ru * ru), g, "diffusion_S_u");
  const auto sv = split(read_vector(g, "diffusion_S_v"), static_cast<std::size_t>(rv * rv), g, "diffusion_S_v");
  const auto sg = split(read_vector(g, "diffusion_s_g"), static_cast<std::size_t>(ru), g, "diffusion_s_g");
  r.steady = split(read_vector(g, "steady"), static_cast<std::size_t>(ru + rv), g, "steady");
  if (su.size() != sv.size() || su.size() != sg.size() || su.size() != r.steady.size()) fail(g, "point counts differ");
  for (std::size_t k = 0; k < su.size(); ++k)
    r.diffusion.push_back({Eigen::Map<const Eigen::MatrixXd>(su[k].data(), ru, ru),
                           Eigen::Map<const Eigen::MatrixXd>(sv[k].data(), rv, rv), sg[k]});
  LambdaAreaMap& M = r.map;
  for (double e : read_vector(g, "map_elements")) {
    if (!(e >= 0 && e < B.element_no.rows())) fail(g, "map element index out of range");
    M.elements.push_back(static_cast<int>(e));
  }
  const auto ne = static_cast<Eigen::Index>(M.elements.size());
  M.mean = read_matrix(g, "map_mean", 1, ne).transpose();
  M.modes = read_matrix(g, "map_modes", ne, -1);
  M.centers = read_matrix(g, "map_centers", -1, M.modes.cols());
  M.rbf_weights = read_matrix(g, "map_rbf_weights", M.centers.rows(), -1);
  M.poly_weights = read_matrix(g, "map_poly_weights", M.modes.cols() + 1, M.rbf_weights.cols());
  const std::vector<double> s = read_vector(g, "map_scalars", 5);
  M.length_scale = s[0], M.max_training_residual = s[1], M.max_center_spacing = s[2], M.residual_factor = s[3];
  M.distance_factor = s[4];
  if (!(M.length_scale > 0)) fail(g, "map length scale must be > 0");
  return r;
}
}  // namespace

std::vector<ReducedVariant> read_reduced(const std::string& path) {
  h5::QuietErrors quiet;
  const h5::File file =
      h5::File::open(path, h5::File::Mode::read,
                     {h5::Report::Kind::input, "table " + path + ": ", " (rebuild it with `vasotone tables train`)"},
                     "table " + path + ": cannot open");
  std::vector<ReducedVariant> out;
  if (!file.exists("/reduced")) return out;
  const h5::Group root = file.open_group("/reduced");
  if (static_cast<int>(read_double_attr(root, "reduced_version")) != kReducedVersion)
    fail(root, "version differs from this vasotone's " + std::to_string(kReducedVersion));
  for (int v = 0; v < 64; ++v) {
    const std::string name = "v" + std::to_string(v);
    if (!root.exists(name)) continue;
    const h5::Group g = root.open_group(name);
    out.push_back(read_variant(g));
    if (out.back().variant != v) fail(g, "holds variant " + std::to_string(out.back().variant));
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
  B.T_u.assign(static_cast<std::size_t>(ru) * ru * rv, 0.0);
  B.T_v.assign(static_cast<std::size_t>(rv) * ru * rv, 0.0);
  for (int i = 0; i < ru; ++i)
    for (int j = 0; j < ru; ++j)
      for (int k = 0; k < rv; ++k)
        B.T_u[(static_cast<std::size_t>(i) * ru + j) * rv + k] =
            in.basis.T_u[(static_cast<std::size_t>(i) * ru0 + j) * rv0 + k];
  for (int i = 0; i < rv; ++i)
    for (int j = 0; j < ru; ++j)
      for (int k = 0; k < rv; ++k)
        B.T_v[(static_cast<std::size_t>(i) * ru + j) * rv + k] =
            in.basis.T_v[(static_cast<std::size_t>(i) * ru0 + j) * rv0 + k];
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
