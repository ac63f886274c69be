#include "runtime/network/frequency_start.h"

#include <algorithm>
#include <cmath>
#include <complex>

#include <Eigen/SparseLU>

extern "C" {
#include <klu.h>
}

#include "runtime/network/radau_iia.h"

namespace vasotone::network {

namespace {

using Complex = std::complex<double>;
using ComplexMatrix = Eigen::SparseMatrix<Complex>;
const double kTwoPi = 6.283185307179586476925;

// Grid points in [0, T): every kink of the time series and a uniform grid of `m` intervals.
std::vector<double> source_grid(const NetworkModel& model, int m) {
  const double T = model.period();
  std::vector<double> g;
  for (int j = 0; j < m; ++j) g.push_back(T * j / m);
  for (const auto& [b, span] : series_kinks(model))
    for (double t = b; t < T; t += span) g.push_back(t);
  std::sort(g.begin(), g.end());
  std::vector<double> u;
  for (double t : g)
    if (u.empty() || t - u.back() > 1e-9 * T) u.push_back(t);
  return u;
}

// The sources on the grid, rows that vary only: the rows, and values[j][r] at grid point j.
struct Sources {
  Eigen::VectorXd first;  // c(t_0), every row
  std::vector<int> rows;
  std::vector<std::vector<double>> values;
};

Sources read_sources(NetworkModel& model, const std::vector<double>& grid) {
  Sources s;
  model.update_time(grid[0]);
  s.first = model.system().c;
  std::vector<char> varies(static_cast<std::size_t>(s.first.size()), 0);
  for (double t : grid) {
    model.update_time(t);
    for (Eigen::Index r = 0; r < s.first.size(); ++r)
      if (model.system().c[r] != s.first[r]) varies[static_cast<std::size_t>(r)] = 1;
  }
  for (std::size_t r = 0; r < varies.size(); ++r)
    if (varies[r]) s.rows.push_back(static_cast<int>(r));
  for (double t : grid) {
    model.update_time(t);
    std::vector<double> v;
    v.reserve(s.rows.size());
    for (int r : s.rows) v.push_back(model.system().c[r]);
    s.values.push_back(std::move(v));
  }
  return s;
}

// KLU on the complex matrices A_k = F + i k w E (one symbolic analysis, a pivoting factorisation per harmonic:
// the pivots of one k need not suit another). solve() overwrites b with A^-1 b; false if singular.
class ComplexKlu {
 public:
  ComplexKlu() { klu_defaults(&common_); }
  ~ComplexKlu() {
    if (numeric_) klu_z_free_numeric(&numeric_, &common_);
    if (symbolic_) klu_free_symbolic(&symbolic_, &common_);
  }
  ComplexKlu(const ComplexKlu&) = delete;
  ComplexKlu& operator=(const ComplexKlu&) = delete;
  bool factorize(ComplexMatrix& A) {
    int* p = A.outerIndexPtr();
    int* i = A.innerIndexPtr();
    if (!symbolic_) symbolic_ = klu_analyze(static_cast<int>(A.rows()), p, i, &common_);
    if (!symbolic_) return false;
    if (numeric_) klu_z_free_numeric(&numeric_, &common_);
    numeric_ = klu_z_factor(p, i, reinterpret_cast<double*>(A.valuePtr()), symbolic_, &common_);
    return numeric_ && common_.status == KLU_OK;
  }
  bool solve(Eigen::VectorXcd& b) {
    return klu_z_solve(symbolic_, numeric_, static_cast<int>(b.size()), 1, reinterpret_cast<double*>(b.data()),
                       &common_) != 0;
  }

 private:
  klu_common common_;
  klu_symbolic* symbolic_ = nullptr;
  klu_numeric* numeric_ = nullptr;
};

}  // namespace

std::optional<State> frequency_start(NetworkModel& model, const State& at, int harmonics) {
  const Eigen::Index n = model.size();
  const double T = model.period(), w = kTwoPi / T;
  model.update_time(0.0);
  model.update_solution(at.y, at.yd);
  const DaeSystem& sys = model.system();
  const DaeSystem::Matrix Ey = sys.E + sys.D_yd, Fy = sys.F + sys.D_y;
  // The constant part of the linearised nonlinear terms: c_y(y*) - D_y y* - D_yd y'*.
  const Eigen::VectorXd lin = sys.c_y - sys.D_y * at.y - sys.D_yd * at.yd;
  const std::vector<double> grid = source_grid(model, 2 * harmonics);
  const Sources src = read_sources(model, grid);
  const std::size_t N = grid.size(), R = src.rows.size();
  // Slopes after every grid point (periodic: the last segment ends at T where c returns to c(0)).
  std::vector<std::vector<double>> slope(N, std::vector<double>(R));
  Eigen::VectorXd mean = src.first + lin;
  for (std::size_t j = 0; j < N; ++j) {
    const std::size_t k = (j + 1) % N;
    const double h = (j + 1 < N ? grid[j + 1] : T) - grid[j];
    for (std::size_t r = 0; r < R; ++r) {
      slope[j][r] = (src.values[k][r] - src.values[j][r]) / h;
      if (j == 0) mean[src.rows[r]] = lin[src.rows[r]];
      mean[src.rows[r]] += 0.5 * (src.values[j][r] + src.values[k][r]) * h / T;
    }
  }
  Eigen::SparseLU<DaeSystem::Matrix> lu0(Fy);
  if (lu0.info() != Eigen::Success) return std::nullopt;
  State s{lu0.solve(-mean), Eigen::VectorXd::Zero(n)};
  // Jumps of the slope at every grid point, and z_j = e^{-i w t_j} raised to the power k as k runs.
  std::vector<std::vector<double>> jump(N, std::vector<double>(R));
  for (std::size_t j = 0; j < N; ++j)
    for (std::size_t r = 0; r < R; ++r) jump[j][r] = slope[j][r] - slope[(j + N - 1) % N][r];
  std::vector<Complex> z(N), zk(N, Complex(1.0, 0.0));
  for (std::size_t j = 0; j < N; ++j) z[j] = std::polar(1.0, -w * grid[j]);
  const ComplexMatrix Ec = Ey.cast<Complex>(), Fc = Fy.cast<Complex>();
  ComplexKlu lu;
  Eigen::VectorXcd C(n);
  ComplexMatrix A = Fc + Complex(0.0, 1.0) * Ec;  // the union pattern, values set per harmonic
  A.makeCompressed();
  for (int k = 1; k <= harmonics; ++k) {
    const double wk = k * w;
    C.setZero();
    for (std::size_t j = 0; j < N; ++j) {
      zk[j] *= z[j];
      for (std::size_t r = 0; r < R; ++r) C[src.rows[r]] += jump[j][r] * zk[j];
    }
    C *= -1.0 / (T * wk * wk);
    A = Fc + Complex(0.0, wk) * Ec;
    A.makeCompressed();
    if (!lu.factorize(A)) return std::nullopt;
    Eigen::VectorXcd Y = -C;
    if (!lu.solve(Y)) return std::nullopt;
    s.y += 2.0 * Y.real();
    s.yd += 2.0 * (Complex(0.0, wk) * Y).real();
  }
  if (!s.y.allFinite() || !s.yd.allFinite()) return std::nullopt;
  return s;
}

}  // namespace vasotone::network
