#include "runtime/global/waveform_csv.h"

#include <cstdio>
#include <fstream>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/units.h"

namespace vasotone {

void write_waveform_csv(const std::string& path, const Network& net, const PeriodicSolution& sol) {
  AtomicFile file(path, "--waveform");  // fresh temporary (never a planted path), renamed when whole
  {
    std::ofstream out(file.temp_path(), std::ios::trunc);
    if (!out) throw IoError("--waveform: cannot write '" + path + "'");
    out << "t_s";
    for (const auto& name : net.segment_names())
      out << "," << name << ".P_up_mmHg," << name << ".P_down_mmHg," << name << ".Q_up_mL_per_s," << name
          << ".Q_down_mL_per_s," << name << ".p_mmHg," << name << ".q_mL_per_s," << name << ".r_mm," << name
          << ".tau_Pa";
    out << "\n";
    out.precision(10);
    const int ns = static_cast<int>(net.segment_names().size());
    for (std::size_t k = 0; k < sol.t.size(); ++k) {
      out << sol.t[k];
      for (int s = 0; s < ns; ++s) {
        const SegmentState st = net.segment_state(s, sol.y[k], sol.f[k]);
        out << "," << st.p_up / units::mmHg << "," << st.p_down / units::mmHg << "," << st.q_up / units::mL_per_s
            << "," << st.q_down / units::mL_per_s << "," << st.p / units::mmHg << "," << st.q / units::mL_per_s;
        if (std::isfinite(st.radius))
          out << "," << st.radius / units::mm << "," << st.tau;
        else
          out << ",,";
      }
      out << "\n";
    }
    out.close();
    if (!out) throw IoError("--waveform: write to '" + path + "' failed (disk full?)");
  }
  file.commit();
}

}  // namespace vasotone
