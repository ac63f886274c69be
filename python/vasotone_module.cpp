// The Python module `vasotone` (pybind11; docs/python.md): runs, global solves, networks and table queries in-process,
// results as numpy arrays in the units their names carry (the `vasotone run` / `global` / `tables query`
// output names). Bad input raises vasotone.InputError (a ValueError), a solver failure vasotone.SolverError
// (a RuntimeError), with the CLI's messages.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cstdlib>
#include <exception>
#include <future>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "common/config.h"
#include "common/errors.h"
#include "common/interrupt.h"
#include "common/units.h"
#include "python/model_hooks.h"
#include "runtime/commands/global_command.h"
#include "runtime/commands/network_command.h"
#include "runtime/commands/run_command.h"
#include "runtime/global/network.h"
#include "runtime/global/periodic.h"
#include "runtime/local/local_model.h"
#include "runtime/output/columns.h"

namespace py = pybind11;
using namespace vasotone;

namespace {

using Arrays = std::map<std::string, py::array_t<double>>;

py::array_t<double> array(const std::vector<double>& v) { return py::array_t<double>(v.size(), v.data()); }

// --set as a dict {"section.key": value}; values as Python would print them (True -> true).
std::vector<std::string> overrides(const py::dict& set) {
  std::vector<std::string> out;
  for (const auto& [k, v] : set) {
    std::string value;
    if (py::isinstance<py::bool_>(v)) value = v.cast<bool>() ? "true" : "false";
    else if (py::isinstance<py::str>(v)) value = "\"" + v.cast<std::string>() + "\"";
    else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
      value = "[";
      for (const auto& e : v) value += (value.size() > 1 ? ", " : "") + py::str(e).cast<std::string>();
      value += "]";
    } else value = py::str(v).cast<std::string>();
    out.push_back(py::str(k).cast<std::string>() + "=" + value);
  }
  return out;
}

// A table's local model as `vasotone tables query` makes it: the table given, else the shipped one
// (default_table_path, the executable's rule), with the FE model as the fallback where the module has it.
LocalModelOptions local_options(const std::string& table, const std::string& fallback) {
  const std::optional<Fallback> fb = parse_choice<Fallback>(fallback);
  if (!fb) throw InputError("fallback: must be full or error, got '" + fallback + "'");
  LocalModelOptions lo;
  lo.table_path = table.empty() ? default_table_path() : table;
  lo.fallback = *fb;
  lo.full_factory = python::model_hooks().full_factory;
  lo.notify = [](const std::string& line) { std::cerr << "vasotone: " << line << "\n"; };
  return lo;
}

// The fast-time waveforms of one periodic solution: t_s and per segment the columns of runtime/output/columns.h
// (p_mmHg, q_mL_per_s, r_mm, tau_Pa, R, C), computed with the active segments' laws of that solution.
py::dict waveforms(const Network& net_in, const PeriodicSolution& sol, const std::vector<int>& active,
                   const std::vector<Surrogate>& laws) {
  Network net = net_in;
  for (std::size_t i = 0; i < active.size() && i < laws.size(); ++i) net.set_surrogate(active[i], laws[i]);
  py::dict w;
  w["t_s"] = array(sol.t);
  for (std::size_t s = 0; s < net.segment_names().size(); ++s) {
    const WaveColumns columns = waveform_columns(net, sol, static_cast<int>(s));
    py::dict g;
    for (std::size_t c = 0; c < columns.size(); ++c) g[kWaveColumns[c].key] = array(columns[c]);
    w[py::str(net.segment_names()[s])] = g;
  }
  return w;
}

struct RunResult {
  std::string scenario;
  double tau_b_Pa = 0;
  bool complete = true;
  std::string failure;
  std::vector<std::string> active_segments;
  py::dict slow;        // t_min, heart_rate_bpm, iterations + the first active segment's columns
  py::dict segments;    // per active segment: its columns
  py::list waveforms;   // per slow step: {t_s, <segment>: {p_mmHg, ...}}
  py::dict parameters;  // effective parameters (config units), as `vasotone params --json`
};

// Ctrl-C during long work (issue 27): `work` runs on a thread of its own with the GIL released, while this
// (the calling) thread checks Python's signals every 50 ms. Python's handler only sets a flag, which
// PyErr_CheckSignals turns into the pending KeyboardInterrupt; the request then reaches the solvers' safe points
// (common/interrupt.h: every Newton iteration, periodic-solve beat and slow step), the work ends within a slow
// step, and KeyboardInterrupt is raised here. Other exceptions of the work are rethrown as they are.
template <class Work>
auto interruptibly(Work&& work) -> decltype(work()) {
  const InterruptScope scope;
  std::packaged_task<decltype(work())()> task(std::forward<Work>(work));
  std::future<decltype(work())> done = task.get_future();
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    std::thread worker(std::move(task));
    while (done.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      py::gil_scoped_acquire gil;
      if (!interrupted && PyErr_CheckSignals() != 0) {
        interrupted = true;
        request_interrupt();
      }
    }
    worker.join();
  }
  if (interrupted) throw py::error_already_set();
  return done.get();
}

py::object json_to_python(const Json& j) {
  return py::module_::import("json").attr("loads")(j.dump(0));
}

// The slow-step columns (runtime/output/columns.h) of every active segment, and the first one's in `slow`.
void add_slow_columns(const ScenarioResult& r, RunResult& out) {
  std::vector<double> t, hr, it;
  for (const auto& s : r.steps) {
    t.push_back(s.t / units::minute);
    hr.push_back(s.heart_rate / units::bpm);
    it.push_back(s.iterations);
  }
  out.slow["t_min"] = array(t);
  out.slow["heart_rate_bpm"] = array(hr);
  out.slow["iterations"] = array(it);
  for (std::size_t i = 0; i < r.active.size(); ++i) {
    py::dict seg;
    for (const auto& c : kSlowColumns) {
      std::vector<double> v;
      for (const auto& s : r.steps) v.push_back(i < s.segments.size() ? c.value(s.segments[i]) * c.scale : NAN);
      seg[c.key] = array(v);
      if (i == 0) out.slow[c.key] = array(v);
    }
    out.segments[py::str(r.active[i])] = seg;
  }
}

// vasotone.run: `vasotone run` in-process (the commands layer's run_study, with the executable's table store,
// fallback and FE hooks), without the results files and with Ctrl-C through `interruptibly`.
RunResult run(const std::string& scenario, const py::dict& set, bool full, const std::string& table,
              const std::string& fallback, bool quiet, const std::string& tables, bool build_tables, bool allow_long) {
  commands::RunOptions o;
  o.scenario = scenario;
  o.input.sets = overrides(set);
  o.table = table;
  o.tables = tables;
  o.fallback = parse<Fallback>(fallback, "--fallback");  // the boundary: the options hold the enum
  o.full = full;
  o.build_tables = build_tables;
  o.allow_long = allow_long;
  o.write_outputs = false;
  o.own_signals = false;
  const python::ModelHooks hooks = python::model_hooks();
  o.full_factory = hooks.full_factory;
  if (build_tables) o.build_table = hooks.build_table;
  o.notify = [](const std::string& line) { std::cerr << "vasotone: " << line << "\n"; };
  if (!quiet) o.progress = o.note = [](const std::string& line) { std::cerr << line << "\n"; };
  const commands::RunResult res = interruptibly([&] { return commands::run_study(o); });
  const ScenarioResult& r = res.scenario;
  RunResult out;
  out.scenario = r.name;
  out.tau_b_Pa = r.tau_b;
  out.complete = r.complete;
  out.failure = r.failure;
  out.active_segments = r.active;
  add_slow_columns(r, out);
  const Network net(res.parameters);
  const std::vector<int> active = net.active_segments();
  for (const auto& s : r.steps) {
    std::vector<Surrogate> laws;
    for (const auto& seg : s.segments) laws.push_back(seg.surrogate);
    py::dict w = s.global.t.empty() ? py::dict() : waveforms(net, s.global, active, laws);
    w["t_min"] = s.t / units::minute;
    out.waveforms.append(w);
  }
  out.parameters = json_to_python(parameters_to_json(res.parameters));
  if (!r.complete) throw SolverError("run incomplete: " + r.failure);
  return out;
}

// vasotone.global_solve: `vasotone global --json` in-process (the commands layer's run_global), with the
// waveforms as numpy arrays.
py::dict global_solve(const std::string& config, const py::dict& set, const std::vector<double>& surrogate,
                      bool allow_long) {
  commands::GlobalOptions o;
  o.allow_long = allow_long;
  o.input.config = config;
  o.input.sets = overrides(set);
  if (!surrogate.empty()) {
    if (surrogate.size() != 4) throw InputError("surrogate: expected four numbers a,b,c,d (cm^2, -, mmHg, cm^2)");
    o.surrogate = fmt::format("{:.17g},{:.17g},{:.17g},{:.17g}", surrogate[0], surrogate[1], surrogate[2], surrogate[3]);
  }
  const commands::GlobalResult r = interruptibly([&] { return commands::run_global(o); });
  py::dict j = json_to_python(commands::global_json(r));
  // Every segment's dict has tawss_Pa and r_mean_mm (zero on the passive ones), as before the commands layer.
  for (std::size_t s = 0; s < r.segments.size(); ++s) {
    py::dict g = j["segments"][py::str(r.segments[s])];
    if (!g.contains("tawss_Pa")) g["tawss_Pa"] = r.solution.segments[s].tawss;
    if (!g.contains("r_mean_mm")) g["r_mean_mm"] = r.solution.segments[s].r_mean / units::mm;
  }
  Network net(o.input.load());
  for (int s : net.active_segments()) net.set_surrogate(s, r.law);
  j["waveforms"] = waveforms(net, r.solution, {}, {});
  return j;
}

class Table {
 public:
  Table(const std::string& path, const std::string& config, const py::dict& set, const std::string& fallback)
      : p_(load_parameters(config, overrides(set))) {
    lo_ = local_options(path, fallback);
    model_ = make_table_local_model(p_, lo_);
    path_ = lo_.table_path;
  }
  py::dict query(double no_ratio, double mean_pressure_mmHg, const std::string& pathology) {
    if (!(no_ratio >= 0) || !std::isfinite(no_ratio)) throw InputError("--no-ratio must be a finite number >= 0");
    if (!(mean_pressure_mmHg >= 0) || !std::isfinite(mean_pressure_mmHg)) throw InputError("--mean-pressure-mmHg must be >= 0");
    const LocalQuery q{no_ratio, mean_pressure_mmHg * units::mmHg, parse_pathology(pathology)};
    const LocalResponse r = model_->steady(q);
    py::dict j;
    j["source"] = local_source_name(r.source);
    j["a_cm2"] = r.surrogate.coefficients.a / units::cm2;
    j["b"] = r.surrogate.coefficients.b;
    j["c_mmHg"] = r.surrogate.coefficients.c / units::mmHg;
    j["d_cm2"] = r.surrogate.coefficients.d / units::cm2;
    j["no_media_mean_ratio"] = r.media.no_ratio;
    j["ros_media_mean_ratio"] = r.media.ros_ratio;
    j["lambda_a_media_mean"] = r.media.lambda_a;
    j["unloaded_radius_mm"] = r.unloaded_radius / units::mm;
    std::vector<double> pr, ar;
    for (int k = 0; k <= p_.sweep.steps; ++k) {
      const double pk = p_.sweep.max_pressure * k / p_.sweep.steps;
      pr.push_back(pk / units::mmHg);
      ar.push_back(r.surrogate.area(pk) / units::cm2);
    }
    j["pressure_mmHg"] = array(pr);
    j["area_cm2"] = array(ar);
    return j;
  }
  std::string describe() const { return model_->describe(); }
  const std::string& path() const { return path_; }

 private:
  Parameters p_;
  LocalModelOptions lo_;
  std::unique_ptr<LocalModel> model_;
  std::string path_;
};

// The result of vasotone.network: the `vasotone network` table as numpy arrays, row names to columns.
struct NetworkRun {
  py::dict results;  // {name: {"time": array, "flow_in": array, ...}} (vessel-based) or {name: {"time", "y"}}
  py::object summary;  // the `--json` summary (cycles, steps, newton_iterations, cardiac_period, ...)
  std::string layout;  // "vessel" | "variable"
};

// vasotone.network(path_or_dict, periodic, method): `vasotone network FILE.json [--periodic] [--method M]`
// in-process (the commands layer's run_network); a dict is the file's JSON itself.
NetworkRun network_run(const py::object& source, bool periodic, const std::string& method, bool allow_long) {
  commands::NetworkOptions o;
  if (py::isinstance<py::dict>(source)) {
    o.text = py::module_::import("json").attr("dumps")(source).cast<std::string>();
    o.file = "the network dict";
  } else {
    o.file = py::str(py::module_::import("os").attr("fspath")(source)).cast<std::string>();
  }
  o.periodic = periodic;
  if (!method.empty()) {  // the boundary: the options hold the enum
    o.method = network::parse_method(method);
    if (!o.method)
      throw InputError("network: method: unknown integrator '" + method + "' (radau-iia or generalized-alpha)");
  }
  o.allow_long = allow_long;
  o.json_results = false;
  const commands::NetworkResult r = interruptibly([&] { return commands::run_network(o); });
  NetworkRun out;
  out.layout = r.variable_based ? "variable" : "vessel";
  out.summary = json_to_python(commands::network_json(r))["summary"];
  std::map<std::string, std::vector<std::size_t>> rows;  // rows of each name, in order
  std::vector<std::string> order;
  for (std::size_t i = 0; i < r.table.names.size(); ++i) {
    if (rows.find(r.table.names[i]) == rows.end()) order.push_back(r.table.names[i]);
    rows[r.table.names[i]].push_back(i);
  }
  for (const auto& name : order) {
    const auto& idx = rows[name];
    py::dict cols;
    std::vector<double> t(idx.size());
    for (std::size_t k = 0; k < idx.size(); ++k) t[k] = r.table.times[idx[k]];
    cols["time"] = array(t);
    for (std::size_t c = 0; c < r.table.columns.size(); ++c) {
      std::vector<double> v(idx.size());
      for (std::size_t k = 0; k < idx.size(); ++k) v[k] = r.table.values[idx[k]][c];
      cols[py::str(r.table.columns[c])] = array(v);
    }
    out.results[py::str(name)] = cols;
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(vasotone, m) {
  m.doc() = "vasotone: multiscale simulator of vascular tone regulation (docs/python.md)";
  m.attr("__version__") = VASOTONE_VERSION;
  // numpy and pybind11's numpy API (a function-local static) initialised here, under the import lock: initialised
  // lazily by the first array of a result, two threads returning at once deadlocked (one in the static's guard
  // holding the GIL, the other importing numpy without it; probe 2026-12-25).
  try {
    py::module_::import("numpy");
    (void)py::array_t<double>(0);
  } catch (const py::error_already_set&) {
    // no numpy in this interpreter: the module imports, and the first result that needs an array raises
  }
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<SolverError> solver_error(m, "SolverError", PyExc_RuntimeError);
  // pybind11's ExceptionTranslator is void (*)(std::exception_ptr): the parameter is by value by its signature.
  py::register_exception_translator([](std::exception_ptr p) {  // NOLINT(performance-unnecessary-value-param)
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const SolverError& e) {
      solver_error(e.what());
    } catch (const Interrupted& e) {  // another run's Ctrl-C reached this one's safe point
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });
  py::class_<RunResult>(m, "RunResult", "the result of vasotone.run (the `vasotone run --json` quantities as numpy arrays)")
      .def_readonly("scenario", &RunResult::scenario)
      .def_readonly("tau_b_Pa", &RunResult::tau_b_Pa)
      .def_readonly("complete", &RunResult::complete)
      .def_readonly("active_segments", &RunResult::active_segments)
      .def_readonly("slow", &RunResult::slow, "slow steps: t_min, heart_rate_bpm, iterations, tawss_Pa, ... (numpy)")
      .def_readonly("segments", &RunResult::segments, "per active segment: the slow-step columns (numpy)")
      .def_readonly("waveforms", &RunResult::waveforms, "per slow step: t_min, t_s and per segment p_mmHg, q_mL_per_s, r_mm, tau_Pa, R, C")
      .def_readonly("parameters", &RunResult::parameters, "the effective parameters (config units)")
      .def("__repr__", [](const RunResult& r) {
        return "<vasotone.RunResult '" + r.scenario + "': tau_b " + std::to_string(r.tau_b_Pa) + " Pa, " +
               std::to_string(py::len(r.waveforms)) + " slow steps>";
      });
  m.def("run", &run, py::arg("scenario"), py::arg("set") = py::dict(), py::arg("full") = false, py::arg("table") = "",
        py::arg("fallback") = "full", py::arg("quiet") = true, py::arg("tables") = "", py::arg("build_tables") = false,
        py::arg("allow_long") = false,
        "Run a study (scenario TOML) as `vasotone run` does, without writing its results files; set = "
        "{'section.key': value} as --set; table: one table for every segment (as --table), else each segment's "
        "table from the store `tables` (as --tables; default $VASOTONE_TABLES or the shipped table's folder); "
        "build_tables, allow_long: as --build-tables, --allow-long.");
  m.def("global_solve", &global_solve, py::arg("config") = "", py::arg("set") = py::dict(),
        py::arg("surrogate") = std::vector<double>{}, py::arg("allow_long") = false,
        "One periodic solve of the network as `vasotone global` (surrogate a,b,c,d in cm^2, -, mmHg, cm^2; "
        "allow_long as --allow-long).");
  py::class_<NetworkRun>(m, "NetworkRun", "the result of vasotone.network (the `vasotone network` table as numpy arrays)")
      .def_readonly("results", &NetworkRun::results, "{name: {'time': array, column: array, ...}} in the peer's columns")
      .def_readonly("summary", &NetworkRun::summary, "cycles, steps, newton_iterations, cardiac_period, ... (--json)")
      .def_readonly("layout", &NetworkRun::layout, "'vessel' (flow_in, flow_out, pressure_in, pressure_out) or 'variable'")
      .def("__repr__", [](const NetworkRun& r) {
        return "<vasotone.NetworkRun: " + std::to_string(py::len(r.results)) + " " + r.layout + " rows>";
      });
  m.def("network", &network_run, py::arg("source"), py::arg("periodic") = false, py::arg("method") = "",
        py::arg("allow_long") = false,
        "Run a network in svZeroDSolver's JSON format (a path or the JSON as a dict) as `vasotone network` does, "
        "with the file's own simulation_parameters; periodic=True: the last beat of the converged periodic state; "
        "method: 'radau-iia' (the default when empty) or 'generalized-alpha' (the peer's scheme); allow_long: "
        "run a file estimated at over an hour or 4 GiB (as --allow-long).");
  py::class_<Table>(m, "Table", "a local-model table (HDF5), as `vasotone tables query`")
      .def(py::init<const std::string&, const std::string&, const py::dict&, const std::string&>(), py::arg("path") = "",
           py::arg("config") = "", py::arg("set") = py::dict(), py::arg("fallback") = "full")
      .def("query", &Table::query, py::arg("no_ratio"), py::arg("mean_pressure_mmHg") = 100.0,
           py::arg("pathology") = "healthy")
      .def_property_readonly("path", &Table::path)
      .def("describe", &Table::describe);
}
