#pragma once
// Which plugin call is running, for a crash handler: a plugin that dies by a signal (SIGSEGV in
// its step) takes the process with it, and the handler can then only say whose code it was if
// the adapters note it beforehand. Reading it is async-signal-safe (a lock-free atomic).
#include <atomic>

namespace formsim::plugin {

// The label of the plugin call in progress ("controller plugin PATH (robot 2)"), or null.
const char* active_plugin_call();

// Marks a plugin call for its scope. `label` must outlive the scope (the adapter owns it).
class ActiveCall {
 public:
  explicit ActiveCall(const char* label);
  ~ActiveCall();
  ActiveCall(const ActiveCall&) = delete;
  ActiveCall& operator=(const ActiveCall&) = delete;

 private:
  const char* previous_;
};

}  // namespace formsim::plugin
