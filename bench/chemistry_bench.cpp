// Chemistry benchmark (docs/benchmarks.md, "Chemistry"): on the default mesh (lobed Appendix A wall, 1536
// mechanics elements; the chemistry mesh adds the intima sub-layers), diffusion in the current
// configuration of the FE wall at 94 mmHg with basal tone:
//   steady  - one steady NO/ROS solve from basal to the +50 % TAWSS endothelial level (Eq. 24), starting
//             with a fresh factorisation (new configuration), as WallChemistry does per coupling iteration;
//   1-min   - one slow-time step of the transient: new configuration (as every slow step), then 60 s of
//             BDF2 with chemistry.time_step_s (10 s: six steps), from the state 1 min into the Sect. 3.1 ramp;
//   1-step  - the same minute as a single 60 s step (chemistry.time_step_s = 60).
// "cold": the LU factorisation is dropped first; "warm": the one kept from the previous minute is reused
// (what a transient run does). The steady solve is also timed with UMFPACK instead of SparseLU.
// Prints the median wall time of N repetitions (argument, default 20) and the solver counters.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "common/parameters.h"
#include "offline/chemistry/wall_chemistry.h"
#include "offline/fe/cross_section_model.h"

using namespace vasotone;
using namespace vasotone::offline;

namespace {
double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 20;
  Parameters p;
  CrossSectionModel model(p);
  WallChemistry wc(p, model, 94.0 * units::mmHg);
  wc.reset_to_basal();
  wc.solve_steady();  // mechanics at 94 mmHg with lambda_b; the configuration the benchmark diffuses in
  const Eigen::Matrix2Xd x = wc.chemistry_mesh().interpolate(model.current_nodes());
  WallReactionDiffusion& rd = wc.solver();
  const EndothelialState target = endothelium_for_tawss(p, 1.5 * 1.74, 1.74);
  const int n = wc.chemistry_mesh().mesh.num_nodes();
  std::printf("default mesh: %d mechanics elements, chemistry mesh %d elements, %d nodes (%d unknowns)\n",
              wc.mesh().num_elements(), wc.chemistry_mesh().mesh.num_elements(), n,
              2 * (n - static_cast<int>(wc.chemistry_mesh().mesh.intima_nodes.size())));

  // Steady (SparseLU, the default; then UMFPACK for comparison).
  rd.set_dirichlet([&](int, double) { return Eigen::Vector2d(target.no_ratio - 1, target.ros_ratio - 1); });
  for (ChemLinearSolver ls : {ChemLinearSolver::Umfpack, ChemLinearSolver::SparseLU}) {
  rd.newton_options().linear_solver = ls;
  std::vector<double> t_steady;
  int it_steady = 0, fact_steady = 0;
  for (int r = 0; r < reps; ++r) {
    rd.reset_stats();
    ChemFields y = ChemFields::basal(n);
    const double t0 = now();
    rd.use_current_configuration(x);
    rd.drop_factorization();
    const ChemSolveReport rep = rd.solve_steady(y);
    t_steady.push_back(now() - t0);
    it_steady = rep.iterations;
    fact_steady = rd.stats().factorizations;
  }
  const auto st = rd.stats();
  std::printf("steady solve (basal -> +50 %% TAWSS, %s): median %.4f s; %d Newton iterations, %d factorisations "
              "(assembly %.4f s, factorisation %.4f s, solves %.4f s in the last run)\n",
              ls == ChemLinearSolver::SparseLU ? "SparseLU" : "UMFPACK", median(t_steady), it_steady, fact_steady,
              st.assembly_seconds, st.factor_seconds, st.solve_seconds);
  }

  // The state 1 min into the 2-min ramp to +50 %.
  const EndothelialSchedule ramp = linear_ramp({1, 1}, target, 0.0, 120.0);
  rd.set_dirichlet([&](int, double t) {
    const EndothelialState e = ramp(t);
    return Eigen::Vector2d(e.no_ratio - 1, e.ros_ratio - 1);
  });
  ChemTransient start0;
  start0.y = ChemFields::basal(n);
  ChemTransient start = start0;
  rd.use_current_configuration(x);
  rd.advance(start, 60.0, p.chemistry.time_step);
  for (double h : {p.chemistry.time_step, 60.0})
    for (bool cold : {true, false}) {
    std::vector<double> t_min;
    int its = 0, facts = 0;
    WallReactionDiffusion::Stats s{};
    for (int r = 0; r < reps; ++r) {
      ChemTransient tr = start;  // BDF2 history from the ramp
      // warm: the factorisation kept from the previous minute (what a transient run does); cold: none.
      rd.drop_factorization();
      if (!cold) {
        ChemTransient prev = start0;
        rd.advance(prev, 60.0, h);
      }
      rd.reset_stats();
      const double t0 = now();
      rd.use_current_configuration(x);
      const ChemSolveReport rep = rd.advance(tr, 120.0, h);
      t_min.push_back(now() - t0);
      its = rep.iterations;
      facts = rd.stats().factorizations;
      s = rd.stats();
    }
    std::printf("1-min transient step (%s), h = %g s: median %.4f s; %d Newton iterations, %d factorisations "
                "(assembly %.4f s, factorisation %.4f s, solves %.4f s)\n",
                cold ? "cold" : "warm", h, median(t_min), its, facts, s.assembly_seconds, s.factor_seconds, s.solve_seconds);
  }
  return 0;
}
