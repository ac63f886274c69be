#include "runtime/network/output.h"

#include <cmath>
#include <limits>

#include "common/text.h"

namespace vasotone::network {

OutputOptions output_options(const SimulationParameters& p) {
  return OutputOptions{p.output_variable_based, p.output_mean_only, p.output_derivative};
}

namespace {

// The rows of one name: the series of the given unknowns (y, then y' when derivative), or their means.
void add_rows(OutputTable& out, const std::string& name, const std::vector<int>& dofs, const Trajectory& t,
              const OutputOptions& o) {
  const std::size_t n = t.states.size();
  auto row_of = [&](std::size_t k) {
    std::vector<double> v;
    for (int d : dofs) v.push_back(t.states[k].y[d]);
    if (o.derivative)
      for (int d : dofs) v.push_back(t.states[k].yd[d]);
    return v;
  };
  if (o.mean_only) {
    std::vector<double> mean(dofs.size() * (o.derivative ? 2 : 1), 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      const std::vector<double> v = row_of(k);
      for (std::size_t c = 0; c < v.size(); ++c) mean[c] += v[c];
    }
    for (double& x : mean) x /= static_cast<double>(n);
    out.names.push_back(name);
    out.times.push_back(std::numeric_limits<double>::quiet_NaN());
    out.values.push_back(mean);
    return;
  }
  for (std::size_t k = 0; k < n; ++k) {
    out.names.push_back(name);
    out.times.push_back(t.times[k]);
    out.values.push_back(row_of(k));
  }
}

}  // namespace

OutputTable output_table(const NetworkModel& m, const Trajectory& t, const OutputOptions& o) {
  OutputTable out;
  if (o.variable_based) {
    out.columns = {"y"};
    if (o.derivative) out.columns.push_back("ydot");
    for (int k = 0; k < m.size(); ++k) add_rows(out, m.variables()[k], {k}, t, o);
    return out;
  }
  out.columns = {"flow_in", "flow_out", "pressure_in", "pressure_out"};
  if (o.derivative)
    for (const char* c : {"d_flow_in", "d_flow_out", "d_pressure_in", "d_pressure_out"}) out.columns.push_back(c);
  for (const auto& e : m.elements()) {
    if (e->category() != Category::Vessel) continue;
    const Node &a = *e->inlets()[0], &b = *e->outlets()[0];
    add_rows(out, e->name(), {a.flow, b.flow, a.pressure, b.pressure}, t, o);
  }
  return out;
}

namespace {
// A name as one CSV field (RFC 4180): quoted, inner quotes doubled, when it holds a comma, a quote or a line break;
// the peer's names (letters, digits, '_', ':') are written as they are.
std::string quoted_csv_name(const std::string& name) {
  if (name.find_first_of(",\"\r\n") == std::string::npos) return name;
  std::string out = "\"";
  for (char c : name) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}
}  // namespace

std::string to_csv(const OutputTable& table) {
  std::string s = "name,time";
  for (const std::string& c : table.columns) s += "," + c;
  s += "\n";
  for (std::size_t r = 0; r < table.names.size(); ++r) {
    s += quoted_csv_name(table.names[r]);
    s += ",";
    if (!std::isnan(table.times[r])) s += text::exact(table.times[r]);
    for (double x : table.values[r]) {
      s += ",";
      s += text::exact(x);
    }
    s += "\n";
  }
  return s;
}

}  // namespace vasotone::network
