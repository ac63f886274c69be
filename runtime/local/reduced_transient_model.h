#pragma once
// The reduced transient model as the transient part of the composed table model (runtime/local/transient_model.h,
// docs/tables.md section 7.1), for the table variants that carry one (/reduced, `vasotone tables train`); the
// others keep the lag model (LagTransientModel), which this class delegates to.
//
// State: the reduced chemistry coefficients (a, b) of runtime/reduced/reduced_chemistry.h followed by the tag
// kReducedStateTag (a lag state has kTransientRates entries >= 0, so the two never mix).
// A slow step from state (a, b) at N_start to q:
//   1. the start's lambda_a field (Eq. 25 of the element NO averages);
//   2. the configuration the chemistry diffuses in: the reduced diffusion interpolated (linearly in p_mean and
//      in N) at q.mean_pressure and at the N whose tabulated steady lumen area at p_mean is the map's area for the
//      start field (the full model takes the deformation of the start field);
//   3. the reduced chemistry over dt with N ramping linearly (backward Euler, then BDF2, steps of
//      chemistry.time_step);
//   4. the end field -> the sweep areas by the lambda_a -> area map; the lumen law is their PCHIP (surrogate.law
//      = "pchip"; with "eq27" the tabulated Eq. 27 law of the steady state with the end field's mean).
// Indicator: 0 inside the map's training envelope, +inf outside (runtime/reduced/reduced_mechanics.h): the policy then
// hands the step to the full model. (A leave-one-out error estimate of the map at the nearest training field was
// tried as a graded indicator and dropped: docs/tables.md section 7.1.)
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "runtime/local/lag_transient_model.h"
#include "runtime/reduced/reduced_chemistry.h"
#include "runtime/reduced/reduced_transient_data.h"
#include "runtime/local/transient_model.h"

namespace vasotone {

inline constexpr double kReducedStateTag = -14.0;

class ReducedTransientModel final : public TransientModel {
 public:
  ReducedTransientModel(const TableSteadyModel& table, const Parameters& p,
                        std::shared_ptr<const std::vector<ReducedVariant>> reduced);

  std::string coverage_gap(int v) const override;
  bool has_indicator(int v) const override;
  bool owns(const ChemistryState& s) const override;
  std::vector<double> rest_state(int v, const LocalQuery& q) const override;
  std::vector<double> state_for(const ChemistryState& other, int v, const LocalQuery& q) const override;
  double steady_no_ratio(const ChemistryState& s, int v) const override;
  TransientStep advance(const std::vector<double>& state, double n_start, int v, const LocalQuery& q, double dt,
                        bool with_indicator) const override;
  std::string indicator_text(double indicator) const override;
  std::string approximation(int v) const override { return part(v) ? std::string() : lag_.approximation(v); }
  // The reduced model of a variant computes its own lambda_a field; the lag model it delegates to reads the table's.
  bool uses_lambda_fields(int v) const override { return part(v) == nullptr; }

 private:
  struct Part {  // one variant's reduced model
    const ReducedVariant* data_ptr = nullptr;
    std::shared_ptr<const ReducedVariant> truncated;  // coupling.reduced_chemistry_modes < the table's
    std::unique_ptr<ReducedChemistry> chem;
    Eigen::MatrixXd map_no;     // the rows of basis.element_no of the map's elements (what Eq. 25 needs)
    Eigen::VectorXd map_no_lift;
  };
  // The map's sweep areas (made non-decreasing) of a state, remembered for the states a step ends in: the
  // accepted end of one slow step is the start of the next, and every iterate of a step starts from it.
  struct AreaMemo {
    int v = -1;
    std::vector<double> state;
    double no_ratio = 0;
    std::vector<double> areas;
  };
  const Part* part(int v) const;
  ReducedChemistryState unpack(const Part& P, const std::vector<double>& s, double N) const;
  std::vector<double> pack(const ReducedChemistryState& s) const;
  ReducedDiffusion diffusion_at(const Part& P, int v, double p_mean, double N) const;
  std::vector<double> lambda_field(const Part& P, const ReducedChemistryState& s) const;
  double media_mean(const Part& P, const std::vector<double>& field) const;
  double no_for_lambda_mean(int v, double p_mean, double m) const;  // tabulated steady lambda_a mean m
  double configuration_no_ratio(const Part& P, int v, double p_mean, const std::vector<double>& areas) const;
  std::optional<std::vector<double>> remembered_areas(int v, const std::vector<double>& state, double no_ratio) const;
  void remember_areas(int v, const std::vector<double>& state, double no_ratio, const std::vector<double>& areas) const;

  const TableSteadyModel& table_;
  Parameters p_;
  LagTransientModel lag_;
  std::shared_ptr<const std::vector<ReducedVariant>> reduced_;
  std::vector<Part> parts_;  // by variant index (no chem: none)
  mutable std::mutex memo_mutex_;
  mutable std::vector<AreaMemo> memo_;  // the last few, newest last
};

}  // namespace vasotone
