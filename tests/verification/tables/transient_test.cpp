// Slow-time transients from a table (the lag filter of runtime/local/lag_transient_model.h) against the full
// model's transient (offline/local/full_local_model.h) for the paper's Sect. 3.1 inputs: the TAWSS ramped
// by +50 % and -50 % over 2 min, i.e. N = 1 -> 1.44 and 1 -> 0.56 (Eq. 24, basal parameters), then held.
// Coarse mesh, one p_mean; the measured errors are written to the log for docs/tables.md.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <cstdio>
#include <cstdlib>

#include "../../offline/tables/table_test_support.h"
#include "common/tone_maps.h"
#include "offline/local/full_local_model.h"
#include "offline/tables/point_solver.h"
#include "offline/tables/surrogate_grid.h"
#include "tests/verification/tables/fe_line_table.h"

using namespace vasotone;

namespace {
struct Errors {
  double area = 0, no = 0, lambda = 0;
  double area_late = 0;  // once the ramp has ended and the tone has settled (t >= 3 min)
};

Errors compare_ramp(const Parameters& p, const std::string& table_path, double n_end, double p_mean) {
  LocalModelOptions o;
  o.table_path = table_path;
  o.fallback = Fallback::Error;
  Parameters lag_only = p;  // the lag model's own error: every step answered by it (no vouching, no hand-over)
  lag_only.coupling.table_transient_tolerance = 1.0;
  auto tab = make_table_local_model(lag_only, o);
  auto full = offline::make_full_local_model(p);
  const LocalQuery q0{1.0, p_mean, Pathology::Healthy};
  ChemistryState st = tab->steady_state(q0), sf = full->steady_state(q0);
  const double dt = 60.0;
  Errors e;
  for (int k = 1; k <= 12; ++k) {
    const double t = k * dt;
    const double N = 1.0 + (n_end - 1.0) * std::min(t / 120.0, 1.0);  // 2-min linear ramp, then held
    ChemistryState nt, nf;
    const LocalResponse rt = tab->advance(st, {N, p_mean, Pathology::Healthy}, dt, &nt);
    const LocalResponse rf = full->advance(sf, {N, p_mean, Pathology::Healthy}, dt, &nf);
    REQUIRE(rt.source == LocalSource::Table);
    double ea = 0;
    for (int j = 0; j <= p.sweep.steps; ++j) {
      const double pj = p.sweep.max_pressure * j / p.sweep.steps;
      ea = std::max(ea, std::abs(rt.surrogate.area(pj) / rf.surrogate.area(pj) - 1));
    }
    e.area = std::max(e.area, ea);
    if (t >= 180.0) e.area_late = std::max(e.area_late, ea);
    if (std::getenv("VASOTONE_TEST_VERBOSE"))
      for (double pj : {0.0, 60 * units::mmHg, 120 * units::mmHg, 250 * units::mmHg})
        std::printf("      p %5.0f mmHg: A table %.4f full %.4f cm^2 (full a %.4g b %.3g c %.4g d %.4g, rms %.3g; unloaded r %.4f vs %.4f mm)\n",
                    pj / units::mmHg, rt.surrogate.area(pj) / units::cm2, rf.surrogate.area(pj) / units::cm2,
                    rf.surrogate.coefficients.a / units::cm2, rf.surrogate.coefficients.b, rf.surrogate.coefficients.c / units::mmHg, rf.surrogate.coefficients.d / units::cm2,
                    rf.fit_rms / units::cm2, rt.unloaded_radius / units::mm, rf.unloaded_radius / units::mm);
    e.no = std::max(e.no, std::abs(rt.media.no_ratio - rf.media.no_ratio));
    e.lambda = std::max(e.lambda, std::abs(rt.media.lambda_a - rf.media.lambda_a));
    std::printf("  t = %4.0f s  N = %.3f  NO mean table %.4f full %.4f  lambda_a table %.4f full %.4f  A(p) %.2f %%\n", t, N,
                rt.media.no_ratio, rf.media.no_ratio, rt.media.lambda_a, rf.media.lambda_a, 100 * ea);
    st = nt;
    sf = nf;
  }
  return e;
}
}  // namespace

TEST_CASE("table transients (lag filter + tabulated steady states) against the full model's transient") {
  const Parameters p = testing::coarse_parameters();
  const std::string dir = testing::temp_dir("transient");
  const double p_mean = 100 * units::mmHg;
  const std::string out = dir + "/t.h5";
  testing::build_fe_line_table(p,
                               {0.0, 0.5, 0.7, 0.8, 0.85, 0.9, 0.925, 0.95, 0.9625, 0.975, 0.9875, 1.0, 1.0125, 1.025,
                                1.0375, 1.05, 1.075, 1.1, 1.15, 1.2, 1.3, 1.5, 2.0},
                               p_mean, out);
  // Eq. 24 at +-50 % TAWSS (the basal TAWSS value cancels in N - 1 = slope (tau - tau_b) / P_NO^b).
  const double tau_b = 1.7;
  const double n_up = endothelial_no_ratio(p, 1.5 * tau_b, tau_b, 0.0), n_down = endothelial_no_ratio(p, 0.5 * tau_b, tau_b, 0.0);
  std::printf("ramp up to N = %.3f:\n", n_up);
  const Errors up = compare_ramp(p, out, n_up, p_mean);
  std::printf("ramp down to N = %.3f:\n", n_down);
  const Errors down = compare_ramp(p, out, n_down, p_mean);
  std::printf("max errors: up A(p) %.2f %%, NO %.4f, lambda_a %.4f; down A(p) %.2f %%, NO %.4f, lambda_a %.4f\n",
              100 * up.area, up.no, up.lambda, 100 * down.area, down.no, down.lambda);
  // Bounds with a margin over the measured errors (docs/tables.md, "Transients"): media-mean NO within
  // 0.016 (ratio to basal) throughout (measured 0.011 up, 0.008 down with the media-mean lags fitted at
  // N = 1.2; the former fit at N = 1, whose step crosses the tone switch, erred by 0.024 up); lambda_a
  // within 0.06 while the tone switches (the first minute of the up-ramp: the lags do not resolve the NO
  // front); A(p) within 1.5 % on the down-ramp (the tone saturates quickly) and within 0.1 % once the
  // tone has settled.
  CHECK(up.no < 0.016);
  CHECK(down.no < 0.016);
  CHECK(up.lambda < 0.06);
  CHECK(down.lambda < 0.06);
  CHECK(down.area < 0.015);
  CHECK(up.area_late < 1e-3);
  CHECK(down.area_late < 1e-3);
  std::filesystem::remove_all(dir);
}
