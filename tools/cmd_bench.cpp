// surveyor bench nn [--json]: throughput of the paper's two networks on common/nn, issue 3's rows
// (actor-critic forward at batch 1 and 64, PPO train step at batch 256; map predictor forward at batch 1,
// train step at batch 32) at each --threads count: samples/s, samples per CPU-second, cpu_util and achieved
// GFLOP/s. The workloads are bench/nn_workloads.hpp's, the same the Google Benchmark binary
// surveyor_bench_nn runs. With --json, one JSON record per row and line on stdout:
//   {"net": "actor_critic", "input": "64x64x1", "op": "train_step", "batch": 256, "threads": 2,
//    "samples_per_s": ..., "gflops": ..., "samples_per_cpu_s": ..., "cpu_util": ..., "steps": ...,
//    "seconds": ..., "load_1min": ...}
// load_1min is the host's 1-minute load average when the row started (/proc/loadavg): on a shared machine
// the wall-clock figures mean little without it.
#include <cstdint>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bench/nn_workloads.hpp"
#include "tools/commands.hpp"

namespace surveyor::tools {
namespace {

struct BenchNnOptions {
  bool json = false;
  std::vector<int> threads{1, 2};
  std::vector<int> sides{64};
  std::string net = "all";
  double min_time = 1.0;
  std::int64_t iterations = 0;
};

double load_1min() {
  std::ifstream in("/proc/loadavg");
  double load = -1.0;
  if (!(in >> load)) return -1.0;
  return load;
}

std::vector<bench::WorkloadSpec> plan(const BenchNnOptions& o) {
  if (o.threads.empty()) throw std::invalid_argument("bench nn: --threads needs at least one count");
  if (o.sides.empty()) throw std::invalid_argument("bench nn: --side needs at least one size");
  for (const int t : o.threads) {
    if (t < 1 || t > 256) throw std::invalid_argument(fmt::format("bench nn: --threads {} is outside [1, 256]", t));
  }
  if (o.net != "all" && o.net != "actor_critic" && o.net != "map_predictor") {
    throw std::invalid_argument(fmt::format("bench nn: --net {} (expected all, actor_critic or map_predictor)", o.net));
  }
  const bool actor_critic = o.net != "map_predictor";
  for (const int s : o.sides) {
    const int lo = actor_critic ? 36 : 1;
    if (s < lo || s > 1024) {
      throw std::invalid_argument(fmt::format("bench nn: --side {} is outside [{}, 1024]{}", s, lo,
                                              actor_critic ? " (the actor-critic needs 36 x 36)" : ""));
    }
  }
  if (!(o.min_time > 0.0 && o.min_time <= 600.0)) {
    throw std::invalid_argument(fmt::format("bench nn: --min-time {} is outside (0, 600] seconds", o.min_time));
  }
  if (o.iterations < 0) throw std::invalid_argument(fmt::format("bench nn: --iterations {} is negative", o.iterations));
  std::vector<bench::WorkloadSpec> specs;
  for (const int side : o.sides) {
    for (const int threads : o.threads) {
      for (const auto& spec : bench::standard_workloads(side, threads)) {
        if (o.net == "all" || o.net == bench::net_name(spec.net)) specs.push_back(spec);
      }
    }
  }
  return specs;
}

int run_bench_nn(const BenchNnOptions& o) {
  const auto specs = plan(o);
  const bench::MeasureOptions measure_options{.min_seconds = o.min_time, .iterations = o.iterations};
  if (!o.json) {
    std::cout << fmt::format("{:<14} {:<9} {:<10} {:>5} {:>7} {:>11} {:>13} {:>8} {:>8} {:>6} {:>5}\n", "net", "input",
                             "op", "batch", "threads", "samples/s", "per CPU-s", "cpu_util", "GFLOP/s", "steps", "load")
              << std::flush;
  }
  for (const auto& spec : specs) {
    const double load = load_1min();
    const auto workload = bench::make_workload(spec);
    const bench::Measurement m = bench::measure(*workload, measure_options);
    if (o.json) {
      nlohmann::ordered_json j;
      j["net"] = bench::net_name(spec.net);
      j["input"] = workload->input();
      j["op"] = bench::op_name(spec.op);
      j["batch"] = spec.batch;
      j["threads"] = spec.threads;
      j["samples_per_s"] = m.samples_per_s();
      j["gflops"] = m.gflops();
      j["samples_per_cpu_s"] = m.samples_per_cpu_s();
      j["cpu_util"] = m.cpu_util();
      j["steps"] = m.steps;
      j["seconds"] = m.wall_s;
      j["load_1min"] = load;
      std::cout << j.dump() << '\n' << std::flush;
    } else {
      std::cout << fmt::format("{:<14} {:<9} {:<10} {:>5} {:>7} {:>11.0f} {:>13.0f} {:>8.2f} {:>8.1f} {:>6} {:>5.2f}\n",
                               bench::net_name(spec.net), workload->input(), bench::op_name(spec.op), spec.batch,
                               spec.threads, m.samples_per_s(), m.samples_per_cpu_s(), m.cpu_util(), m.gflops(),
                               m.steps, load)
                << std::flush;
    }
  }
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, CommandTable& table) {
  CLI::App* bench_cmd = app.add_subcommand("bench", "Throughput benchmarks (docs/BENCHMARKS.md)");
  bench_cmd->require_subcommand(1);
  auto o = std::make_shared<BenchNnOptions>();
  CLI::App* nn = bench_cmd->add_subcommand(
      "nn", "Samples/s and GFLOP/s of the actor-critic and the map predictor: forward and train step");
  nn->add_flag("--json", o->json, "one JSON record per row and line on stdout");
  nn->add_option("--threads", o->threads, "thread counts (1,2 or 1 2), each row at each")
      ->delimiter(',')
      ->capture_default_str();
  nn->add_option("--side", o->sides, "input sides (observation / map), each row at each")
      ->delimiter(',')
      ->capture_default_str();
  nn->add_option("--net", o->net, "all, actor_critic or map_predictor")->capture_default_str();
  nn->add_option("--min-time", o->min_time, "seconds of timed steps per row (after one warm-up step)")
      ->capture_default_str();
  nn->add_option("--iterations", o->iterations, "exactly this many timed steps per row instead of --min-time");
  table.add(nn, [o] { return run_bench_nn(*o); });
}

}  // namespace surveyor::tools
