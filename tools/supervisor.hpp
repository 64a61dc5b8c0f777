#pragma once
// Child processes of `surveyor launch`: each started with fork + exec, stdout and stderr appended to its
// own log file, in the launcher's process group and with PR_SET_PDEATHSIG(SIGTERM), so that even a
// SIGKILLed launcher leaves no orphan (the kernel signals the children when it dies).
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace surveyor::tools {

class Child {
 public:
  Child() = default;
  Child(std::string name, std::vector<std::string> argv, std::filesystem::path log);

  // Starts (or restarts) the process. Throws std::runtime_error naming the program if fork/exec set-up fails.
  void start();
  // Non-blocking: the wait status if the process exited since the last call (then it is no longer running).
  std::optional<int> reap();
  void signal(int sig) const;
  // SIGKILL and a blocking reap.
  void kill_and_wait();
  [[nodiscard]] bool running() const { return pid_ > 0; }
  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const std::filesystem::path& log() const { return log_; }
  std::vector<std::string>& argv() { return argv_; }
  int restarts = 0;
  std::chrono::steady_clock::time_point restart_at{};  // when a pending restart is due

 private:
  std::string name_;
  std::vector<std::string> argv_;
  std::filesystem::path log_;
  pid_t pid_ = 0;
};

// "exit 3" / "signal 9 (Killed)" for a wait status.
[[nodiscard]] std::string describe_wait_status(int status);

// Sends SIGTERM to every running child, waits up to `grace` for them, then SIGKILLs and reaps the rest.
void stop_all(const std::vector<Child*>& children, std::chrono::milliseconds grace);

}  // namespace surveyor::tools
