#pragma once
// SIGINT / SIGTERM -> a flag the learner and actor loops poll (the handler only stores to a lock-free
// atomic, which is async-signal-safe); the loops then checkpoint or finish their chunk and return.
#include <atomic>
#include <csignal>

namespace surveyor::learner {

inline std::atomic<bool>& stop_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}

inline void install_stop_handlers() {
  static_assert(std::atomic<bool>::is_always_lock_free);
  struct sigaction sa {};
  sa.sa_handler = [](int) { stop_flag().store(true); };
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace surveyor::learner
