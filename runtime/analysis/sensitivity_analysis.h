#pragma once
// `vasotone sensitivity`: the spec file, the models a sample runs, and the analysis driver (threads,
// checkpoint, failure policy) around the estimators of runtime/analysis/sensitivity.h. docs/sensitivity.md has the
// spec format; the command (runtime/commands/sensitivity_command.h) runs it, the CLI only binds options and prints.
#include <functional>
#include <string>
#include <vector>

#include "common/json.h"
#include "common/parameters.h"
#include "runtime/local/local_model.h"
#include "runtime/analysis/sensitivity.h"

namespace vasotone::sensitivity {

struct ParameterSpec {
  std::string key;  // a --set key (section.key), or x1.. for the analytic models; or a name when `set` is given
  Distribution dist;
  std::string set;  // optional: the --set text with {} standing for the value, e.g.
                    // "scenario.heart_rate_bpm=[60, 60, 120, 120, {}, {}]" (one value in several places)
  std::string assignment(double value) const;  // the --set text of one value
};
struct OutputSpec {
  std::string name, expression, units;  // units: given, or the expression's own (runtime/output/output_expression.h)
};

struct Spec {
  std::string file;
  SensitivityModel model = SensitivityModel::Scenario;  // "scenario" | "ishigami" | "linear"
  std::string scenario;             // scenario file, resolved against the spec's folder
  std::vector<std::string> set;     // fixed overrides of the scenario's parameters (then the CLI's --set)
  int base_samples = 1024;          // N
  EstimatorOptions estimator;
  OnFailure on_failure = OnFailure::Stop;  // "stop" | "exclude" (the failed run's whole base row)
  double ishigami_a = 7.0, ishigami_b = 0.1;
  std::vector<double> coefficients; // linear model
  std::vector<ParameterSpec> parameters;
  std::vector<OutputSpec> outputs;
  std::vector<std::string> names() const;
};

// Reads the spec; `overrides` are the CLI's --set: sensitivity.KEY=VALUE sets a key of the [sensitivity]
// table, any other is appended to `set` (a fixed parameter of every run). InputError naming the key.
Spec read_spec(const std::string& path, const std::vector<std::string>& overrides);

// A model run: the outputs (one per spec output) at the physical parameter values x. Throws SolverError
// (or InputError for a value the parameter registry refuses) when the run fails. Called concurrently.
using SampleModel = std::function<std::vector<double>(const std::vector<double>& x)>;

// Ishigami or linear (spec.model); output "y".
SampleModel analytic_model(const Spec& spec);
// Exact indices of the analytic model (for reports and tests).
ExactIndices analytic_exact(const Spec& spec);

struct ScenarioModelOptions {
  bool full = false;               // --full: the FE local model everywhere
  LocalModelOptions local;         // table path, fallback, full factory
};
// The parameters every run starts from: the scenario file, then spec.set.
Parameters base_parameters(const Spec& spec);
// On the table path, the parameters whose range changes the table's parameter hash (common/table/table_io.h):
// each key is applied at both ends of its range (normal: mean +- 3 sd) and the hash compared. InputError
// naming the first such key.
void check_table_keys(const Spec& spec, const Parameters& base);
// Parses every output expression (InputError naming the output) and fills the units not given from the
// expression (a lone series or tau_b); InputError if an expression that combines quantities has no units.
void resolve_outputs(Spec& spec, const Parameters& base);
// A run of the scenario with the sample's parameters (in-process, one local model per active segment).
SampleModel scenario_model(const Spec& spec, const Parameters& base, const ScenarioModelOptions& o);

struct AnalysisOptions {
  int threads = 1;
  std::string checkpoint;  // file; empty: none. Appended after every run; read first (resume).
  std::string context;     // what else the run values depend on (path, fallback): keys the checkpoint
  // Named content hashes of the other inputs the runs read (the table's data checksum, the files the parameters
  // name: heart.waveform_csv, ...): key the checkpoint too, and a refusal names the ones that differ.
  std::vector<std::pair<std::string, std::string>> inputs;
  std::function<void(const std::string&)> progress;  // a line now and then (ETA), and failures
  // MPI: rank `rank` of `ranks` runs the runs r with r % ranks == rank and writes them to its own checkpoint
  // file (checkpoint.K.txt beside the main one, rank 0 the main one); after a barrier every rank reads all
  // files, so each has every run (the files are the gather: a shared folder is needed). barrier: collective.
  int rank = 0, ranks = 1;
  std::function<void()> barrier;
};

struct Analysis {
  Spec spec;
  SaltelliDesign design;
  std::vector<double> x;            // runs x d, physical values
  std::vector<double> y;            // runs x outputs (NaN where not run or failed)
  std::vector<char> status;         // per run: 0 not run, 1 ok, 2 failed
  std::vector<std::string> failure; // per run, the message of a failed run
  std::vector<char> use_row;        // per base row: 1 used in the estimates
  std::vector<Indices> indices;     // per output
  int resumed = 0;                  // runs read from the checkpoint
  int failed = 0;                   // failed runs
  int excluded_rows = 0;
  double wall_seconds = 0;          // this invocation
  int runs() const { return design.runs(); }
};

// Runs what is not in the checkpoint (threads take runs in index order; results stored by index, so the
// indices do not depend on the split), then estimates. With on_failure = "stop" a failed run stops the
// analysis: SolverError naming the run and its message (finished runs stay in the checkpoint).
Analysis run_analysis(const Spec& spec, const SampleModel& model, const AnalysisOptions& o);

// The --json object: parameters, runs, outputs [{name, S1, ST, S1_ci, ST_ci}], plus the details.
Json analysis_json(const Analysis& a);
std::string analysis_text(const Analysis& a);
// results.h5 in dir (written as results.h5.partial, then renamed): samples, outputs, indices, CIs.
std::string write_analysis_h5(const std::string& dir, const Analysis& a, const std::string& parameters_text);

}  // namespace vasotone::sensitivity
