// Benchmark: one periodic solve of the default network (paper Sect. 2.4.2) with Table 4's basal
// surrogate, both integrators, cold start (mean-flow steady state) and warm start (previous periodic
// state, as in the coupling iterations). Prints the median CPU time (one thread) of repeated solves.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <vector>

#include "runtime/inflow.h"
#include "runtime/network.h"
#include "runtime/periodic.h"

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

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::atoi(argv[1]) : 50;
  for (const char* method : {"cvode", "backward-euler", "sdirk3"}) {
    Parameters p;
    p.integration.method = method;
    Network net(p);
    for (int s : net.active_segments()) net.set_surrogate(s, Surrogate::table4_basal());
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
    Surrogate law = Surrogate::table4_basal();
    law.a *= 1.01;
    for (int s : net.active_segments()) net.set_surrogate(s, law);
    PeriodicSolution w;
    for (int r = 0; r < reps; ++r) {
      const double t0 = cpu_ms();
      w = solve_periodic(net, *inflow, p.integration, sol.y_start);
      warm.push_back(cpu_ms() - t0);
    }
    std::printf("%-15s cold: %8.3f ms (%d beats + %d physical, %ld steps) | warm (1%% change): %8.3f ms (%d beats, %ld steps) | TAWSS %.5f Pa\n",
                method, median_ms(cold), cold_beats, p.integration.physical_beats, cold_steps, median_ms(warm),
                w.beats_to_periodic, w.steps, sol.segments[net.active_segments()[0]].tawss);
  }
  return 0;
}
