#include "runtime/output/output_expression.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "common/errors.h"
#include "common/input_file.h"
#include "common/units.h"
#include "runtime/output/columns.h"

namespace vasotone {

namespace {

struct Column {
  const char* name;
  const char* unit;
  double scale;                // SI -> column unit
  double (*value)(const SegmentStep&);  // nullptr: heart_rate of the step
};
// The slow.csv columns (runtime/output/columns.h) and the heart rate.
const std::vector<Column>& columns() {
  static const std::vector<Column> all = [] {
    std::vector<Column> v;
    for (const SlowColumn& c : kSlowColumns) v.push_back({c.key, c.unit, c.scale, c.value});
    v.push_back({"heart_rate_bpm", "bpm", 1 / units::bpm, nullptr});
    return v;
  }();
  return all;
}

}  // namespace

struct OutputExpression::Node {
  enum class Op { Number, TauB, Add, Sub, Mul, Div, Neg, At, Initial, Final, Min, Max, Mean } op = Op::Number;
  double value = 0;       // Number; At: time in s
  int column = -1;        // series
  std::string segment;    // "" = first active
  std::unique_ptr<Node> lhs, rhs;
  int depth = 1;  // of the tree below (evaluation and destruction recurse this deep)
};

namespace {

using Node = OutputExpression::Node;
using Op = Node::Op;

// The grammar recurses per nesting level and the tree is evaluated recursively: both are bounded (10^5
// nested parentheses or 10^6 terms used to overflow the stack).
constexpr std::size_t kMaxExpressionChars = 4096;
constexpr int kMaxExpressionDepth = 100;

class Parser {
 public:
  Parser(const std::string& s, const std::string& where, double duration) : s_(s), where_(where), duration_(duration) {}
  std::unique_ptr<Node> parse() {
    if (s_.size() > kMaxExpressionChars)
      throw InputError(where_ + ": the expression has " + std::to_string(s_.size()) + " characters, more than " +
                       std::to_string(kMaxExpressionChars));
    auto n = expr();
    skip();
    if (i_ != s_.size()) fail("unexpected '" + s_.substr(i_, 1) + "'");
    return n;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    const std::size_t from = i_ > 30 ? i_ - 30 : 0;
    throw InputError(where_ + ": " + what + " at character " + std::to_string(i_ + 1) + " of \"" +
                     (from > 0 ? "..." : "") + sanitised_excerpt(s_.substr(from), 60) + "\"");
  }
  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool eat(char c) {
    skip();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!eat(c)) fail(std::string("expected '") + c + "'");
  }
  std::string name() {
    skip();
    const std::size_t b = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) ++i_;
    return s_.substr(b, i_ - b);
  }
  double number() {
    skip();
    const char* b = s_.c_str() + i_;
    char* e = nullptr;
    const double v = std::strtod(b, &e);
    if (e == b || !std::isfinite(v)) fail("expected a number");
    i_ += static_cast<std::size_t>(e - b);
    return v;
  }
  std::unique_ptr<Node> binary(Op op, std::unique_ptr<Node> a, std::unique_ptr<Node> b) const {
    auto n = std::make_unique<Node>();
    n->op = op;
    n->depth = 1 + std::max(a ? a->depth : 0, b ? b->depth : 0);
    if (n->depth > kMaxExpressionDepth) too_deep();
    n->lhs = std::move(a);
    n->rhs = std::move(b);
    return n;
  }
  [[noreturn]] void too_deep() const {
    fail("nested deeper than " + std::to_string(kMaxExpressionDepth) +
         " levels (parentheses, signs, or a chain of + - * / terms)");
  }
  // Counts the parser's own recursion (parentheses and signs) before the tree exists.
  struct Level {
    Parser& p;
    explicit Level(Parser& parser) : p(parser) {
      if (++p.level_ > kMaxExpressionDepth) p.too_deep();
    }
    ~Level() { --p.level_; }
  };
  std::unique_ptr<Node> expr() {
    auto n = term();
    for (;;) {
      if (eat('+')) n = binary(Op::Add, std::move(n), term());
      else if (eat('-')) n = binary(Op::Sub, std::move(n), term());
      else return n;
    }
  }
  std::unique_ptr<Node> term() {
    auto n = unary();
    for (;;) {
      if (eat('*')) n = binary(Op::Mul, std::move(n), unary());
      else if (eat('/')) n = binary(Op::Div, std::move(n), unary());
      else return n;
    }
  }
  std::unique_ptr<Node> unary() {
    const Level level(*this);
    if (eat('-')) return binary(Op::Neg, unary(), nullptr);
    return primary();
  }
  void series(Node& n) {
    const std::size_t at = i_;
    const std::string c = name();
    for (int k = 0; k < static_cast<int>(columns().size()); ++k)
      if (c == columns()[k].name) n.column = k;
    if (n.column < 0) {
      i_ = at;
      fail("unknown quantity '" + sanitised_excerpt(c) + "' (one of the slow.csv columns, docs/sensitivity.md)");
    }
    if (eat('.')) n.segment = name();
  }
  std::unique_ptr<Node> primary() {
    skip();
    if (eat('(')) {
      auto n = expr();
      expect(')');
      return n;
    }
    auto n = std::make_unique<Node>();
    if (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.')) {
      n->value = number();
      return n;
    }
    const std::size_t at = i_;
    const std::string f = name();
    if (f == "tau_b_Pa") {
      n->op = Op::TauB;
      if (eat('.')) n->segment = name();
      return n;
    }
    static const std::pair<const char*, Op> kFuncs[] = {{"at", Op::At},   {"initial", Op::Initial}, {"final", Op::Final},
                                                        {"min", Op::Min}, {"max", Op::Max},         {"mean", Op::Mean}};
    n->op = Op::Number;
    for (const auto& [fname, op] : kFuncs)
      if (f == fname) n->op = op;
    if (n->op == Op::Number) {
      i_ = at;
      fail(f.empty() ? "expected a number, tau_b_Pa, a function or '('"
                     : "unknown function or name '" + sanitised_excerpt(f) + "'");
    }
    expect('(');
    series(*n);
    if (n->op == Op::At) {
      expect(',');
      const double t = number();
      const std::string u = name();
      if (u != "min" && u != "s") fail("at(): the time needs a unit, min or s");
      n->value = u == "min" ? t * units::minute : t;
      if (n->value < 0 || n->value > duration_ * (1 + 1e-12) + 1e-9) fail("at(): time outside the scenario (0 .. duration)");
    }
    expect(')');
    return n;
  }
  const std::string& s_;
  std::string where_;
  double duration_;
  std::size_t i_ = 0;
  int level_ = 0;
};

int segment_index(const ScenarioResult& r, const std::string& name) {
  if (name.empty()) return 0;
  for (std::size_t i = 0; i < r.active.size(); ++i)
    if (r.active[i] == name) return static_cast<int>(i);
  throw SolverError("output: '" + name + "' is not an active segment of scenario '" + r.name + "'");
}

double series_value(const ScenarioResult& r, const Node& n, std::size_t k, int seg) {
  const Column& c = columns()[n.column];
  const SlowStep& s = r.steps[k];
  if (!c.value) return s.heart_rate * c.scale;
  if (seg >= static_cast<int>(s.segments.size())) throw SolverError("output: step without segment data");
  return c.value(s.segments[static_cast<std::size_t>(seg)]) * c.scale;
}

double aggregate(const ScenarioResult& r, const Node& n) {
  const int seg = segment_index(r, n.segment);
  const std::size_t m = r.steps.size();
  if (n.op == Op::Initial) return series_value(r, n, 0, seg);
  if (n.op == Op::Final) return series_value(r, n, m - 1, seg);
  if (n.op == Op::At) {
    if (n.value <= r.steps.front().t) return series_value(r, n, 0, seg);
    for (std::size_t k = 1; k < m; ++k)
      if (n.value <= r.steps[k].t) {
        const double t0 = r.steps[k - 1].t, t1 = r.steps[k].t, w = (n.value - t0) / (t1 - t0);
        return (1 - w) * series_value(r, n, k - 1, seg) + w * series_value(r, n, k, seg);
      }
    return series_value(r, n, m - 1, seg);
  }
  double lo = series_value(r, n, 0, seg), hi = lo, integral = 0;
  for (std::size_t k = 1; k < m; ++k) {
    const double v = series_value(r, n, k, seg);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    integral += 0.5 * (v + series_value(r, n, k - 1, seg)) * (r.steps[k].t - r.steps[k - 1].t);
  }
  if (n.op == Op::Min) return lo;
  if (n.op == Op::Max) return hi;
  const double span = r.steps.back().t - r.steps.front().t;
  return span > 0 ? integral / span : lo;
}

double eval(const ScenarioResult& r, const Node& n) {
  switch (n.op) {
    case Op::Number: return n.value;
    case Op::TauB: {
      const int seg = segment_index(r, n.segment);
      return seg < static_cast<int>(r.tau_b_segments.size()) ? r.tau_b_segments[static_cast<std::size_t>(seg)] : r.tau_b;
    }
    case Op::Add: return eval(r, *n.lhs) + eval(r, *n.rhs);
    case Op::Sub: return eval(r, *n.lhs) - eval(r, *n.rhs);
    case Op::Mul: return eval(r, *n.lhs) * eval(r, *n.rhs);
    case Op::Div: return eval(r, *n.lhs) / eval(r, *n.rhs);
    case Op::Neg: return -eval(r, *n.lhs);
    default: return aggregate(r, n);
  }
}

}  // namespace

OutputExpression::OutputExpression(const std::string& text, const std::string& where, double duration_s)
    : text_(text) {
  root_ = Parser(text_, where, duration_s).parse();
  if (root_->op == Op::TauB) units_ = "Pa";
  if (root_->column >= 0) units_ = columns()[root_->column].unit;
}
OutputExpression::~OutputExpression() = default;
OutputExpression::OutputExpression(OutputExpression&&) noexcept = default;
OutputExpression& OutputExpression::operator=(OutputExpression&&) noexcept = default;

double OutputExpression::evaluate(const ScenarioResult& r) const {
  if (r.steps.empty()) throw SolverError("output: the run has no slow steps");
  return eval(r, *root_);
}

const std::vector<std::string>& output_columns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& c : columns()) v.push_back(c.name);
    return v;
  }();
  return names;
}

}  // namespace vasotone
