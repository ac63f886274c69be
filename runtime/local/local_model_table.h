#pragma once
// The table's steady states as a part of the composed local model (TableSteadyModel,
// runtime/local/composite_local_model.h), over the table's interpolation (TableInterpolator,
// runtime/local/table_interpolator.h).
#include <memory>
#include <string>

#include "common/table/table_io.h"
#include "runtime/local/local_model.h"
#include "runtime/local/model_notes.h"
#include "runtime/local/table_interpolator.h"

namespace vasotone {

// The table's steady states, one part of the composed local model (runtime/local/composite_local_model.h): opens and
// checks the table file (complete, schema, parameter hash; through runtime/local/table_cache.h), says which queries
// it covers (and, once per kind, why not), answers steady queries by interpolation, and reads the element
// lambda_a fields on the first transient step. It never calls the full model; the composed model does.
class TableSteadyModel {
 public:
  // Throws InputError when the file cannot be used (or was built with other parameters) and o.fallback ==
  // Error or there is no full model; otherwise notes the reason and in_use() is false.
  TableSteadyModel(const Parameters& p, const LocalModelOptions& o, ModelNotes& notes);
  TableSteadyModel(const TableSteadyModel&) = delete;
  TableSteadyModel& operator=(const TableSteadyModel&) = delete;

  // The table answers queries of this run at all (readable, complete, same parameter hash).
  bool in_use() const { return interp_ && unusable_.empty() && hash_reason_.empty(); }
  // Whether the table answers q (variant in *v); if not, notes the reason once per kind, or throws InputError
  // with Fallback::Error or without a full model (fall_back()).
  bool usable(const LocalQuery& q, int& v);
  // The variant of `pathology` with this run's tone regulation, -1 if not in_use() or not tabulated (no note).
  int variant(Pathology pathology) const;
  // For a query with usable(q, v): the interpolated response, and the steady state (data left empty: the
  // transient model's rest state goes there).
  LocalResponse steady(int v, const LocalQuery& q) const;
  ChemistryState steady_state(int v, const LocalQuery& q) const;
  // A query the table does not answer goes to the full model: InputError with Fallback::Error or without a full
  // model (naming the reason), else the note reason + consequence under `kind` (once).
  void fall_back(const std::string& kind, const std::string& reason, const std::string& consequence);
  // Reads the element lambda_a fields once (transient steps only; a damaged file: a note, or InputError with
  // Fallback::Error).
  void load_fields();

  const TableInterpolator& interpolator() const { return *interp_; }  // in_use() only
  int num_elements() const { return meta_->mesh.num_elements(); }     // of the table's mesh; in_use() only
  bool pchip_law() const { return pchip_law_; }                       // surrogate.law == "pchip"
  const std::string& path() const { return path_; }
  // One line for logs: "table tables/default.h5 (hash ..., N .., p_mean .., variants ...)".
  std::string describe() const;

 private:
  Parameters p_;
  LocalModelOptions o_;
  ModelNotes& notes_;
  std::string path_, hash_, unusable_, hash_reason_;
  std::shared_ptr<const TableInterpolator> interp_;  // shared by the models of one table file (table_cache.h)
  std::shared_ptr<const table::TableData> meta_;     // the table without fields
  bool pchip_law_ = false;
  bool fields_loaded_ = false;
};

}  // namespace vasotone
