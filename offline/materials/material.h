#pragma once
// Interface of the constitutive laws (paper Eq. 5-18). A law is a pure function of the deformation
// gradient F (3x3, reference -> current) and of the local inelastic state; it stores and prints nothing.
// The volumetric part p(J-1) - p^2/(2 kappa) of Eq. 5 is NOT in these laws: the element adds it through
// the mixed (displacement / element-constant pressure) formulation. Laws return energy per reference
// volume W, first Piola-Kirchhoff stress P = dW/dF and the tangent A = dP/dF.
#include <Eigen/Dense>

namespace vasotone::offline {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
// A(3*i + J, 3*k + L) = d P_iJ / d F_kL (row-major flattening of both index pairs).
using Tangent = Eigen::Matrix<double, 9, 9>;

// Reference cylindrical basis at a material point (from the vessel centre O).
struct LocalBasis {
  Vec3 e_r = Vec3::UnitX();
  Vec3 e_theta = Vec3::UnitY();
  Vec3 e_z = Vec3::UnitZ();
};

// Inelastic state of a point: SMC active stretch (Eq. 13) and collagen straightening (Eq. 8, 26).
struct InelasticState {
  double lambda_a = 1.0;
  double lambda_s = 1.0;
};

struct MaterialResponse {
  double W = 0.0;
  Mat3 P = Mat3::Zero();
  Tangent A = Tangent::Zero();
};

class Material {
 public:
  virtual ~Material() = default;
  virtual MaterialResponse evaluate(const Mat3& F, const LocalBasis& basis, const InelasticState& state) const = 0;
  // W and P only (A left zero), bit for bit the W and P of evaluate(): for residual-only assemblies (line
  // searches, chord iterations), which would otherwise pay for the tangent.
  virtual MaterialResponse evaluate_stress(const Mat3& F, const LocalBasis& basis, const InelasticState& state) const {
    return evaluate(F, basis, state);
  }
};

}  // namespace vasotone::offline
