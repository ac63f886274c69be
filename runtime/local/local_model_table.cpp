// The table's steady states (runtime/local/local_model_table.h).
#include "runtime/local/local_model_table.h"

#include "runtime/local/table_cache.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/errors.h"
#include "common/units.h"

namespace vasotone {

// ---- the table's steady states (TableSteadyModel) --------------------------------------------------
namespace {

std::string mmHg_text(double pa) { return note_number(pa / units::mmHg); }

// The keys whose values differ between two canonical texts ("section.key=value" lines).
std::string differing_keys(const std::string& a, const std::string& b) {
  auto lines = [](const std::string& s) {
    std::vector<std::string> v;
    std::stringstream ss(s);
    for (std::string l; std::getline(ss, l);) v.push_back(l);
    return v;
  };
  const auto la = lines(a), lb = lines(b);
  std::string out;
  int shown = 0;
  for (const auto& l : lb) {
    if (std::find(la.begin(), la.end(), l) != la.end()) continue;
    const auto eq = l.find('=');
    const std::string key = l.substr(0, eq);
    std::string table_value = "(absent)";
    for (const auto& m : la)
      if (m.rfind(key + "=", 0) == 0) table_value = m.substr(eq + 1);
    if (shown++ < 4) out += (out.empty() ? "" : ", ") + key + " = " + l.substr(eq + 1) + " (table: " + table_value + ")";
  }
  if (shown > 4) out += ", ... (" + std::to_string(shown) + " keys)";
  return out;
}

}  // namespace

TableSteadyModel::TableSteadyModel(const Parameters& p, const LocalModelOptions& o, ModelNotes& notes)
    : p_(p), o_(o), notes_(notes), pchip_law_(p.surrogate.law == SurrogateLaw::Pchip) {
  path_ = o.table_path.empty() ? default_table_path() : o.table_path;
  try {
    const CachedTable cached = cached_table(path_);  // read once per process (runtime/local/table_cache.h)
    const table::TableData& t = *cached.meta;
    if (!t.complete())
      throw InputError("table " + path_ + ": incomplete, " + std::to_string(t.points_done()) + " of " +
                       std::to_string(t.grid.num_points()) + " points" +
                       (t.shard.empty() ? "" : " (shard " + t.shard + ": `vasotone tables merge` the shards first)"));
    hash_ = t.parameter_hash;
    const std::string run_hash = table::parameter_hash(p);
    if (run_hash != hash_)
      hash_reason_ = "table " + path_ + " was built with other parameters (hash " + hash_ + ", this run " + run_hash +
                     "; " + differing_keys(t.hashed_canonical, table::hashed_canonical(p)) + ")";
    interp_ = cached.steady;
    meta_ = cached.meta;
  } catch (const InputError& e) {
    unusable_ = e.what();
    if (o_.fallback == Fallback::Error || !o_.full_factory)
      throw InputError(unusable_ + (o_.fallback == Fallback::Error ? " (--fallback=error)" : " (and no FE fallback in this build)"));
  }
  if (!unusable_.empty()) notes_.say("unusable", unusable_ + ": using the full FE model for every query");
  if (!hash_reason_.empty()) {
    if (o_.fallback == Fallback::Error || !o_.full_factory)
      throw InputError(hash_reason_ + (o_.fallback == Fallback::Error ? " (--fallback=error)" : " (and no FE fallback in this build)"));
    notes_.say("hash", hash_reason_ + ": using the full FE model for every query");
  }
}

bool TableSteadyModel::usable(const LocalQuery& q, int& v) {
  if (!in_use()) return false;
  std::string kind, reason;
  v = interp_->variant(q.pathology, p_.tone.regulation);
  if (v < 0) {
    kind = "variant";
    reason = std::string("variant ") + to_string(q.pathology) + (p_.tone.regulation ? "" : "/no-regulation") +
             " is not in table " + path_;
  } else if (!(q.no_ratio >= 0) || !interp_->covers_no(q.no_ratio)) {
    kind = "no";
    reason = "N = " + note_number(q.no_ratio) + " outside the table's no_ratio axis [" +
             note_number(interp_->no_axis().front()) + ", " + note_number(interp_->no_axis().back()) + "]";
  } else if (!interp_->covers_pressure(q.mean_pressure)) {
    kind = "pressure";
    reason = "p_mean = " + mmHg_text(q.mean_pressure) + " mmHg outside the table's mean_pressure axis [" +
             mmHg_text(interp_->pressure_axis().front()) + ", " + mmHg_text(interp_->pressure_axis().back()) + "] mmHg";
  } else {
    return true;
  }
  fall_back(kind, reason, ": falling back to the full FE model (said once)");
  return false;
}

void TableSteadyModel::fall_back(const std::string& kind, const std::string& reason, const std::string& consequence) {
  if (o_.fallback == Fallback::Error) throw InputError(reason + " (--fallback=error)");
  if (!o_.full_factory) throw InputError(reason + " (and this vasotone has no FE fallback)");
  notes_.say(kind, reason + consequence);
}

int TableSteadyModel::variant(Pathology pathology) const {
  return in_use() ? interp_->variant(pathology, p_.tone.regulation) : -1;
}

LocalResponse TableSteadyModel::steady(int v, const LocalQuery& q) const {
  return interp_->response(v, q.mean_pressure, q.no_ratio, pchip_law_);
}

ChemistryState TableSteadyModel::steady_state(int v, const LocalQuery& q) const {
  ChemistryState s;
  s.no_ratio = q.no_ratio;
  s.mean_pressure = q.mean_pressure;
  s.pathology = q.pathology;
  double out[TableInterpolator::kQuantities];
  interp_->evaluate(v, q.mean_pressure, q.no_ratio, out);
  s.media.no_ratio = out[TableInterpolator::NoMean];
  s.media.ros_ratio = out[TableInterpolator::RosMean];
  return s;
}

void TableSteadyModel::load_fields() {
  if (fields_loaded_) return;
  fields_loaded_ = true;
  try {
    interp_ = cached_table_with_fields(path_);
  } catch (const InputError& e) {  // a damaged table: an error where the user asked for one
    if (o_.fallback == Fallback::Error) throw InputError(std::string(e.what()) + " (--fallback=error)");
    notes_.say("fields", std::string(e.what()) + ": transient lambda_a from the media-mean NO only");
  }
}

std::string TableSteadyModel::describe() const {
  if (!unusable_.empty()) return "full FE (table unusable: " + unusable_ + ")";
  std::string s = "table " + path_ + " (hash " + hash_ + ", N " + note_number(interp_->no_axis().front()) + ".." +
                  note_number(interp_->no_axis().back()) + ", p_mean " + mmHg_text(interp_->pressure_axis().front()) +
                  ".." + mmHg_text(interp_->pressure_axis().back()) + " mmHg, sweep to " +
                  mmHg_text(interp_->max_sweep_pressure()) + " mmHg, variants";
  for (int v = 0; v < interp_->num_variants(); ++v) s += " " + interp_->variant_info(v).name();
  s += ")";
  if (!hash_reason_.empty()) s += " NOT USED: parameter hash differs";
  return s;
}

}  // namespace vasotone
