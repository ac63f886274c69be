// Benchmark: one periodic solve of the default network (paper Sect. 2.4.2) with Table 4's basal
// surrogate, both integrators, cold start (mean-flow steady state) and warm start (previous periodic
// state, as in the coupling iterations). Prints the median wall time of repeated solves.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "runtime/inflow.h"
#include "runtime/network.h"
#include "runtime/periodic.h"

using namespace vasotone;

static double median_ms(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::atoi(argv[1]) : 50;
  for (const char* method : {"cvode", "backward-euler"}) {
    Parameters p;
    p.integration.method = method;
    Network net(p);
    for (int s : net.active_segments()) net.set_surrogate(s, Surrogate::table4_basal());
    const auto inflow = make_inflow(p);
    PeriodicSolution sol;
    std::vector<double> cold, warm;
    for (int r = 0; r < reps; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      sol = solve_periodic(net, *inflow, p.integration);
      auto t1 = std::chrono::steady_clock::now();
      cold.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    const int cold_beats = sol.beats_to_periodic;
    const long cold_steps = sol.steps;
    // Warm start: a slightly different law, started from the previous periodic state.
    Surrogate law = Surrogate::table4_basal();
    law.a *= 1.01;
    for (int s : net.active_segments()) net.set_surrogate(s, law);
    PeriodicSolution w;
    for (int r = 0; r < reps; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      w = solve_periodic(net, *inflow, p.integration, sol.y_start);
      auto t1 = std::chrono::steady_clock::now();
      warm.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    std::printf("%-15s cold: %8.3f ms (%d beats + %d physical, %ld steps) | warm (1%% change): %8.3f ms (%d beats, %ld steps) | TAWSS %.5f Pa\n",
                method, median_ms(cold), cold_beats, p.integration.physical_beats, cold_steps, median_ms(warm),
                w.beats_to_periodic, w.steps, sol.segments[net.active_segments()[0]].tawss);
  }
  return 0;
}
