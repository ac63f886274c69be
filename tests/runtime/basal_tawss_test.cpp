// The paper's basal global solve (Sect. 2.4.2, Fig. 5): Table 4's lambda_a = 0.75 surrogate in the
// default network must give a basal TAWSS within 3 % of the paper's 1.74 Pa; the time step and the
// integrator must not matter.
#include <catch2/catch.hpp>

#include "runtime/global/inflow.h"
#include "runtime/global/network.h"
#include "runtime/global/periodic.h"

using namespace vasotone;

namespace {
double basal_tawss(const std::string& method, int steps_per_beat) {
  Parameters p;
  p.integration.method = parse<IntegrationMethod>(method, "test");
  p.integration.steps_per_beat = steps_per_beat;
  Network net(p);
  const int s = net.segment_index("active");
  net.set_surrogate(s, Surrogate::table4_basal());
  const auto inflow = make_inflow(p);
  return solve_periodic(net, *inflow, p.integration).segments[s].tawss;
}
}  // namespace

TEST_CASE("global: basal TAWSS within 3 % of the paper's 1.74 Pa, step and integrator independent", "[global][paper]") {
  const double cv = basal_tawss("cvode", 0);
  const double be = basal_tawss("backward-euler", 2000);
  const double be_half = basal_tawss("backward-euler", 4000);
  const double sd = basal_tawss("sdirk3", 0);
  INFO("cvode " << cv << " Pa, BE " << be << " Pa, BE dt/2 " << be_half << " Pa");
  REQUIRE(std::fabs(cv / 1.74 - 1) < 0.03);
  REQUIRE(std::fabs(be_half / be - 1) < 1e-3);  // halving the time step: < 0.1 %
  REQUIRE(std::fabs(be / cv - 1) < 5e-3);       // backward Euler vs SUNDIALS: < 0.5 %
  REQUIRE(std::fabs(sd / cv - 1) < 1e-4);       // the fast fixed-step SDIRK3 vs SUNDIALS
}

TEST_CASE("global: cosine pulse of Eq. 31 delivers the stroke volume each beat", "[global][inflow]") {
  CosinePulse pulse(2.0, 93.3333e-6);  // 120 bpm
  REQUIRE(pulse.amplitude() == Approx(4 * 2.0 * 93.3333e-6));
  REQUIRE(pulse.mean_flow() * pulse.period() == Approx(93.3333e-6).epsilon(1e-6));
  REQUIRE(pulse.flow(0.3) == 0.0);  // filling half of the beat
}
