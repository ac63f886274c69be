// A study's global model on a network file (runtime/global/file_network.h): the file read with its active vessels as
// ActiveVessel elements, its inflow at the heart rate, and the periodic beat on the element engine.
#include "runtime/global/file_network.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include "common/errors.h"
#include "common/input_file.h"
#include "common/newton.h"
#include "common/sparse_direct.h"
#include "common/text.h"
#include "runtime/global/network.h"
#include "runtime/network/active_vessel.h"
#include "runtime/network/factory.h"
#include "runtime/network/generalized_alpha.h"
#include "runtime/network/json_reader.h"
#include "runtime/network/klu_solver.h"
#include "runtime/network/radau_iia.h"
#include "runtime/global/periodic.h"
#include "runtime/global/anderson_mixer.h"

namespace vasotone {

namespace nw = network;
namespace nl = nonlinear;

const char* file_network_integrator(IntegrationMethod method) {
  if (method == IntegrationMethod::RadauIIA) return "radau-iia";
  return method == IntegrationMethod::BackwardEuler ? "backward-euler" : "generalized-alpha";
}

FileInflow::FileInflow(std::vector<nw::TimeSeries> flows, double flow_unit, double period0, double time_scale,
                       double amplitude)
    : flows_(std::move(flows)), u_q_(flow_unit), period0_(period0), k_(time_scale), a_(amplitude) {}

double FileInflow::flow(double t) const {
  double q = 0.0;
  for (const auto& f : flows_) q += f.at(t / k_);
  return a_ * q * u_q_;
}

struct FileNetwork::Built {
  nw::NetworkFile file;
  std::vector<nw::ActiveVessel*> active;  // FileNetwork::active_ order
  std::vector<double> lengths;            // their lengths (m): length_cm, else the file's vessel_length
  double k = 1.0, a = 1.0;
  // Radau IIA on this model, kept across periodic solves with its factorisations (one per step size: the output
  // step and the pieces split at the inflow's kinks, which recur every beat); remade when the step changes.
  std::unique_ptr<nw::RadauIIA> radau;
};

namespace {

// The file's text at time scale k and flow scale a: every boundary condition's `t` and the cardiac period times k,
// the FLOW values times a (the text itself when both are 1).
std::string scaled_text(const std::string& text, double k, double a) {
  if (k == 1.0 && a == 1.0) return text;
  nlohmann::json root = nlohmann::json::parse(text);  // read_network_text parsed it before: valid
  auto scale = [](nlohmann::json& v, double s) {
    if (v.is_array()) {
      for (auto& x : v) x = x.get<double>() * s;
    } else if (v.is_number()) {
      v = v.get<double>() * s;
    }
  };
  for (auto& bc : root["boundary_conditions"]) {
    auto& values = bc["bc_values"];
    if (values.contains("t")) scale(values["t"], k);
    if (bc["bc_type"] == "FLOW" && values.contains("Q")) scale(values["Q"], a);
  }
  auto& sp = root["simulation_parameters"];
  if (sp.contains("cardiac_period")) scale(sp["cardiac_period"], k);
  return root.dump();
}

// The pressures of the state (node pressures and the elements' internal unknowns): what the periodic test checks.
std::vector<int> pressure_entries(const nw::NetworkModel& m) {
  std::vector<int> out;
  for (const auto& n : m.nodes()) out.push_back(n.pressure);
  for (int i = 2 * static_cast<int>(m.nodes().size()); i < m.size(); ++i) out.push_back(i);
  return out;
}

Eigen::VectorXd stack_state(const nw::State& s) {
  Eigen::VectorXd x(2 * s.y.size());
  x << s.y, s.yd;
  return x;
}

nw::State unstack_state(const Eigen::VectorXd& x) {
  const Eigen::Index n = x.size() / 2;
  return nw::State{x.head(n), x.tail(n)};
}

// Newton problems on the DAE: the steady state r(y, 0) = 0 (steady mode) and one backward Euler step
// r(y, (y - y_n)/dt) = 0, with J = F + D_y + (E + D_yd)/dt (1/dt = 0 for the steady state).
struct DaeNewtonProblem {
  explicit DaeNewtonProblem(nw::NetworkModel& model) : m(model) {}
  nw::NetworkModel& m;
  const Eigen::VectorXd* y_n = nullptr;  // null: the steady state
  double dt = 0.0;
  Eigen::VectorXd yd, r;
  nw::DaeSystem::Matrix J;
  nl::SparseDirect<nw::KluSolver> lu;
  void derivative(const Eigen::VectorXd& y) {
    if (y_n)
      yd = (y - *y_n) / dt;
    else
      yd.setZero(y.size());
  }
  bool residual(const Eigen::VectorXd& y, Eigen::VectorXd& F) {
    derivative(y);
    m.update_solution(y, yd);
    m.system().residual(y, yd, F);
    return true;
  }
  bool update_jacobian(const Eigen::VectorXd& y) {
    derivative(y);
    m.update_solution(y, yd);  // at y (a line search may have evaluated elsewhere last)
    m.system().jacobian(y_n ? 1.0 / dt : 0.0, 1.0, J);
    return lu.factorize(J);
  }
  void solve(const Eigen::VectorXd& F, Eigen::VectorXd& dx) {
    r = -F;
    if (!lu.solve(r, dx)) dx.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  double norm(const Eigen::VectorXd& v) const { return v.lpNorm<Eigen::Infinity>(); }
};

// The steady state under the time series' means (the steady mode's rows), from zero: Newton, and Newton with an
// Armijo search on |r| where plain Newton does not converge in 25 iterations.
nw::State dae_steady_state(nw::NetworkModel& m) {
  m.set_mode(true);
  m.update_time(0.0);
  DaeNewtonProblem p(m);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(m.size());
  nl::NewtonSolver<nl::FiniteBacktracking, nl::EveryIteration, nl::RelativeIncrement> plain({25}, {30}, {}, {1e-12});
  if (!plain.solve(p, y).converged()) {
    y.setZero();
    nl::NewtonSolver<nl::ArmijoBacktracking, nl::EveryIteration, nl::RelativeIncrement> searched({100}, {}, {},
                                                                                                 {1e-12});
    const nl::Result r = searched.solve(p, y);
    if (!r.converged()) throw SolverError("network file: the steady state did not converge: " + r.message());
  }
  nw::State s{y, Eigen::VectorXd::Zero(m.size())};
  m.initialise(s, true);
  m.set_mode(false);
  return s;
}

// The sample times of one beat after its start (runtime/global/periodic.cpp): T k / n, k = 1 .. n, the last one T.
std::vector<double> file_beat_sample_times(double T, int n) {
  std::vector<double> at(static_cast<std::size_t>(n));
  for (int k = 1; k <= n; ++k) at[static_cast<std::size_t>(k - 1)] = T * k / n;
  at.back() = T;
  return at;
}

// Radau IIA output intervals per beat: radau_steps_per_beat rounded up to a multiple of samples_per_beat, so that
// every sample is a step end (the steps are split further at the inflow's kinks, runtime/network/radau_iia.h).
int radau_intervals_per_beat(const IntegrationParams& ip) {
  const int per_sample = (ip.radau_steps_per_beat + ip.samples_per_beat - 1) / ip.samples_per_beat;
  return std::max(1, per_sample) * ip.samples_per_beat;
}

// One beat of the file's model from a state (y, y'), sampled: backward Euler on the DAE (its steps aligned with
// the samples, as runtime/global/backward_euler.cpp), Radau IIA (every sample a step end) or generalized-alpha
// with fixed steps (samples interpolated).
class BeatRunner {
 public:
  // radau: the model's Radau IIA integrator at the step T / radau_intervals_per_beat(ip) when integration.method
  // is radau-iia (FileNetwork::Built::radau), else null.
  BeatRunner(nw::NetworkModel& m, const std::vector<nw::ActiveVessel*>& active, const nw::SimulationParameters& sim,
             const IntegrationParams& ip, double T, double u_p, double u_q, nw::RadauIIA* radau)
      : m_(m), active_(active), T_(T), u_p_(u_p), u_q_(u_q), at_(file_beat_sample_times(T, ip.samples_per_beat)),
        backward_euler_(ip.method == IntegrationMethod::BackwardEuler), dt_nominal_(T / ip.steps_per_beat), be_(m),
        radau_(radau), radau_steps_before_(radau ? radau->steps() : 0) {
    if (radau_) {
      radau_intervals_ = radau_intervals_per_beat(ip);
    } else if (!backward_euler_) {
      ga_ = std::make_unique<nw::GeneralizedAlpha>(m, dt_nominal_, sim.rho_infty, sim.absolute_tolerance,
                                                   sim.max_nonlinear_iterations, false);
    }
    m_.set_mode(false);
  }

  // The end state of a beat from x; samples at 0 and at at_ (SI sample vectors) when `samples` is given.
  Eigen::VectorXd beat(const Eigen::VectorXd& x, std::vector<Eigen::VectorXd>* samples) {
    nw::State s = unstack_state(x);
    if (samples) {
      samples->clear();
      samples->push_back(sample(s.y));
    }
    if (radau_) return stack_state(radau_beat(s, samples));
    return stack_state(backward_euler_ ? be_beat(s, samples) : ga_beat(s, samples));
  }
  long steps() const { return steps_ + (ga_ ? ga_->steps() : 0) + (radau_ ? radau_->steps() - radau_steps_before_ : 0); }

 private:
  Eigen::VectorXd sample(const Eigen::VectorXd& y) const {
    Eigen::VectorXd v(FileNetwork::kSampleValues * static_cast<int>(active_.size()));
    for (std::size_t i = 0; i < active_.size(); ++i) {
      const nw::Node &a = *active_[i]->inlets()[0], &b = *active_[i]->outlets()[0];
      v.segment(static_cast<Eigen::Index>(FileNetwork::kSampleValues * i), FileNetwork::kSampleValues)
          << y[a.pressure] * u_p_,
          y[b.pressure] * u_p_, y[a.flow] * u_q_, y[b.flow] * u_q_;
    }
    return v;
  }

  nw::State be_beat(nw::State s, std::vector<Eigen::VectorXd>* samples) {
    double t = 0.0;
    for (double t_end : at_) {
      const long n = std::max(1L, std::lround((t_end - t) / dt_nominal_));
      const double dt = (t_end - t) / static_cast<double>(n);
      for (long k = 0; k < n; ++k) {
        const double t1 = (k + 1 == n) ? t_end : t + dt;
        s = be_step(s, t1, dt);
        t = t1;
      }
      if (samples) samples->push_back(sample(s.y));
    }
    return s;
  }

  nw::State be_step(const nw::State& old, double t1, double dt) {
    m_.update_time(t1);
    be_.y_n = &old.y;
    be_.dt = dt;
    Eigen::VectorXd y = old.y;
    const nl::Result r = be_newton_.solve(be_, y);
    if (!r.converged() || !y.allFinite())
      throw SolverError("network file: backward Euler did not converge at t = " + std::to_string(t1) + " s (" +
                        r.message() + ")");
    ++steps_;
    return nw::State{y, (y - old.y) / dt};
  }

  // One output interval from t. A step whose simplified Newton does not converge (measured: 8 active vessels of
  // systemic-77 on the aorta's preset at 120 bpm, max |r| 3.2 after 30 iterations at h = T/100) is retaken as 4,
  // then 16 equal steps (not split at the kinks inside: order 1 at a kink, for that interval only); the error of
  // the interval as one is reported if those fail too.
  nw::State radau_interval(const nw::State& s, double t) {
    try {
      return radau_->advance(s, t);
    } catch (const SolverError&) {
    }
    for (int m : {4, 16}) {
      try {
        nw::State x = s;
        const double h = radau_->dt() / m;
        for (int k = 0; k < m; ++k) x = radau_->step(x, t + h * k, h);
        ++radau_retries_;
        return x;
      } catch (const SolverError&) {
      }
    }
    return radau_->advance(s, t);
  }

  nw::State radau_beat(nw::State s, std::vector<Eigen::VectorXd>* samples) {
    const int per_sample = radau_intervals_ / static_cast<int>(at_.size());
    const double dt = radau_->dt();
    for (int j = 0; j < radau_intervals_; ++j) {
      s = radau_interval(s, dt * static_cast<double>(j));
      if (samples && (j + 1) % per_sample == 0) samples->push_back(sample(s.y));
    }
    return s;
  }

  nw::State ga_beat(nw::State s, std::vector<Eigen::VectorXd>* samples) {
    const double dt = ga_->dt();
    const long n = std::lround(T_ / dt);
    std::size_t next = 0;
    for (long j = 0; j < n; ++j) {
      const nw::State old = s;
      s = ga_->step(old, dt * static_cast<double>(j));
      const double t0 = dt * static_cast<double>(j), t1 = (j + 1 == n) ? T_ : t0 + dt;
      while (samples && next < at_.size() && at_[next] <= t1 * (1 + 1e-12)) {
        const double w = std::min(1.0, std::max(0.0, (at_[next] - t0) / (t1 - t0)));
        samples->push_back(sample((1 - w) * old.y + w * s.y));
        ++next;
      }
    }
    return s;
  }

  nw::NetworkModel& m_;
  const std::vector<nw::ActiveVessel*>& active_;
  double T_, u_p_, u_q_;
  std::vector<double> at_;
  bool backward_euler_;
  double dt_nominal_;
  DaeNewtonProblem be_;
  // Newton proper on every step, converged at |dy| <= 1e-12 (1 + |y|) (backward Euler on the TOML networks: the same
  // test with a simplified Newton).
  nl::NewtonSolver<nl::FullStep, nl::EveryIteration, nl::RelativeIncrement> be_newton_{{30}, {}, {}, {1e-12}};
  std::unique_ptr<nw::GeneralizedAlpha> ga_;
  nw::RadauIIA* radau_;
  long radau_steps_before_;
  int radau_intervals_ = 0;
  long radau_retries_ = 0;  // intervals retaken in smaller steps
  long steps_ = 0;
};

// A study solves one network's periodic states: a file of several unconnected networks, or one without a pressure
// reference, is an input error named before anything runs (probe 2026-12-25, D11: "singular Jacobian", exit 1).
void refuse_unsolvable_topology(const nw::NetworkModel& m, const std::string& path) {
  const auto parts = m.connected_parts();
  if (parts.size() > 1) {
    const auto& e = m.elements();
    throw InputError(
        fmt::format("network.file '{}': the file holds {} unconnected networks ('{}' is not connected to "
                    "'{}'); a study's network is one",
                    path, parts.size(), e[parts[1].front()]->name(), e[parts[0].front()]->name()));
  }
  if (const std::string why = nw::unreferenced_pressure_level(m); !why.empty())
    throw InputError("network.file '" + path + "': " + why + ", which the study's periodic states do not determine");
}
}  // namespace

FileNetwork::FileNetwork(const Parameters& p)
    : path_(p.network.file), viscosity_(p.blood.viscosity), u_p_(p.network.file_pressure_unit()),
      u_q_(p.network.file_flow_unit()), u_l_(p.network.file_length_unit()) {
  text_ = read_bounded_file(path_, "network.file", nw::kMaxFileBytes);
  for (const auto& [name, seg] : p.network.segments) {
    active_.push_back(name);
    length_.push_back(seg.length);
    length_given_.push_back(seg.length_given);
  }
  built_ = build(1.0, 1.0);
  length_ = built_->lengths;
  const nw::NetworkModel& m = *built_->file.model;
  period0_ = m.period();
  for (const auto& e : m.elements())
    if (e->kind() == "FLOW") inflows_.push_back(*e->series().front());
  if (inflows_.empty())
    throw InputError("network.file '" + path_ +
                     "': the file has no FLOW boundary condition (the heart-rate schedule scales the file's inflow)");
  refuse_unsolvable_topology(m, path_);
}

FileNetwork::~FileNetwork() = default;

std::unique_ptr<FileNetwork::Built> FileNetwork::build(double k, double a) const {
  auto b = std::make_unique<Built>();
  b->k = k;
  b->a = a;
  std::map<std::string, std::size_t> wanted;
  for (std::size_t i = 0; i < active_.size(); ++i) wanted[active_[i]] = i;
  std::vector<bool> found(active_.size(), false);
  b->lengths = length_;
  const nw::BlockMaker maker = [&](nw::BlockValues& v) -> std::unique_ptr<nw::Element> {
    const auto it = wanted.find(v.block());
    if (it == wanted.end()) return nullptr;
    const std::string key = "network.segments." + v.block();
    if (v.kind() != "BloodVessel" && v.kind() != "BloodVesselCRL")
      throw InputError(key + ": block '" + v.block() + "' is of type " + v.kind() +
                       "; only a vessel of type BloodVessel or BloodVesselCRL can be active");
    (void)v.scalar("R_poiseuille", nw::Sign::NonNegative);  // replaced by R(p), C(p)
    (void)v.scalar("C", 0.0, nw::Sign::NonNegative);
    double& length = b->lengths[it->second];
    if (!length_given_[it->second] && v.vessel_length()) {  // the file's own length unless length_cm is given
      if (!(*v.vessel_length() > 0))
        throw InputError(key + ": the file's vessel_length of '" + v.block() + "' is " +
                         text::short_number(*v.vessel_length()) + ", not a length; give length_cm");
      length = *v.vessel_length() * u_l_;
    }
    std::map<std::string, nw::BlockValue> values = {{"length_m", {{length}}},
                                                    {"viscosity_Pa_s", {{viscosity_}}},
                                                    {"L", {{v.scalar("L", 0.0, nw::Sign::NonNegative)}}},
                                                    {"stenosis_coefficient", {{v.scalar("stenosis_coefficient", 0.0)}}},
                                                    {"pressure_unit_Pa", {{u_p_}}},
                                                    {"flow_unit_m3_per_s", {{u_q_}}}};
    nw::BlockValues av(v.block(), "ActiveVessel", std::move(values));
    found[it->second] = true;
    return nw::make_element(av);
  };
  b->file = nw::read_network_text(scaled_text(text_, k, a), "network.file '" + path_ + "'", maker);
  for (std::size_t i = 0; i < active_.size(); ++i) {
    const std::string key = "network.segments." + active_[i];
    if (!found[i]) {
      const nw::Element* e = b->file.model->find(active_[i]);
      throw InputError(key + ": " + path_ + " has no vessel named '" + active_[i] + "'" +
                       (e ? " (it is a block of type " + e->kind() + ")" : ""));
    }
    for (const auto& e : b->file.model->elements())
      if (e->name() == active_[i]) b->active.push_back(dynamic_cast<nw::ActiveVessel*>(e.get()));
  }
  return b;
}

FileNetwork::Built& FileNetwork::model_for(double k, double a) const {
  if (!built_ || built_->k != k || built_->a != a) built_ = build(k, a);
  return *built_;
}

std::unique_ptr<FileInflow> FileNetwork::inflow_at(double f, const HeartParams& heart) const {
  const double f0 = 1.0 / period0_, k = f0 / f;
  // The mean flow follows the stroke volume: V(f) f / (V_0 f_0), V(f) = V_0 (stroke volume held) or V_0 f_h / f.
  const double a = heart.held_constant == HeldConstant::StrokeVolume ? f / f0 : heart.rate / f0;
  return std::make_unique<FileInflow>(inflows_, u_q_, period0_, k, a);
}

PeriodicSolution FileNetwork::solve_periodic(const Network& net, const Inflow& inflow, const IntegrationParams& ip,
                                             const Eigen::VectorXd& y0) const {
  const auto* fi = dynamic_cast<const FileInflow*>(&inflow);
  if (!fi) throw InternalError("FileNetwork::solve_periodic: the inflow is not the file's (FileNetwork::inflow_at)");
  net.require_laws();
  const std::lock_guard<std::mutex> lock(mutex_);
  Built& b = model_for(fi->time_scale(), fi->amplitude());
  nw::NetworkModel& m = *b.file.model;
  for (std::size_t i = 0; i < b.active.size(); ++i) b.active[i]->set_law(net.surrogate(static_cast<int>(i)));
  PeriodicSolution sol;
  const double T = m.period();
  sol.period = T;
  Eigen::VectorXd x = y0.size() == 2 * m.size() ? y0 : stack_state(dae_steady_state(m));
  if (ip.method == IntegrationMethod::RadauIIA) {
    const double dt = T / radau_intervals_per_beat(ip);
    if (!b.radau || b.radau->dt() != dt)
      b.radau = std::make_unique<nw::RadauIIA>(m, dt, b.file.simulation.absolute_tolerance,
                                               b.file.simulation.max_nonlinear_iterations);
  }
  BeatRunner runner(m, b.active, b.file.simulation, ip, T, u_p_, u_q_,
                    ip.method == IntegrationMethod::RadauIIA ? b.radau.get() : nullptr);
  const std::vector<int> pressures = pressure_entries(m);
  AndersonMixer mixer(5);
  std::vector<Eigen::VectorXd> samples;
  Eigen::VectorXd phi;
  for (int beats = 1;; ++beats) {
    phi = runner.beat(x, &samples);
    double change = 0.0, scale = units::mmHg / u_p_;
    for (int i : pressures) {
      change = std::max(change, std::abs(phi[i] - x[i]));
      scale = std::max(scale, std::abs(phi[i]));
    }
    if (!phi.allFinite())
      throw SolverError("periodic steady state: non-finite state after beat " + std::to_string(beats));
    sol.periodic_change = change / scale;
    sol.beats_to_periodic = beats;
    if (sol.periodic_change < ip.periodic_tolerance) break;
    if (beats >= ip.max_beats) {
      throw SolverError(
          fmt::format("periodic steady state not reached after {} beats (cycle-to-cycle change {:.3g} > "
                      "integration.periodic_tolerance {:.3g})",
                      beats, sol.periodic_change, ip.periodic_tolerance));
    }
    x = ip.periodic_acceleration == PeriodicAcceleration::Anderson ? mixer.next(x, phi, phi - x) : phi;
  }
  sol.y_start = phi;
  samples.front() = samples.back();  // the periodic orbit's state at t = 0 is its end state (runtime/global/periodic.cpp)
  sol.y = samples;
  Eigen::VectorXd end = phi;
  for (int beat = 1; beat < ip.physical_beats; ++beat) {
    end = runner.beat(end, &samples);
    sol.y.insert(sol.y.end(), samples.begin() + 1, samples.end());
  }
  sol.f.assign(sol.y.size(), Eigen::VectorXd());
  const int n = ip.physical_beats * ip.samples_per_beat;
  sol.t.resize(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) sol.t[static_cast<std::size_t>(k)] = T * k / ip.samples_per_beat;
  sol.steps = runner.steps();
  return sol;
}

}  // namespace vasotone
