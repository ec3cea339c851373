#include "plugin/active_call.h"

namespace formsim::plugin {
namespace {

std::atomic<const char*> g_active{nullptr};
static_assert(std::atomic<const char*>::is_always_lock_free, "read from a signal handler");

}  // namespace

const char* active_plugin_call() { return g_active.load(std::memory_order_relaxed); }

ActiveCall::ActiveCall(const char* label)
    : previous_(g_active.exchange(label, std::memory_order_relaxed)) {
  // Keeps the store ahead of the plugin's code as a signal handler on this thread sees it.
  std::atomic_signal_fence(std::memory_order_seq_cst);
}

ActiveCall::~ActiveCall() {
  std::atomic_signal_fence(std::memory_order_seq_cst);
  g_active.store(previous_, std::memory_order_relaxed);
}

}  // namespace formsim::plugin
