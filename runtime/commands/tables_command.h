#pragma once
// `vasotone tables info FILE`, `vasotone tables query FILE --no-ratio N ...` and `vasotone tables merge OUT IN...`
// (app/tables_command.cpp binds the options and prints; docs/tables.md).
#include <functional>
#include <string>
#include <vector>

#include "common/json.h"
#include "common/table/table_io.h"
#include "runtime/commands/command_input.h"
#include "runtime/local/local_model.h"
#include "runtime/reduced/reduced_transient_data.h"

namespace vasotone::commands {

struct TablesInfoOptions {
  ConfigInput input;  // the parameters the table's hash is compared with
  std::string file;
};

struct TablesInfoResult {
  std::string file;
  table::TableData table;  // read without the field datasets
  std::string run_hash;    // parameter_hash of the loaded parameters
  double fit_rms_max = 0;  // m^2, over the points done
  double sweep_max_pressure = 0;  // Pa
  int transient_fits = 0;
  std::vector<ReducedVariant> reduced;  // the reduced transient model (docs/tables.md section 7.1), if any
};

// Throws InputError naming the file when it is missing or damaged (read_table verifies it).
TablesInfoResult run_tables_info(const TablesInfoOptions& o);
// The reduced transient model's variants (`tables info` "reduced", `tables train` "variants"): name, modes, fields.
Json reduced_variants_json(const table::Grid& grid, const std::vector<ReducedVariant>& reduced);
Json tables_info_json(const TablesInfoResult& r);
std::string tables_info_text(const TablesInfoResult& r);

struct TablesQueryOptions {
  ConfigInput input;
  std::string file;
  Pathology pathology = Pathology::Healthy;  // "healthy" | "calcified"
  Fallback fallback = Fallback::Full;        // "full" | "error"
  double no_ratio = 1.0, mean_pressure_mmHg = 100.0;
  std::vector<double> pressures_mmHg;  // where to evaluate the lumen law; empty: the sweep pressures
  LocalModelFactory full_factory;      // for --fallback full (empty without the FE model)
  LineSink note;                       // each note as it arises (also kept in the result)
};

struct TablesQueryResult {
  std::string file, pathology, model;  // model: describe() of the local model
  bool regulation = true;               // tone.regulation of the parameters
  double no_ratio = 0, mean_pressure_mmHg = 0;
  LocalResponse response;
  std::vector<double> pressure_mmHg, area_cm2;  // the lumen law at the requested pressures
  std::vector<std::string> notes;
};

TablesQueryResult run_tables_query(const TablesQueryOptions& o);
Json tables_query_json(const TablesQueryResult& r);
std::string tables_query_text(const TablesQueryResult& r);

// `tables merge OUT IN1 IN2 ...`: shard tables of one build (--shard K/N) joined into one.
struct TablesMergeOptions {
  std::string out;
  std::vector<std::string> inputs;
  // Refines the merged table's surrogate lines (needs fit_surrogate: the FE model); empty: the merge stops with
  // an InputError saying so.
  std::function<void(table::TableData&)> finish;
};

struct TablesMergeResult {
  std::string file, parameter_hash;
  int inputs = 0, points_done = 0, points_total = 0;
  bool complete = false;
  int reduced_variants = 0;  // variants of the /reduced kept from the inputs (0: none had one)
};

TablesMergeResult run_tables_merge(const TablesMergeOptions& o);
Json tables_merge_json(const TablesMergeResult& r);
std::string tables_merge_text(const TablesMergeResult& r);

}  // namespace vasotone::commands
