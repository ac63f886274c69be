// Benchmark: one full pressure sweep (n_p = 10 steps to 250 mmHg, 11 points) of the FE cross-section on
// the default mesh, from a fresh model (mesh, sparsity analysis and the unloaded state included), plus
// the Eq. 27 fit. Not a test: the figures go to docs/benchmarks.md with the machine and date.
//
//   local_sweep_bench [repetitions=5] [lambda_a=0.75] [--set-style overrides section.key=value ...]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "common/config.h"
#include "offline/fe/cross_section_model.h"
#include "offline/sweep/pressure_sweep.h"

using namespace vasotone;
using namespace vasotone::offline;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::atoi(argv[1]) : 5;
  const double lambda_a = argc > 2 ? std::atof(argv[2]) : 0.75;
  std::vector<std::string> sets;
  for (int i = 3; i < argc; ++i) sets.push_back(argv[i]);
  const Parameters p = load_parameters("", sets);
  std::vector<double> total, cpu, fe, assembly, factor, solve, fit;
  int iterations = 0, factorizations = 0, residuals = 0, fallbacks = 0, steps = 0, cuts = 0, elements = 0, dofs = 0;
  double area_250 = 0;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    const std::clock_t c0 = std::clock();
    CrossSectionModel model(p);
    const auto state = uniform_active_state(p, model.mesh(), lambda_a);
    const SweepResult s = pressure_sweep(model, state, p.sweep);
    total.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    cpu.push_back(static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
    const auto& st = model.stats();
    fe.push_back(s.seconds);
    assembly.push_back(st.assembly_seconds);
    factor.push_back(st.factor_seconds);
    solve.push_back(st.solve_seconds);
    fit.push_back(s.fit_seconds);
    iterations = st.newton_iterations;
    factorizations = st.factorizations;
    residuals = st.residual_evaluations;
    fallbacks = st.lu_fallbacks;
    steps = st.load_steps;
    cuts = st.step_cuts;
    elements = model.mesh().num_elements();
    dofs = 2 * model.mesh().num_nodes();
    area_250 = s.area.back();
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  auto minimum = [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); };
  std::printf("local sweep benchmark: %d elements, %d dofs, lambda_a = %.3f, %d points to %.0f mmHg, %d repetitions\n",
              elements, dofs, lambda_a, p.sweep.steps + 1, p.sweep.max_pressure / units::mmHg, reps);
  std::printf("  per sweep: %d Newton iterations, %d factorizations (%d UMFPACK fallbacks), %d residual/tangent "
              "assemblies, %d load steps, %d step cuts\n",
              iterations, factorizations, fallbacks, residuals, steps, cuts);
  std::printf("  wall time [s]      median    min\n");
  std::printf("  total (incl. setup) %7.3f %7.3f\n", median(total), minimum(total));
  std::printf("  total CPU time      %7.3f %7.3f   (process CPU; less sensitive to other load)\n", median(cpu), minimum(cpu));
  std::printf("  FE solves           %7.3f %7.3f\n", median(fe), minimum(fe));
  std::printf("    assembly          %7.3f %7.3f\n", median(assembly), minimum(assembly));
  std::printf("    factorization     %7.3f %7.3f\n", median(factor), minimum(factor));
  std::printf("    triangular solves %7.3f %7.3f\n", median(solve), minimum(solve));
  std::printf("  Eq. 27 fit          %7.4f %7.4f\n", median(fit), minimum(fit));
  std::printf("  (A(250 mmHg) = %.5f cm^2)\n", area_250 / units::cm2);
  return 0;
}
