// Two-process Cyclone DDS transport measurements on loopback (results: docs/BENCHMARKS.md "## Transport").
//
//   surveyor_transport_bench weights    [--count 200] [--period-ms 20] [--mb 2.5]
//       learner (this process) publishes PolicyWeights every period; an actor (child process) takes them
//       and reports publish -> decoded latency (source timestamp to after take + decode) and checksum time.
//   surveyor_transport_bench trajectory [--count 2000] [--steps 32] [--envs 8] [--side 84] [--take loan|prealloc]
//       an actor (child process) publishes chunks as fast as back-pressure allows; the learner (this
//       process) takes them and reports MB/s, samples/s, and gaps or duplicates.
//
// Needs CYCLONEDDS_URI (the loopback config); the child inherits it.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/participant.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/run_scope.hpp"
#include "common/dds/writer.hpp"
#include "common/wire/checksum.hpp"
#include "common/wire/observation_codec.hpp"
#include "common/wire/topics.hpp"
#include "tests/common/dds/subprocess.hpp"

namespace {

using namespace surveyor;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct Args {
  std::string mode;
  bool child = false;
  std::string run;
  int count = 0;
  int period_ms = 20;
  double mb = 2.5;
  std::uint32_t steps = 32, envs = 8, side = 84;
  std::string take = "loan";
};

Args parse(int argc, char** argv) {
  Args a;
  a.mode = argc > 1 ? argv[1] : "";
  a.count = a.mode == "weights" ? 200 : 2000;
  a.run = "bench-" + std::to_string(::getpid());
  for (int i = 2; i < argc; ++i) {
    const std::string k = argv[i];
    const std::string v = i + 1 < argc ? argv[i + 1] : "";
    if (k == "--child") {
      a.child = true;
      continue;
    }
    ++i;
    if (k == "--count") a.count = std::stoi(v);
    else if (k == "--period-ms") a.period_ms = std::stoi(v);
    else if (k == "--mb") a.mb = std::stod(v);
    else if (k == "--steps") a.steps = static_cast<std::uint32_t>(std::stoul(v));
    else if (k == "--envs") a.envs = static_cast<std::uint32_t>(std::stoul(v));
    else if (k == "--side") a.side = static_cast<std::uint32_t>(std::stoul(v));
    else if (k == "--take") a.take = v;
    else if (k == "--run") a.run = v;
    else throw std::invalid_argument("unknown option " + k);
  }
  return a;
}

std::vector<std::string> child_argv(const Args& a) {
  return {"/proc/self/exe",
          a.mode,
          "--child",
          "--run",
          a.run,
          "--count",
          std::to_string(a.count),
          "--steps",
          std::to_string(a.steps),
          "--envs",
          std::to_string(a.envs),
          "--side",
          std::to_string(a.side),
          "--take",
          a.take};
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
}

void say(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

// ---- weights: learner publishes, actor (child) measures ----
int weights_actor(const Args& a) {
  const dds::Participant participant;
  const dds::RunScope scope(participant, a.run);
  dds::Reader<wire::WeightsTopic> reader(scope, dds::weights_qos());
  say("ready");
  std::vector<double> latency_ms, checksum_ms;
  std::uint64_t last = 0;
  while (last < static_cast<std::uint64_t>(a.count) && reader.wait_for_data(10s)) {
    for (const auto& r : reader.take_received()) {
      latency_ms.push_back(static_cast<double>(dds_time() - r.source_timestamp) / 1e6);
      const auto t0 = Clock::now();
      if (wire::weights_checksum(r.message.params) != r.message.checksum) say("checksum mismatch");
      checksum_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      last = r.message.version;
    }
  }
  say(
      fmt::format("received {} of {} versions; publish->decoded latency median {:.2f} ms p99 {:.2f} ms max {:.2f} ms; "
                  "checksum median {:.2f} ms",
                  latency_ms.size(), a.count, percentile(latency_ms, 0.5), percentile(latency_ms, 0.99),
                  percentile(latency_ms, 1.0), percentile(checksum_ms, 0.5)));
  return 0;
}

int weights_learner(const Args& a) {
  const dds::Participant participant;
  const dds::RunScope scope(participant, a.run);
  dds::Writer<wire::WeightsTopic> writer(scope, dds::weights_qos());
  surveyor::dds::testing::Subprocess actor(child_argv(a));
  if (!actor.wait_for_line("ready", 10s) || !writer.wait_for_readers(1, 10s)) throw std::runtime_error("no actor");
  wire::PolicyWeights w;
  w.model = "bench";
  w.params.resize(static_cast<std::size_t>(a.mb * 1e6 / sizeof(float)));
  w.layout = {{"flat", {static_cast<std::uint32_t>(w.params.size())}}};
  for (std::size_t i = 0; i < w.params.size(); ++i) w.params[i] = static_cast<float>(i % 1000) * 1e-3F;
  std::vector<double> publish_ms;
  auto next = Clock::now();
  for (int v = 1; v <= a.count; ++v) {
    w.version = static_cast<std::uint64_t>(v);
    w.params[0] = static_cast<float>(v);
    w.checksum = wire::weights_checksum(w.params);
    const auto t0 = Clock::now();
    writer.publish(w);
    publish_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    next += std::chrono::milliseconds(a.period_ms);
    std::this_thread::sleep_until(next);  // publication pacing, not synchronisation
  }
  const auto report = actor.wait_for_line("received", 30s);
  say(fmt::format("weights {:.2f} MB every {} ms: publish() median {:.2f} ms; {}",
                  static_cast<double>(w.params.size() * 4) / 1e6, a.period_ms, percentile(publish_ms, 0.5),
                  report.value_or("no report")));
  return actor.wait() == 0 ? 0 : 1;
}

// ---- trajectory: actor (child) publishes, learner measures ----
wire::TrajectoryChunk make_chunk(const Args& a) {
  wire::TrajectoryChunk c;
  c.actor_id = "bench-actor";
  c.num_steps = a.steps;
  c.num_envs = a.envs;
  c.obs_channels = 1;
  c.obs_height = c.obs_width = a.side;
  std::vector<std::uint8_t> cells(c.observation_cells());
  for (std::size_t i = 0; i < cells.size(); ++i) cells[i] = wire::kObservationPalette[(i * 2654435761U) >> 30 & 3];
  auto enc = wire::encode_observations(cells);
  c.obs_encoding = enc.encoding;
  c.observations = std::move(enc.bytes);
  const std::size_t n = c.transitions();
  c.actions.assign(n, 3);
  c.log_probs.assign(n, -2.0F);
  c.values.assign(n, 0.5F);
  c.rewards.assign(n, -1.0F);
  c.dones.assign(n, 0);
  c.bootstrap_values.assign(a.envs, 0.0F);
  return c;
}

int trajectory_actor(const Args& a) {
  const dds::Participant participant;
  const dds::RunScope scope(participant, a.run);
  dds::Writer<wire::TrajectoryTopic> writer(scope, dds::trajectory_qos());
  if (!writer.wait_for_readers(1, 10s)) return 2;
  wire::TrajectoryChunk c = make_chunk(a);
  std::uint64_t timeouts = 0;
  for (int seq = 0; seq < a.count; ++seq) {
    c.chunk_seq = static_cast<std::uint64_t>(seq);
    while (!writer.try_publish(c)) ++timeouts;
  }
  if (!writer.wait_for_acks(30s)) return 3;
  say(fmt::format("actor done, {} back-pressure timeouts", timeouts));
  return 0;
}

int trajectory_learner(const Args& a) {
  const dds::Participant participant;
  const dds::RunScope scope(participant, a.run);
  const dds::TakeMode mode = a.take == "prealloc" ? dds::TakeMode::kPreallocated : dds::TakeMode::kLoan;
  dds::Reader<wire::TrajectoryTopic> reader(scope, dds::trajectory_qos(), mode);
  surveyor::dds::testing::Subprocess actor(child_argv(a));
  std::vector<wire::TrajectoryChunk> pool;
  std::map<std::uint64_t, int> seen;
  std::size_t bytes = 0, received = 0;
  Clock::time_point first{}, last{};
  while (received < static_cast<std::size_t>(a.count) && reader.wait_for_data(10s)) {
    const std::size_t n = reader.take_into(pool);
    const auto now = Clock::now();
    if (received == 0) first = now;
    last = now;
    for (std::size_t i = 0; i < n; ++i) {
      ++seen[pool[i].chunk_seq];
      bytes += pool[i].observations.size() + pool[i].transitions() * 14 + pool[i].num_envs * 4;
    }
    received += n;
  }
  const double seconds = std::chrono::duration<double>(last - first).count();
  int dups = 0;
  for (const auto& [seq, k] : seen) dups += k - 1;
  const std::size_t gaps = static_cast<std::size_t>(a.count) - seen.size();
  const auto report = actor.wait_for_line("actor done", 30s);
  say(
      fmt::format("trajectory chunks of {:.0f} KB (T={} N={} {}x{} palette), take={}: {} received in {:.2f} s = "
                  "{:.0f} samples/s, {:.0f} MB/s; gaps {}, duplicates {}; {}",
                  static_cast<double>(bytes) / static_cast<double>(std::max<std::size_t>(received, 1)) / 1e3, a.steps,
                  a.envs, a.side, a.side, a.take, received, seconds, static_cast<double>(received - 1) / seconds,
                  static_cast<double>(bytes) / 1e6 / seconds, gaps, dups, report.value_or("no actor report")));
  return actor.wait() == 0 && gaps == 0 && dups == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args a = parse(argc, argv);
    if (a.mode == "weights") return a.child ? weights_actor(a) : weights_learner(a);
    if (a.mode == "trajectory") return a.child ? trajectory_actor(a) : trajectory_learner(a);
    std::fprintf(stderr, "usage: %s weights|trajectory [options]  (see the header of bench/transport_bench.cpp)\n",
                 argv[0]);
    return 64;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "surveyor_transport_bench: %s\n", e.what());
    return 1;
  }
}
