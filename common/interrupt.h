#pragma once
// Cooperative interruption of long work (Ctrl-C in the Python module, docs/python.md): a process-wide request, set
// from a signal handler or another thread, read at the solvers' safe points (every Newton iteration of the FE
// model, every beat of a periodic solve, every slow step), which then throw Interrupted. Work that honours the
// request runs inside an InterruptScope; the request is withdrawn when the last scope ends, so the next run starts
// clean. Without a scope nobody requests an interruption and the checks cost one relaxed atomic load.
#include <stdexcept>
#include <string>

namespace vasotone {

// Thrown at a safe point once an interruption was requested; not a SolverError, so no retry or step cut takes it.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void request_interrupt() noexcept;  // async-signal-safe (a lock-free atomic store)
bool interrupt_requested() noexcept;
// Interrupted("interrupted (WHERE)") when an interruption was requested.
void throw_if_interrupted(const char* where);

class InterruptScope {
 public:
  InterruptScope() noexcept;
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
};

}  // namespace vasotone
