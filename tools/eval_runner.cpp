#include "tools/eval_runner.hpp"

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

#include <fmt/format.h>

namespace surveyor::tools {

std::vector<planning::EpisodeRecord> run_on_maps(const PlannerFactory& factory, const std::vector<Map>& maps,
                                                 const sim::EnvConfig& config, int threads, const std::string& label) {
  std::vector<planning::EpisodeRecord> records(maps.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> finished{0};
  std::atomic<std::size_t> successes{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_report = t0;
  std::mutex report_mutex;

  auto worker = [&] {
    try {
      auto planner = factory();
      for (std::size_t i = next++; i < maps.size(); i = next++) {
        planner->seed_episode(i);
        records[i] = planning::run_episode(*planner, maps[i], config);
        successes += records[i].success ? 1 : 0;
        const std::size_t done = ++finished;
        if (label.empty()) continue;
        const std::lock_guard lock(report_mutex);
        const auto now = std::chrono::steady_clock::now();
        if (now - last_report < std::chrono::seconds(3) && done != maps.size()) continue;
        last_report = now;
        const double elapsed = std::chrono::duration<double>(now - t0).count();
        const double eta = elapsed / static_cast<double>(done) * static_cast<double>(maps.size() - done);
        fmt::print(stderr, "[{}] {}/{} maps  success {:.1f}%  elapsed {:.1f}s  eta {:.1f}s\n", label, done, maps.size(),
                   100.0 * static_cast<double>(successes.load()) / static_cast<double>(done), elapsed, eta);
      }
    } catch (...) {
      const std::lock_guard lock(error_mutex);
      if (!error) error = std::current_exception();
      next = maps.size();  // stop the other workers early
    }
  };
  std::vector<std::thread> pool;
  const int n = std::max(1, std::min<int>(threads, static_cast<int>(maps.size())));
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return records;
}

}  // namespace surveyor::tools
