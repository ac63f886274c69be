// common/interrupt.h
#include "common/interrupt.h"

#include <atomic>

namespace vasotone {

namespace {
std::atomic<bool> g_requested{false};
std::atomic<int> g_scopes{0};
static_assert(std::atomic<bool>::is_always_lock_free, "request_interrupt must be async-signal-safe");
}  // namespace

void request_interrupt() noexcept { g_requested.store(true, std::memory_order_relaxed); }

bool interrupt_requested() noexcept { return g_requested.load(std::memory_order_relaxed); }

void throw_if_interrupted(const char* where) {
  if (interrupt_requested()) throw Interrupted(std::string("interrupted (") + where + ")");
}

InterruptScope::InterruptScope() noexcept { g_scopes.fetch_add(1); }

InterruptScope::~InterruptScope() {
  if (g_scopes.fetch_sub(1) == 1) g_requested.store(false);
}

}  // namespace vasotone
