// surveyor-predictor-bench: latency and throughput of a running surveyor-predictor, from N concurrent
// PredictorClients (threads, each with its own DDS participant) sending requests back to back.
//   surveyor-predictor-bench --run NAME [--clients N] [--requests R] [--width W] [--height H] [--warmup K]
// Prints one JSON line: clients, requests, p50/p99/max of the round trip (us), the service time p50 (us),
// throughput (answered requests per second, all clients together) and timeouts. bench.sh runs the grid.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <spdlog/cfg/env.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "common/models/map_predictor.hpp"
#include "predictor_service/predictor_client.hpp"

namespace {

std::vector<std::uint8_t> bench_map(int width, int height, std::uint32_t seed) {
  static constexpr std::uint8_t kCodes[] = {surveyor::models::kCellFree, surveyor::models::kCellUnknown,
                                            surveyor::models::kCellUnknown, surveyor::models::kCellObstacle};
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  std::uint32_t x = seed * 2654435761U + 1;
  for (auto& c : cells) {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    c = kCodes[x % 4];
  }
  return cells;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)));
  return v[std::min(i, v.size() - 1)];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace surveyor;
  using Clock = std::chrono::steady_clock;
  spdlog::cfg::load_env_levels();
  CLI::App app{"surveyor-predictor-bench: round-trip latency and throughput of a running surveyor-predictor"};
  std::string run = "default";
  int clients = 1;
  int requests = 200;
  int warmup = 20;
  int width = 62;  // a d1 map (60 x 62 inside its outside ring)
  int height = 64;
  int timeout_ms = 5000;
  app.add_option("--run", run, "the service's run name")->capture_default_str();
  app.add_option("--clients", clients, "concurrent clients")->capture_default_str()->check(CLI::Range(1, 256));
  app.add_option("--requests", requests, "timed requests per client")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--warmup", warmup, "untimed requests per client first")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  app.add_option("--width", width, "map width")->capture_default_str()->check(CLI::Range(1, 4096));
  app.add_option("--height", height, "map height")->capture_default_str()->check(CLI::Range(1, 4096));
  app.add_option("--timeout-ms", timeout_ms, "client timeout")->capture_default_str()->check(CLI::Range(1, 600000));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    std::vector<std::unique_ptr<predictor_service::PredictorClient>> pool;
    pool.reserve(static_cast<std::size_t>(clients));
    for (int c = 0; c < clients; ++c) {
      pool.push_back(std::make_unique<predictor_service::PredictorClient>(
          predictor_service::ClientOptions{.run = run, .timeout = std::chrono::milliseconds(timeout_ms)}));
    }
    std::vector<std::vector<double>> latency(static_cast<std::size_t>(clients));
    std::vector<std::vector<double>> service(static_cast<std::size_t>(clients));
    std::vector<std::uint64_t> timeouts(static_cast<std::size_t>(clients), 0);
    const auto cells = bench_map(width, height, 7);
    // Warm-up (discovery, first allocations), then all clients start the timed part together.
    std::vector<std::thread> threads;
    threads.reserve(static_cast<std::size_t>(clients));
    for (int c = 0; c < clients; ++c) {
      threads.emplace_back([&, c] {
        for (int i = 0; i < warmup; ++i) (void)pool[static_cast<std::size_t>(c)]->try_predict(cells, width, height);
      });
    }
    for (auto& t : threads) t.join();
    threads.clear();
    const auto t0 = Clock::now();
    for (int c = 0; c < clients; ++c) {
      threads.emplace_back([&, c] {
        auto& client = *pool[static_cast<std::size_t>(c)];
        const auto u = static_cast<std::size_t>(c);
        for (int i = 0; i < requests; ++i) {
          const auto s = Clock::now();
          if (client.try_predict(cells, width, height)) {
            latency[u].push_back(std::chrono::duration<double, std::micro>(Clock::now() - s).count());
            service[u].push_back(client.last_service_time_us());
          } else {
            ++timeouts[u];
          }
        }
      });
    }
    for (auto& t : threads) t.join();
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    std::vector<double> all, all_service;
    std::uint64_t lost = 0;
    for (int c = 0; c < clients; ++c) {
      const auto u = static_cast<std::size_t>(c);
      all.insert(all.end(), latency[u].begin(), latency[u].end());
      all_service.insert(all_service.end(), service[u].begin(), service[u].end());
      lost += timeouts[u];
    }
    fmt::print(
        "{{\"clients\": {}, \"requests\": {}, \"width\": {}, \"height\": {}, \"p50_us\": {:.0f}, \"p99_us\": {:.0f}, "
        "\"max_us\": {:.0f}, \"service_p50_us\": {:.0f}, \"throughput_rps\": {:.1f}, \"timeouts\": {}}}\n",
        clients, all.size(), width, height, percentile(all, 0.5), percentile(all, 0.99), percentile(all, 1.0),
        percentile(all_service, 0.5), static_cast<double>(all.size()) / seconds, lost);
    return lost == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}
