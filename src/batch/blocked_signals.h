#pragma once
// Signals blocked for a scope and taken with sigtimedwait, so that there is no race between a
// signal and a wait (the worker pool waits for SIGCHLD, SIGINT and SIGTERM; the Slurm backend for
// the last two while it polls). On leaving, what is still pending for the set is dropped (it was
// meant for this scope) and the old mask restored.
#include <pthread.h>
#include <signal.h>

#include <initializer_list>

namespace formsim::batch {

class BlockedSignals {
 public:
  explicit BlockedSignals(std::initializer_list<int> signals) {
    sigemptyset(&set_);
    for (int s : signals) sigaddset(&set_, s);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
  }
  ~BlockedSignals() {
    timespec zero{0, 0};
    while (sigtimedwait(&set_, nullptr, &zero) > 0) {
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  BlockedSignals(const BlockedSignals&) = delete;
  BlockedSignals& operator=(const BlockedSignals&) = delete;

  const sigset_t& set() const { return set_; }
  // The mask before the scope (what a child restores after fork).
  const sigset_t& old_mask() const { return old_; }
  // Waits up to `seconds` for one of the set: the signal, or -1 when none came.
  int wait(double seconds, siginfo_t* info = nullptr) const {
    timespec t{static_cast<time_t>(seconds),
               static_cast<long>((seconds - static_cast<time_t>(seconds)) * 1e9)};
    return sigtimedwait(&set_, info, &t);
  }

 private:
  sigset_t set_{}, old_{};
};

}  // namespace formsim::batch
