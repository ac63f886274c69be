#pragma once
// Bracketing root finders for scalar equations, the one module (issue 28 item 6): bisection and Illinois regula
// falsi. Each caller's stop rule is an explicit parameter, so every caller keeps the iteration it had when each
// wrote its own loop (the same trial points, the same stop, the same answer):
//   bisect(lo, hi, on_lo_side, stop)   halves [lo, hi]: mid replaces lo where on_lo_side(mid), else hi;
//                                      BisectionStop: a number of halvings and an optional width test
//   illinois(f, a, b, fa, fb, stop)    regula falsi with the retained end's value halved (Illinois); the two rules
//                                      in use differ in when they stop and in how they guard the secant point, so
//                                      IllinoisStop names both (IllinoisRule) rather than unify them
// The caller checks the bracket (the signs at the ends) and chooses what to answer outside it: that differs by
// caller (the nearer end, a fallback) and stays with it. Users: runtime/local/local_model_table.cpp (the media
// mean NO and the lambda_a mean inversions), runtime/local/reduced_transient_model.cpp (the lambda_a mean
// inversion and the configuration's N), offline/tables/surrogate_grid.cpp (the kinks between surrogate branches).
// Tests: tests/common/bracketing_test.cpp.
#include <cmath>

namespace vasotone::bracketing {

struct Bracket {
  double lo, hi;
  double mid() const { return 0.5 * (lo + hi); }
};

// When bisection stops: after max_iterations halvings, or earlier once the bracket is no wider than the width
// rule says (checked before each halving).
struct BisectionStop {
  enum class Width {
    None,      // the halvings only (the kink search: a fixed fraction of the node spacing)
    Absolute,  // hi - lo <= tolerance
    Relative,  // hi - lo <= tolerance (1 + |hi|)
  };
  int max_iterations;
  Width width = Width::None;
  double tolerance = 0.0;
  bool wide(double lo, double hi) const {
    switch (width) {
      case Width::Absolute:
        return hi - lo > tolerance;
      case Width::Relative:
        return hi - lo > tolerance * (1 + std::abs(hi));
      case Width::None:
        break;
    }
    return true;
  }
};

// Bisection of [lo, hi]: mid = (lo + hi) / 2 replaces lo where on_lo_side(mid), else hi. on_lo_side may record
// what it computed at mid (the kink search keeps the last point on one side). Returns the final bracket.
template <class OnLoSide>
Bracket bisect(double lo, double hi, OnLoSide&& on_lo_side, const BisectionStop& stop) {
  for (int it = 0; it < stop.max_iterations && stop.wide(lo, hi); ++it) {
    const double mid = 0.5 * (lo + hi);
    (on_lo_side(mid) ? lo : hi) = mid;
  }
  return {lo, hi};
}

// The two Illinois rules in use. c = (a f(b) - b f(a)) / (f(b) - f(a)) is the secant point of the current ends.
enum class IllinoisRule {
  // A sign change of any orientation (f(a) f(b) < 0). Per iteration: c, f(c); return c if f(c) == 0 or the
  // bracket before the update is narrower than width (1 + |c|); c replaces the end whose f has the sign of f(c)
  // (f(c) f(b) > 0: b); after the update, return c if |f(c)| < residual. The secant point is not guarded.
  // (The table's lambda_a mean inversion.)
  ScaledWidthThenResidual,
  // An increasing f with f(a) < 0 < f(b). Before each iteration: go on only while b - a > width. Per iteration: c,
  // replaced by the midpoint if it is not strictly inside (a, b); f(c); return c if |f(c)| <= residual; c replaces
  // b if f(c) > 0, else a. (The reduced transient model's configuration N.)
  WidthOrResidual,
};
struct IllinoisStop {
  IllinoisRule rule;
  int max_iterations = 100;
  double width = 0.0;
  double residual = 0.0;
};

// Illinois regula falsi on [a, b] with fa = f(a), fb = f(b) of opposite signs: the end kept twice in a row has its
// value halved. Returns the point the rule stops at, or the midpoint of the last bracket after max_iterations.
template <class F>
double illinois(F&& f, double a, double b, double fa, double fb, const IllinoisStop& stop) {
  const bool by_width = stop.rule == IllinoisRule::WidthOrResidual;
  int side = 0;  // -1: b was replaced last, +1: a was
  for (int it = 0; it < stop.max_iterations && (!by_width || b - a > stop.width); ++it) {
    double c = (a * fb - b * fa) / (fb - fa);
    if (by_width && !(c > a && c < b)) c = 0.5 * (a + b);
    const double fc = f(c);
    if (by_width) {
      if (std::abs(fc) <= stop.residual) return c;
    } else if (fc == 0 || std::abs(b - a) < stop.width * (1 + std::abs(c))) {
      return c;
    }
    if (by_width ? fc > 0 : fc * fb > 0) {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;  // b replaced twice: halve the value kept at a (Illinois)
      side = -1;
    } else {
      a = c;
      fa = fc;
      if (side == +1) fb *= 0.5;
      side = +1;
    }
    if (!by_width && std::abs(fc) < stop.residual) return c;
  }
  return 0.5 * (a + b);
}

}  // namespace vasotone::bracketing
