#pragma once
// A real (FE) table of one healthy line: the given N nodes at one p_mean, built serially into `out` with the
// table builder and the real point solver (tests/verification/tables: accuracy, transients).
#include <string>
#include <vector>

#include "../../offline/tables/table_test_support.h"
#include "offline/tables/point_solver.h"

namespace vasotone::testing {

inline void build_fe_line_table(const Parameters& p, const std::vector<double>& no_ratio, double p_mean,
                                const std::string& out) {
  table::Grid g;
  g.no_ratio = no_ratio;
  g.mean_pressure = {p_mean};
  g.variants = {{Pathology::Healthy, true}};
  offline::BuildOptions bo;
  bo.out = out;
  auto comm = offline::serial_communicator();
  offline::build_table(
      p, g, [](const Parameters& vp, const offline::PointSpec& s) { return offline::solve_table_point(vp, s); }, bo, *comm);
}

}  // namespace vasotone::testing
