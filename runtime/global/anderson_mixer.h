#pragma once
// The beat-start accelerator of the periodic solves (runtime/global/periodic.cpp for the TOML networks,
// runtime/global/file_network.cpp for network files): one class, so both converge the same way.
#include <vector>

#include <Eigen/Dense>

namespace vasotone {

// Anderson mixing of the preliminary beats: the history of beat starts x and residuals g = Phi(x) - x (at most
// m_max + 1 of each) gives the start of the next beat.
class AndersonMixer {
 public:
  explicit AndersonMixer(int m_max) : m_max_(m_max) {}

  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& phi, const Eigen::VectorXd& g) {
    X_.push_back(x);
    G_.push_back(g);
    if (static_cast<int>(X_.size()) > m_max_ + 1) {
      X_.erase(X_.begin());
      G_.erase(G_.begin());
    }
    const int m = static_cast<int>(X_.size()) - 1;
    if (m == 0) return phi;
    Eigen::MatrixXd dG(x.size(), m), dX(x.size(), m);
    for (int j = 0; j < m; ++j) {
      dG.col(j) = G_[j + 1] - G_[j];
      dX.col(j) = X_[j + 1] - X_[j];
    }
    const Eigen::VectorXd gamma = dG.colPivHouseholderQr().solve(g);
    Eigen::VectorXd next = x + g - (dX + dG) * gamma;
    if (!next.allFinite()) {  // degenerate history: restart from plain iteration
      X_.clear();
      G_.clear();
      next = phi;
    }
    return next;
  }

 private:
  int m_max_;
  std::vector<Eigen::VectorXd> X_, G_;  // history of beat starts and residuals g = Phi(x) - x
};

}  // namespace vasotone
