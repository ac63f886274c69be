// Benchmark: one periodic solve of the default network (paper Sect. 2.4.2) with Table 4's basal
// surrogate, all integrators, cold start (mean-flow steady state) and warm start (previous periodic
// state, as in the coupling iterations), with both lumen laws (surrogate.law): Eq. 27 and the PCHIP law through
// the same curve at the default sweep's points. Prints the median CPU time (one thread) of repeated solves.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <vector>

#include "runtime/global/inflow.h"
#include "runtime/global/network.h"
#include "runtime/global/periodic.h"

using namespace vasotone;

// CPU time of this thread: on a shared 2-core machine it is steadier than wall time.
static double cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static double median_ms(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The law under test: Eq. 27 itself, or the PCHIP law through it at the default sweep pressures.
static Surrogate law_of(const Surrogate& fit, bool pchip) {
  if (!pchip) return fit;
  const SweepParams sweep;
  std::vector<double> p, A;
  for (int k = 0; k <= sweep.steps; ++k) {
    p.push_back(sweep.pressure(k));
    A.push_back(fit.area(p.back()));
  }
  return make_area_law(fit, p, A, SurrogateLaw::Pchip, "bench");
}

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::atoi(argv[1]) : 50;
  for (bool pchip : {false, true})
  for (const IntegrationMethod method :
       {IntegrationMethod::Cvode, IntegrationMethod::BackwardEuler, IntegrationMethod::Sdirk3}) {
    Parameters p;
    p.integration.method = method;
    Network net(p);
    for (int s : net.active_segments()) net.set_surrogate(s, law_of(Surrogate::table4_basal(), pchip));
    const auto inflow = make_inflow(p);
    PeriodicSolution sol;
    std::vector<double> cold, warm;
    for (int r = 0; r < reps; ++r) {
      const double t0 = cpu_ms();
      sol = solve_periodic(net, *inflow, p.integration);
      cold.push_back(cpu_ms() - t0);
    }
    const int cold_beats = sol.beats_to_periodic;
    const long cold_steps = sol.steps;
    // Warm start: a slightly different law, started from the previous periodic state.
    Surrogate changed = Surrogate::table4_basal();
    changed.coefficients.a *= 1.01;
    const Surrogate law = law_of(changed, pchip);
    for (int s : net.active_segments()) net.set_surrogate(s, law);
    PeriodicSolution w;
    for (int r = 0; r < reps; ++r) {
      const double t0 = cpu_ms();
      w = solve_periodic(net, *inflow, p.integration, sol.y_start);
      warm.push_back(cpu_ms() - t0);
    }
    std::printf("%-5s %-15s cold: %8.3f ms (%d beats + %d physical, %ld steps) | warm (1%% change): %8.3f ms (%d beats, %ld steps) | TAWSS %.5f Pa\n",
                pchip ? "pchip" : "eq27", to_string(method), median_ms(cold), cold_beats, p.integration.physical_beats, cold_steps, median_ms(warm),
                w.beats_to_periodic, w.steps, sol.segments[net.active_segments()[0]].tawss);
  }
  return 0;
}
