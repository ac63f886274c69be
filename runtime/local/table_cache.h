#pragma once
// Process-wide cache of what the table local model reads from a table file (runtime/local/local_model_table.cpp):
// a sensitivity analysis (runtime/analysis/sensitivity_analysis.h) or a Python session makes thousands of table models
// of the same file, and reading the file (~0.1 s) and the element lambda_a fields (~9 MB, transient steps)
// dominated a run. The entries are keyed by path, size and modification time, so a rebuilt table is read
// again; they are immutable once made (shared, read-only, thread-safe). Errors are those of the readers
// (InputError naming the file) and are not cached.
#include <memory>
#include <string>

#include "common/table/table_io.h"
#include "runtime/local/table_interpolator.h"
#include "runtime/reduced/reduced_transient_data.h"

namespace vasotone {

struct CachedTable {
  std::shared_ptr<const table::TableData> meta;      // read_table(path, false)
  std::shared_ptr<const TableInterpolator> steady;   // TableInterpolator(*meta)
};
CachedTable cached_table(const std::string& path);

// The interpolator of `path` with the element lambda_a fields loaded (TableInterpolator::load_lambda_fields
// on /points/lambda_a), made once.
std::shared_ptr<const TableInterpolator> cached_table_with_fields(const std::string& path);

// The table's reduced transient model (/reduced, read_reduced; empty when the table has none), read and validated
// (validate_reduced: a sealed but implausible model is an InputError naming file and dataset) once.
std::shared_ptr<const std::vector<ReducedVariant>> cached_reduced(const std::string& path);
// The same with its chemistry truncated to `modes` + `modes` (coupling.reduced_chemistry_modes; 0 or more than the
// table has: the table's), truncated once per process.
std::shared_ptr<const std::vector<ReducedVariant>> cached_reduced(const std::string& path, int modes);

}  // namespace vasotone
