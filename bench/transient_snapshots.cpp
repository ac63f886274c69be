// Development tool (not a benchmark): full-model transient snapshots for the reduced transient model
// (issue 14). Runs the full LocalModel (offline/local/full_local_model.h) along a piecewise-linear N(t)
// schedule in slow steps of dt and writes, per step end, the chemistry fields, the lambda_a field and the
// sweep areas to a raw binary file (little-endian doubles) described by a JSON sidecar.
//
//   transient_snapshots OUT PATHOLOGY P_MEAN_MMHG DT_S t0:N0,t1:N1,... [--set k=v ...]
//   (times in min; the run starts from the steady state at N0)
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/config.h"
#include "common/units.h"
#include "offline/local/full_local_model.h"
#include "offline/mesh/mesh.h"
#include "runtime/local/local_model.h"

using namespace vasotone;

namespace {
std::vector<std::pair<double, double>> parse_schedule(const std::string& s) {
  std::vector<std::pair<double, double>> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto c = item.find(':');
    out.emplace_back(std::stod(item.substr(0, c)) * 60.0, std::stod(item.substr(c + 1)));
  }
  return out;
}
double at(const std::vector<std::pair<double, double>>& s, double t) {
  if (t <= s.front().first) return s.front().second;
  for (std::size_t k = 1; k < s.size(); ++k)
    if (t <= s[k].first) {
      const double f = (t - s[k - 1].first) / (s[k].first - s[k - 1].first);
      return s[k - 1].second + f * (s[k].second - s[k - 1].second);
    }
  return s.back().second;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 6) {
    std::fprintf(stderr, "usage: %s OUT PATHOLOGY P_MEAN_MMHG DT_S t0:N0,t1:N1,... [--set k=v ...]\n", argv[0]);
    return 2;
  }
  const std::string out = argv[1];
  const Pathology path = parse_pathology(argv[2]);
  const double pm = std::stod(argv[3]) * units::mmHg, dt = std::stod(argv[4]);
  const auto sched = parse_schedule(argv[5]);
  std::vector<std::string> sets;
  for (int i = 6; i + 1 < argc; i += 2) sets.push_back(argv[i + 1]);
  const Parameters p = load_parameters("", sets);
  auto model = offline::make_full_local_model(p);
  std::vector<double> sweep_p;
  for (int k = 0; k <= p.sweep.steps; ++k) sweep_p.push_back(p.sweep.pressure(k));
  ChemistryState s = model->steady_state({sched.front().second, pm, path});
  std::ofstream bin(out + ".bin", std::ios::binary);
  int steps = 0;
  std::size_t n_data = 0, n_el = 0;
  auto write = [&](double t, double N, const LocalResponse& r, const ChemistryState& st) {
    std::vector<double> row{t, N, r.media.no_ratio, r.media.ros_ratio, r.media.lambda_a, r.unloaded_radius};
    for (double pk : sweep_p) row.push_back(r.surrogate.area(pk));
    // The state's lambda_a field, then its chemistry fields (its data is the fields, then the lambda_a field).
    const std::vector<double> lambda_a = model->active_stretch(st);
    n_el = lambda_a.size();
    n_data = st.data.size() - n_el;
    row.insert(row.end(), lambda_a.begin(), lambda_a.end());
    row.insert(row.end(), st.data.begin(), st.data.begin() + static_cast<std::ptrdiff_t>(n_data));
    bin.write(reinterpret_cast<const char*>(row.data()), static_cast<std::streamsize>(row.size() * sizeof(double)));
    ++steps;
  };
  write(0.0, sched.front().second, model->steady({sched.front().second, pm, path}), s);
  const double t_end = sched.back().first;
  for (double t = dt; t <= t_end + 1e-9; t += dt) {
    const double N = at(sched, t);
    ChemistryState e;
    const LocalResponse r = model->advance(s, {N, pm, path}, dt, &e);
    write(t, N, r, e);
    s = e;
    std::fprintf(stderr, "t %.1f min N %.4f A0 %.5f cm2 la %.4f\n", t / 60, N, std::pow(r.unloaded_radius, 2) * units::pi / 1e-4,
                 r.media.lambda_a);
  }
  std::ofstream js(out + ".json");
  js << "{\"steps\": " << steps << ", \"n_sweep\": " << sweep_p.size() << ", \"n_elements\": " << n_el
     << ", \"n_data\": " << n_data << ", \"header\": 6, \"sweep_pressure\": [";
  for (std::size_t k = 0; k < sweep_p.size(); ++k) js << (k ? ", " : "") << sweep_p[k];
  js << "]}\n";
  return 0;
}
