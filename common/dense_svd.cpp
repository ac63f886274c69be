#include "common/dense_svd.h"

#include <Eigen/SVD>

namespace vasotone {

ThinLeftSvd thin_left_svd(const Eigen::MatrixXd& a) {
  Eigen::BDCSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU);
  return {svd.singularValues(), svd.matrixU()};
}

}  // namespace vasotone
