#pragma once
// Offline construction of the POD-Galerkin reduced chemistry (runtime/reduced/reduced_chemistry.h, issue 14):
// snapshots of the full chemistry (offline/chemistry/wall_chemistry.h) -> lumped-mass POD of the
// homogeneous parts (u - (N - 1) g and v) -> the exact reduced tensors of the quadratic reaction, the
// output maps, and per configuration of the wall the reduced diffusion (Phi' S Phi, Psi' S Psi, Phi' S g).
#include <vector>

#include <Eigen/Dense>

#include "offline/chemistry/wall_chemistry.h"
#include "runtime/reduced/reduced_chemistry.h"

namespace vasotone::offline {

// Chemistry fields with the endothelial N they were computed at (the intima value of u is N - 1).
struct ChemistrySnapshots {
  std::vector<Eigen::VectorXd> u, v;
  std::vector<double> no_ratio;
  void add(const ChemFields& f, double N) {
    u.push_back(f.u);
    v.push_back(f.v);
    no_ratio.push_back(N);
  }
  std::size_t size() const { return u.size(); }
};

struct PodOptions {
  double relative_singular_value = 1e-6;  // keep modes with sigma_k >= this * sigma_0 (lumped-mass norm)
  int max_modes = 30;                     // per species
};

struct ChemistryRom {
  ReducedChemistryBasis basis;
  Eigen::MatrixXd Phi, Psi;  // chemistry nodes x r: the modes (zero on the intima), Phi' M Phi = I
  Eigen::VectorXd g;         // the lift: 1 on the intima nodes
  std::vector<double> singular_values_no, singular_values_ros;  // all of them, lumped-mass norm
  // The reduced diffusion of the configuration `rd` currently diffuses in.
  ReducedDiffusion diffusion(const WallReactionDiffusion& rd) const;
  // Galerkin (lumped-mass) projection of full fields at endothelial N, and back.
  ReducedChemistryState project(const ChemFields& f, double N) const;
  ChemFields reconstruct(const ReducedChemistryState& s) const;
  Eigen::VectorXd mass;  // lumped mass of the chemistry nodes (0 on the intima: the inner product)
};

// Builds the reduced model of `chem`'s wall (its mesh, constants, tissue) from the snapshots. InputError
// if there are none or they do not live on the chemistry mesh.
ChemistryRom build_chemistry_rom(WallChemistry& chem, const ChemistrySnapshots& snaps, const PodOptions& o = {});

}  // namespace vasotone::offline
