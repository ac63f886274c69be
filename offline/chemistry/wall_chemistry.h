#pragma once
// NO/ROS chemistry of the arterial wall and its control of tone (paper Sect. 2.2.3-2.2.4, 2.3):
// Eq. 22-23 on the cross-section (WallReactionDiffusion on the intima-refined ChemistryMesh), endothelial
// values from Eq. 24a-b and 29, element-average C_NO -> lambda_a (Eq. 25) -> lambda_s (Eq. 26) per healthy
// media element (adventitia and calcified elements carry no SMC: lambda_a = lambda_s = 1).
//
// Deformation (docs/model.md §2): with chemistry.diffusion_configuration = "current" the diffusion tensor is
// J C^-1 of the wall at the segment's cycle-mean pressure p_mean, i.e. of CrossSectionModel::solve(p_mean,
// state(lambda_a)). Since lambda_a in turn follows from C_NO, the steady solve iterates
//     mechanics at p_mean with lambda_a^k -> chemistry steady state -> lambda_a^{k+1}
// until max |lambda_a^{k+1} - lambda_a^k| < chemistry.lambda_tolerance (default 1e-6), then solves the
// mechanics once more with the final lambda_a so the model is left in the state that goes with it.
// Transients take the deformation as it was at the start of each slow step of coupling.slow_time_step
// (default 1 min, the paper's delta t_k) and integrate the chemistry with steps <= chemistry.time_step_s
// (BDF2): a staggered update whose lag is one slow step. With "reference" the mechanics is not needed.
//
// Media means (media_mean_*) are over the healthy media elements (tissue Media; calcified elements are
// reported separately), weighted by element area in the REFERENCE configuration, of the element averages
// (reference volume) of C/C^b; element averages of C_NO are the ones Eq. 25 uses (Sect. 2.4.1).
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "common/media_means.h"
#include "common/parameters.h"
#include "offline/chemistry/chemistry_mesh.h"
#include "offline/chemistry/reaction_diffusion.h"
#include "offline/fe/cross_section_model.h"

namespace vasotone::offline {

// Endothelial levels as ratios to basal: C_NO,e / C_NO^b and C_ROS,e / C_ROS^b (Eq. 23a).
struct EndothelialState {
  double no_ratio = 1.0;
  double ros_ratio = 1.0;
};
// Eq. 24a-b with Eq. 29 (p.endothelium.alpha_dys) for TAWSS tau and basal TAWSS tau_basal (Pa).
EndothelialState endothelium_for_tawss(const Parameters& p, double tau, double tau_basal);
// Endothelial NO ratio N with ROS at basal (what Eq. 24a gives whenever P_NO,e > 0).
EndothelialState endothelium_for_no_ratio(double N);
using EndothelialSchedule = std::function<EndothelialState(double t)>;
// Linear in time from `from` at t0 to `to` at t0 + ramp, then held (ramp <= 0: a step at t0).
EndothelialSchedule linear_ramp(EndothelialState from, EndothelialState to, double t0, double ramp);

struct WallSummary {
  MediaMeans media{1, 1, 0};  // over the healthy media (JSON keys media_mean_no_ratio, ..._ros_ratio, ..._lambda_a)
  double media_min_no_ratio = 1, media_max_no_ratio = 1;        // over healthy media element averages
  double media_min_ros_ratio = 1, media_max_ros_ratio = 1;
  double media_min_lambda_a = 0, media_max_lambda_a = 0;
  double wall_mean_no_ratio = 1, wall_mean_ros_ratio = 1;       // whole wall (media, adventitia, calcified)
  double calcified_mean_no_ratio = 0, calcified_mean_ros_ratio = 0;  // NaN without calcified elements
  int calcified_elements = 0;
};

// Nodal values along the radial node column closest to polar angle theta (structured mesh), from the
// intima outwards; depth = reference distance from the intima node.
struct RadialProfile {
  double theta = 0;                     // polar angle of the column, rad
  std::vector<double> depth_mm, depth_fraction, no_ratio, ros_ratio;
  int interface_index = 0;              // entry of the media-adventitia interface node
};

struct ChemCouplingReport {
  bool converged = true;
  int iterations = 0;           // chemistry <-> mechanics iterations (steady) or slow steps (transient)
  double lambda_change = 0;     // last max |delta lambda_a|
  int newton_iterations = 0;    // chemistry Newton iterations, all
  int mechanics_solves = 0;
  double chemistry_seconds = 0, mechanics_seconds = 0;
};

class WallChemistry {
 public:
  // Chemistry on `mechanics`' mesh, deformation at lumen pressure mean_pressure (Pa) when
  // chemistry.diffusion_configuration = "current". The model must outlive this object.
  WallChemistry(const Parameters& p, CrossSectionModel& mechanics, double mean_pressure);
  // Without mechanics: only chemistry.diffusion_configuration = "reference" (InputError otherwise).
  WallChemistry(const Parameters& p, const Mesh& mesh);
  ~WallChemistry();
  WallChemistry(const WallChemistry&) = delete;
  WallChemistry& operator=(const WallChemistry&) = delete;

  const Parameters& parameters() const;
  const Mesh& mesh() const;                     // the mechanics mesh
  const ChemistryMesh& chemistry_mesh() const;  // the intima-refined mesh the fields live on
  WallReactionDiffusion& solver();
  bool current_configuration() const;
  CrossSectionModel* mechanics() const;         // null without mechanics

  void set_mean_pressure(double p);
  double mean_pressure() const;
  void set_endothelium(const EndothelialState& e);      // constant in time
  void set_endothelium(EndothelialSchedule schedule);   // function of t
  EndothelialState endothelium(double t) const;

  // State: fields on the chemistry mesh and time. Setting them restarts the BDF2 history.
  double time() const;
  const ChemFields& fields() const;
  void set_fields(const ChemFields& f, double t);
  void reset_to_basal(double t = 0.0);  // u = v = 0 (C = C^b); lambda_a then equals lambda_b exactly

  // Steady state at the endothelial values of time(): the chemistry <-> mechanics fixed point (current
  // configuration) or one chemistry solve (reference). Throws SolverError if it does not converge.
  ChemCouplingReport solve_steady();
  // Transient from time() to t_end (see the header comment); observer after every chemistry step.
  using StepObserver = std::function<void(const WallChemistry&)>;
  ChemCouplingReport advance(double t_end, const StepObserver& observer = {});
  // Solve the mechanics at mean_pressure() with the current lambda_a field (outputs, VTU).
  void update_mechanics();

  // Outputs (mechanics elements / nodes).
  Eigen::VectorXd element_no_ratio() const;      // element averages of C_NO / C_NO^b
  Eigen::VectorXd element_ros_ratio() const;
  std::vector<double> element_lambda_a() const;  // Eq. 25 on healthy media with SMC, else 1; lambda_b if
                                                 // tone.regulation = false
  std::vector<InelasticState> element_state() const;  // Eq. 26, for CrossSectionModel::solve
  Eigen::VectorXd node_no_ratio() const;         // C_NO / C_NO^b at the mechanics nodes
  Eigen::VectorXd node_ros_ratio() const;
  WallSummary summary() const;
  RadialProfile profile(double theta = 0.0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vasotone::offline
