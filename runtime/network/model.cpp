#include "runtime/network/model.h"

#include <algorithm>

#include "common/errors.h"

namespace vasotone::network {

namespace {
std::string where(const Element& e) { return "block '" + e.name() + "' (" + e.kind() + ")"; }
}  // namespace

Element& NetworkModel::add(std::unique_ptr<Element> e) {
  VASOTONE_EXPECT(!finalized_);
  if (index_.count(e->name())) throw InputError("block '" + e->name() + "': duplicate name");
  index_[e->name()] = static_cast<int>(elements_.size());
  elements_.push_back(std::move(e));
  return *elements_.back();
}

void NetworkModel::connect(const std::string& up, const std::string& down) { connections_.emplace_back(up, down); }

const Element* NetworkModel::find(const std::string& name) const {
  auto it = index_.find(name);
  return it == index_.end() ? nullptr : elements_[it->second].get();
}

Element* NetworkModel::find(const std::string& name) {
  auto it = index_.find(name);
  return it == index_.end() ? nullptr : elements_[it->second].get();
}

int NetworkModel::variable(const std::string& name) const {
  auto it = variable_index_.find(name);
  return it == variable_index_.end() ? -1 : it->second;
}

void NetworkModel::finalize() {
  VASOTONE_EXPECT(!finalized_);
  const std::size_t n_el = elements_.size();
  std::vector<std::vector<int>> in(n_el), out(n_el);
  nodes_.reserve(connections_.size());
  for (const auto& [up, down] : connections_) {
    auto u = index_.find(up), d = index_.find(down);
    if (u == index_.end() || d == index_.end()) {
      const std::string& missing = u == index_.end() ? up : down;
      const std::string& other = u == index_.end() ? down : up;
      throw InputError("block '" + other + "': connected to '" + missing + "', which is no block of the file");
    }
    if (u->second == d->second) throw InputError("block '" + up + "': connected to itself");
    const int k = static_cast<int>(nodes_.size());
    nodes_.push_back(Node{up + ":" + down, u->second, d->second});
    out[u->second].push_back(k);
    in[d->second].push_back(k);
  }
  for (Node& n : nodes_) {
    n.flow = static_cast<int>(variables_.size());
    variables_.push_back("flow:" + n.name);
    n.pressure = static_cast<int>(variables_.size());
    variables_.push_back("pressure:" + n.name);
  }
  int row = 0;
  std::vector<int> first_internal(n_el);
  for (std::size_t i = 0; i < n_el; ++i) {
    Element& e = *elements_[i];
    const std::string bad = e.check_ends(static_cast<int>(in[i].size()), static_cast<int>(out[i].size()));
    if (!bad.empty()) throw InputError(where(e) + ": " + bad);
    first_internal[i] = static_cast<int>(variables_.size());
    for (const std::string& v : e.internal_names()) variables_.push_back(v + ":" + e.name());
  }
  for (std::size_t i = 0; i < n_el; ++i) {
    std::vector<const Node*> a, b;
    for (int k : in[i]) a.push_back(&nodes_[k]);
    for (int k : out[i]) b.push_back(&nodes_[k]);
    elements_[i]->attach(std::move(a), std::move(b), row, first_internal[i]);
    row += elements_[i]->equations();
    if (elements_[i]->nonlinear()) nonlinear_.push_back(elements_[i].get());
  }
  refuse_lossless_loops();
  // Every block's ends checked, so the rows match the unknowns; kept as a check of the kinds' counts.
  if (row != static_cast<int>(variables_.size()))
    throw InputError("the network has " + std::to_string(row) + " equations for " + std::to_string(variables_.size()) +
                     " unknowns");
  for (std::size_t i = 0; i < variables_.size(); ++i) variable_index_[variables_[i]] = static_cast<int>(i);
  sys_.resize(row);
  // The pattern: every entry any mode, time or iterate writes (a nonlinear element at y = y' = 1).
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(row);
  for (bool steady : {true, false}) {
    steady_ = steady;
    for (auto& e : elements_) e->update_constant(sys_, context(0.0));
    for (auto& e : elements_) e->update_time(sys_, context(0.0));
  }
  for (Element* e : nonlinear_) e->update_solution(sys_, context(0.0), ones, ones);
  sys_.compress();
  sys_.zero();
  finalized_ = true;
  set_mode(false);
}

// Union-find over the nodes joined by lossless links, junctions first, so that the element named is the vessel
// (or branch) that closes the loop.
void NetworkModel::refuse_lossless_loops() const {
  std::vector<int> parent(nodes_.size());
  for (std::size_t k = 0; k < parent.size(); ++k) parent[k] = static_cast<int>(k);
  auto root = [&](int k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  for (bool junctions : {true, false}) {
    for (const auto& e : elements_) {
      if ((e->category() == Category::Junction) != junctions) continue;
      for (const Short& s : e->shorts()) {
        const int a = root(static_cast<int>(s.a - nodes_.data())), b = root(static_cast<int>(s.b - nodes_.data()));
        if (a == b)
          throw InputError(where(*e) + ": key '" + s.key +
                           "': closes a loop of lossless elements (zero resistance, inductance and stenosis), so "
                           "the flows around the loop are undetermined");
        parent[a] = b;
      }
    }
  }
}

std::vector<std::vector<int>> NetworkModel::connected_parts() const {
  // Union-find over the elements, joined by every node's two blocks.
  std::vector<int> parent(elements_.size());
  for (std::size_t k = 0; k < parent.size(); ++k) parent[k] = static_cast<int>(k);
  auto root = [&](int k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  for (const Node& n : nodes_)
    if (n.up >= 0 && n.down >= 0) parent[root(n.up)] = root(n.down);
  std::vector<std::vector<int>> parts;
  std::vector<int> part_of_root(elements_.size(), -1);
  for (int k = 0; k < static_cast<int>(elements_.size()); ++k) {
    int& part = part_of_root[root(k)];
    if (part < 0) {
      part = static_cast<int>(parts.size());
      parts.emplace_back();
    }
    parts[part].push_back(k);
  }
  return parts;
}

std::string unreferenced_pressure_level(const NetworkModel& m) {
  const auto& elements = m.elements();
  const std::vector<std::vector<int>> parts = m.connected_parts();
  for (const auto& part : parts) {
    if (std::any_of(part.begin(), part.end(), [&](int k) { return elements[k]->fixes_pressure_level(); })) continue;
    std::string names;
    for (std::size_t i = 0; i < part.size() && i < 4; ++i) names += (i ? ", '" : "'") + elements[part[i]]->name() + "'";
    if (part.size() > 4) names += " and " + std::to_string(part.size() - 4) + " more blocks";
    return std::string(parts.size() > 1 ? "the part of the network with " : "the network of ") + names +
           " has no pressure reference (no PRESSURE, RESISTANCE, RCR or CORONARY boundary condition): its pressures "
           "are fixed only up to a constant";
  }
  return {};
}

double NetworkModel::largest_windkessel_time_constant() const {
  double tau = 0.0;
  for (const auto& e : elements_) tau = std::max(tau, e->windkessel_time_constant());
  return tau;
}

bool NetworkModel::has_windkessel() const {
  for (const auto& e : elements_)
    if (e->kind() == "RCR") return true;
  return false;
}

void NetworkModel::set_mode(bool steady) {
  steady_ = steady;
  sys_.zero();
  for (auto& e : elements_) e->update_constant(sys_, context(0.0));
  update_time(0.0);
}

void NetworkModel::update_time(double t) {
  for (auto& e : elements_) e->update_time(sys_, context(t));
}

void NetworkModel::update_solution(const Eigen::VectorXd& y, const Eigen::VectorXd& yd) {
  for (Element* e : nonlinear_) e->update_solution(sys_, context(0.0), y, yd);
}

void NetworkModel::initialise(const State& s, bool after_steady_start) {
  const Context c{0.0, after_steady_start, period_};
  for (auto& e : elements_) e->initialise(c, s.y, s.yd);
}

}  // namespace vasotone::network
