// SUNDIALS CVODE (BDF, Newton, dense direct linear solver, analytic Jacobian) for the network ODE.
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common/errors.h"
#include "runtime/global/time_stepper.h"

namespace vasotone {

namespace {
class CvodeStepper : public TimeStepper {
 public:
  CvodeStepper(const Network& net, const Inflow& inflow, double rtol, double atol)
      : net_(net), inflow_(inflow), rtol_(rtol), atol_(atol), n_(net.num_states()), y_(n_), f_(n_), J_(n_, n_) {
    check(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create");
    nv_ = N_VNew_Serial(n_, ctx_);
    mem_ = CVodeCreate(CV_BDF, ctx_);
    A_ = SUNDenseMatrix(n_, n_, ctx_);
    ls_ = SUNLinSol_Dense(nv_, A_, ctx_);
    if (!nv_ || !mem_ || !A_ || !ls_) throw SolverError("CVODE: allocation failed");
  }
  ~CvodeStepper() override {
    if (mem_) CVodeFree(&mem_);
    if (ls_) SUNLinSolFree(ls_);
    if (A_) SUNMatDestroy(A_);
    if (nv_) N_VDestroy(nv_);
    if (ctx_) SUNContext_Free(&ctx_);
  }

  // CVODE's own messages (it prints them to stderr by default) become part of vasotone's SolverError. The
  // signature is SUNDIALS' CVErrHandlerFn, `char* msg` included.
  static void error_cb(int, const char*, const char* function, char* msg,  // NOLINT(readability-non-const-parameter)
                       void* self) {
    static_cast<CvodeStepper*>(self)->last_error_ = std::string(function ? function : "CVODE") + ": " + (msg ? msg : "");
  }

  void start(double t0, const Eigen::VectorXd& y0) override {
    for (int i = 0; i < n_; ++i) NV_Ith_S(nv_, i) = y0[i];
    if (!initialised_) {
      check(CVodeInit(mem_, &CvodeStepper::rhs_cb, t0, nv_), "CVodeInit");
      check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
      check(CVodeSetErrHandlerFn(mem_, &CvodeStepper::error_cb, this), "CVodeSetErrHandlerFn");
      check(CVodeSetLinearSolver(mem_, ls_, A_), "CVodeSetLinearSolver");
      check(CVodeSetJacFn(mem_, &CvodeStepper::jac_cb), "CVodeSetJacFn");
      check(CVodeSetMaxNumSteps(mem_, 1000000), "CVodeSetMaxNumSteps");
      // The inflow switches on and off each beat: never step across more than a fiftieth of a beat.
      check(CVodeSetMaxStep(mem_, inflow_.period() / 50.0), "CVodeSetMaxStep");
      initialised_ = true;
    } else {
      check(CVodeReInit(mem_, t0, nv_), "CVodeReInit");
    }
    check(CVodeSStolerances(mem_, rtol_, atol_), "CVodeSStolerances");
    t_ = t0;
    steps0_ = 0;
  }

  void advance(double t_end, Eigen::VectorXd& y) override {
    static const std::vector<double> none;
    std::vector<Eigen::VectorXd> unused;
    advance_sampled(t_end, none, unused, y);
  }

  // Never step across the inflow's switching times (every half beat): the pulse of Eq. 31 has a jump in its
  // second derivative there, and stopping exactly on it spares the error test its failures. Samples inside a
  // half beat come from CVODE's interpolant (CV_NORMAL), so they do not change the steps.
  void advance_sampled(double t_end, const std::vector<double>& at, std::vector<Eigen::VectorXd>& samples,
                       Eigen::VectorXd& y) override {
    samples.resize(at.size());
    std::size_t next = 0;
    for (; next < at.size() && at[next] <= t_; ++next) read(samples[next]);
    const double half = 0.5 * inflow_.period();
    while (t_ < t_end) {
      const double kink = (std::floor(t_ / half + 1e-9) + 1.0) * half;
      const double target = std::min(t_end, kink);
      check(CVodeSetStopTime(mem_, target), "CVodeSetStopTime");
      for (; next < at.size() && at[next] < target; ++next) {
        solve_to(at[next]);
        read(samples[next]);
      }
      solve_to(target);
      t_ = target;
      for (; next < at.size() && at[next] <= t_; ++next) read(samples[next]);
    }
    for (; next < at.size(); ++next) read(samples[next]);  // at t_end up to round-off
    read(y);
  }

  long steps() const override {
    long int ns = 0;
    CVodeGetNumSteps(mem_, &ns);
    return ns;
  }

 private:
  void solve_to(double tout) {
    double t_reached = t_;
    const int flag = CVode(mem_, tout, nv_, &t_reached, CV_NORMAL);
    if (flag < 0) {
      throw SolverError(
          fmt::format("CVODE failed (flag {}) before t = {:g} s of a {:g} s beat", flag, tout, inflow_.period()) +
          (last_error_.empty() ? std::string() : ": " + last_error_) +
          " (integration.relative_tolerance / absolute_tolerance, or the inflow's period)");
    }
  }
  void read(Eigen::VectorXd& y) const {
    y.resize(n_);
    for (int i = 0; i < n_; ++i) y[i] = NV_Ith_S(nv_, i);
  }
  static void check(int flag, const char* what) {
    if (flag < 0) throw SolverError(std::string("CVODE: ") + what + " failed (flag " + std::to_string(flag) + ")");
  }
  static int rhs_cb(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<CvodeStepper*>(user);
    for (int i = 0; i < self->n_; ++i) self->y_[i] = NV_Ith_S(y, i);
    self->net_.rhs(self->inflow_.flow(t), self->y_, self->f_);
    for (int i = 0; i < self->n_; ++i) NV_Ith_S(ydot, i) = self->f_[i];
    return self->f_.allFinite() ? 0 : 1;  // recoverable: CVODE retries with a smaller step
  }
  static int jac_cb(sunrealtype t, N_Vector y, N_Vector, SUNMatrix Jm, void* user, N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<CvodeStepper*>(user);
    for (int i = 0; i < self->n_; ++i) self->y_[i] = NV_Ith_S(y, i);
    self->net_.jacobian(self->inflow_.flow(t), self->y_, self->J_);
    for (int i = 0; i < self->n_; ++i)
      for (int j = 0; j < self->n_; ++j) SM_ELEMENT_D(Jm, i, j) = self->J_(i, j);
    return 0;
  }

  const Network& net_;
  const Inflow& inflow_;
  double rtol_, atol_;
  std::string last_error_;  // the last message of CVODE's error handler
  int n_;
  Eigen::VectorXd y_, f_;
  Eigen::MatrixXd J_;
  SUNContext ctx_ = nullptr;
  N_Vector nv_ = nullptr;
  void* mem_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  bool initialised_ = false;
  double t_ = 0;
  long steps0_ = 0;
};
}  // namespace

std::unique_ptr<TimeStepper> make_cvode(const Network& net, const Inflow& inflow, double rtol, double atol) {
  return std::make_unique<CvodeStepper>(net, inflow, rtol, atol);
}

}  // namespace vasotone
