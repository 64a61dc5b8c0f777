// Multi-process Cyclone DDS transport measurements on loopback (results: docs/BENCHMARKS.md "## Transport"
// and "## Distributed training").
//
//   surveyor_transport_bench weights    [--count 200] [--period-ms 20] [--actors 1] [--mb 2.5 | --config FILE]
//       learner (this process) publishes PolicyWeights every period; N actors (child processes) take them.
//       Each actor reports, per version, publish -> switched: source timestamp to after take + decode +
//       wire::validate_weights (the CRC-32 check); with --config (a run config, plus --key=value overrides)
//       the weights are the real actor-critic's (learner::make_policy + weights_to_wire) and "switched" also
//       includes load_wire_weights into the actor's own policy, exactly what surveyor-actor does. Per version
//       "all switched" = the max over the actors; median / p99 / max of that over the versions every actor took.
//   surveyor_transport_bench trajectory [--count 2000] [--steps 32] [--envs 8] [--side 84] [--take loan|prealloc]
//       an actor (child process) publishes chunks as fast as back-pressure allows; the learner (this
//       process) takes them and reports MB/s, samples/s, and gaps or duplicates.
//
//   surveyor_transport_bench flood --learner BIN [--seconds 60] [--max-seconds S] [--actors 4] [--config FILE]
//                                  [--key=value ...] [--max-rss-mb 0] [--min-flood-ratio 0] [--min-updates 0]
//       starts BIN (surveyor-learner) on a private run with the config (plus overrides; bc_steps must be 0),
//       then publishes valid TrajectoryChunks shaped for that config (actor_envs x num_steps, the config's
//       observation shape, the learner's current weights version) as fast as the learner's reader takes them,
//       round-robin over --actors ids and ignoring the actors' per-version cap. Samples the learner's VmRSS
//       (/proc/PID/status) and LearnerStatus every second; reports RSS start / peak / end, chunks sent,
//       accepted / dropped / rejected and updates. Exit 1 when the peak RSS is over --max-rss-mb, the flood
//       sent fewer than --min-flood-ratio x the accepted chunks, fewer than --min-updates updates ran during
//       the flood, or a chunk was rejected (0 = no check). With --max-seconds the flood goes on past --seconds
//       until --min-updates updates were seen, up to S seconds in all (a starved learner on a loaded host
//       trains slowly; the memory bound is what is tested, not its speed).
//
// Needs CYCLONEDDS_URI (the loopback config); the children inherit it. Bad arguments: a message, exit 64.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "common/dds/participant.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/run_scope.hpp"
#include "common/dds/writer.hpp"
#include "common/wire/checksum.hpp"
#include "common/wire/observation_codec.hpp"
#include "common/wire/topics.hpp"
#include "common/wire/validation.hpp"
#include "learner/checkpoint.hpp"
#include "learner/distributed_config.hpp"
#include "learner/wire_conversion.hpp"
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
  int actors = 1;
  int index = 0;
  std::string config;                  // run config file (weights: the real policy; flood: the learner's)
  std::vector<std::string> overrides;  // --key=value config overrides
  std::string learner;                 // flood: the surveyor-learner binary
  double seconds = 60.0;
  double max_seconds = 0.0;  // flood: 0 = exactly `seconds`
  double max_rss_mb = 0.0, min_flood_ratio = 0.0;
  int min_updates = 0;
};

// Bad arguments: a message naming the option and the value, exit 64 (see main).
struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

template <class T>
T number(const std::string& key, const std::string& value, T lo, T hi) {
  std::size_t used = 0;
  long double x = 0;
  try {
    x = std::stold(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || !std::isfinite(static_cast<double>(x)) ||
      (std::is_integral_v<T> && x != std::floor(x)) || x < static_cast<long double>(lo) ||
      x > static_cast<long double>(hi)) {
    throw UsageError(fmt::format("{} '{}': expected a {} in [{}, {}]", key, value,
                                 std::is_integral_v<T> ? "whole number" : "number", lo, hi));
  }
  return static_cast<T>(x);
}

Args parse(int argc, char** argv) {
  Args a;
  a.mode = argc > 1 ? argv[1] : "";
  if (a.mode != "weights" && a.mode != "trajectory" && a.mode != "flood")
    throw UsageError(fmt::format("unknown mode '{}' (weights, trajectory or flood)", a.mode));
  a.count = a.mode == "weights" ? 200 : 2000;
  a.run = "bench-" + std::to_string(::getpid());
  bool mb_given = false;
  for (int i = 2; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--child") {
      a.child = true;
      continue;
    }
    if (k.starts_with("--") && k.find('=') != std::string::npos) {  // a config override, checked by the config
      a.overrides.push_back(k);
      continue;
    }
    if (i + 1 >= argc) throw UsageError(fmt::format("{} needs a value", k));
    const std::string v = argv[++i];
    if (k == "--count") a.count = number<int>(k, v, 1, 1000000);
    else if (k == "--period-ms") a.period_ms = number<int>(k, v, 0, 60000);
    else if (k == "--mb") {
      a.mb = number<double>(k, v, 1e-6, 1000.0);
      mb_given = true;
    } else if (k == "--steps") a.steps = number<std::uint32_t>(k, v, 1, 4096);
    else if (k == "--envs") a.envs = number<std::uint32_t>(k, v, 1, 1024);
    else if (k == "--side") a.side = number<std::uint32_t>(k, v, 1, 4096);
    else if (k == "--take") a.take = v;
    else if (k == "--run") a.run = v;
    else if (k == "--actors") a.actors = number<int>(k, v, 1, 64);
    else if (k == "--index") a.index = number<int>(k, v, 0, 63);
    else if (k == "--config") a.config = v;
    else if (k == "--learner") a.learner = v;
    else if (k == "--seconds") a.seconds = number<double>(k, v, 1.0, 86400.0);
    else if (k == "--max-seconds") a.max_seconds = number<double>(k, v, 1.0, 86400.0);
    else if (k == "--max-rss-mb") a.max_rss_mb = number<double>(k, v, 0.0, 1e6);
    else if (k == "--min-flood-ratio") a.min_flood_ratio = number<double>(k, v, 0.0, 1e6);
    else if (k == "--min-updates") a.min_updates = number<int>(k, v, 0, 1000000);
    else throw UsageError(fmt::format("unknown option {} for mode {}", k, a.mode));
  }
  if (a.take != "loan" && a.take != "prealloc") throw UsageError(fmt::format("--take '{}': loan or prealloc", a.take));
  if (a.mode == "weights" && mb_given && !a.config.empty())
    throw UsageError("weights: --mb and --config exclude each other (--config sizes the weights from the model)");
  if (a.max_seconds > 0 && a.max_seconds < a.seconds)
    throw UsageError(fmt::format("--max-seconds {} is less than --seconds {}", a.max_seconds, a.seconds));
  if (a.mode == "flood" && a.learner.empty()) throw UsageError("flood needs --learner (the surveyor-learner binary)");
  if (a.mode == "flood" && !std::filesystem::is_regular_file(a.learner))
    throw UsageError(fmt::format("--learner {}: no such file", a.learner));
  if (!a.config.empty() && !std::filesystem::is_regular_file(a.config))
    throw UsageError(fmt::format("--config {}: no such file", a.config));
  if (a.mode != "weights" && a.mode != "flood" && (!a.config.empty() || !a.overrides.empty()))
    throw UsageError(fmt::format("{}: --config and --key=value overrides are for weights and flood", a.mode));
  if (a.mode == "weights" && a.config.empty() && !a.overrides.empty())
    throw UsageError(fmt::format("weights: the override {} needs --config", a.overrides.front()));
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

std::vector<std::string> weights_child_argv(const Args& a, int index) {
  std::vector<std::string> argv = {
      "/proc/self/exe",     a.mode, "--child", "--run", a.run, "--count", std::to_string(a.count), "--index",
      std::to_string(index)};
  if (!a.config.empty()) {
    argv.insert(argv.end(), {"--config", a.config});
    argv.insert(argv.end(), a.overrides.begin(), a.overrides.end());
  }
  return argv;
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

// ---- weights: learner publishes, N actors (children) measure ----
// Each actor prints one line per version it switched to ("v VERSION MS", publish -> switched), then "done".
int weights_actor(const Args& a) {
  std::unique_ptr<rl::Policy> policy;
  if (!a.config.empty()) {
    const learner::RunConfig rc = learner::load_run_config(a.config, a.overrides);
    policy = learner::make_policy(rc.ppo, 1);
  }
  const dds::Participant participant;
  const dds::RunScope scope(participant, a.run);
  dds::Reader<wire::WeightsTopic> reader(scope, dds::weights_qos());
  say("ready");
  std::vector<std::pair<std::uint64_t, double>> switched;
  std::uint64_t last = 0, bad = 0;
  while (last < static_cast<std::uint64_t>(a.count) && reader.wait_for_data(10s)) {
    for (const auto& r : reader.take_received()) {
      last = r.message.version;
      if (wire::validate_weights(r.message)) {  // includes the CRC-32 over the parameters
        ++bad;
        continue;
      }
      if (policy) learner::load_wire_weights(r.message, *policy);
      switched.emplace_back(r.message.version, static_cast<double>(dds_time() - r.source_timestamp) / 1e6);
    }
  }
  for (const auto& [version, ms] : switched) say(fmt::format("v {} {:.3f}", version, ms));
  say(fmt::format("done {} {}", switched.size(), bad));
  return bad == 0 ? 0 : 1;
}

int weights_learner(const Args& a) {
  wire::PolicyWeights w;
  std::string what;
  std::unique_ptr<rl::Policy> policy;
  if (!a.config.empty()) {
    const learner::RunConfig rc = learner::load_run_config(a.config, a.overrides);
    policy = learner::make_policy(rc.ppo, 1);
    learner::weights_to_wire(*policy, 0, 0, w);
    what = fmt::format("the actor-critic of {} (obs {}x{}, {} tensors, {} parameters)", a.config, rc.ppo.obs_output,
                       rc.ppo.obs_output, w.layout.size(), w.params.size());
  } else {
    w.model = "bench";
    w.params.resize(static_cast<std::size_t>(a.mb * 1e6 / sizeof(float)));
    w.layout = {{"flat", {static_cast<std::uint32_t>(w.params.size())}}};
    for (std::size_t i = 0; i < w.params.size(); ++i) w.params[i] = static_cast<float>(i % 1000) * 1e-3F;
    what = "a flat tensor (--mb)";
  }
  const dds::Participant participant;
  const dds::RunScope scope(participant, a.run);
  dds::Writer<wire::WeightsTopic> writer(scope, dds::weights_qos());
  std::vector<std::unique_ptr<surveyor::dds::testing::Subprocess>> actors;
  actors.reserve(static_cast<std::size_t>(a.actors));
  for (int i = 0; i < a.actors; ++i)
    actors.push_back(std::make_unique<surveyor::dds::testing::Subprocess>(weights_child_argv(a, i)));
  for (auto& actor : actors)
    if (!actor->wait_for_line("ready", 30s)) throw std::runtime_error("an actor did not start");
  if (!writer.wait_for_readers(static_cast<std::uint32_t>(a.actors), 10s))
    throw std::runtime_error("the actors' readers did not match");
  std::vector<double> publish_ms;
  const float first = w.params[0];
  auto next = Clock::now();
  for (int v = 1; v <= a.count; ++v) {
    w.version = static_cast<std::uint64_t>(v);
    w.params[0] = first + static_cast<float>(v) * 1e-6F;  // every version differs (and so does its checksum)
    w.checksum = wire::weights_checksum(w.params);
    const auto t0 = Clock::now();
    writer.publish(w);
    publish_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    next += std::chrono::milliseconds(a.period_ms);
    std::this_thread::sleep_until(next);  // publication pacing, not synchronisation
  }
  // version -> switch latency per actor
  std::map<std::uint64_t, std::vector<double>> by_version;
  std::vector<double> per_actor_median;
  bool ok = true;
  for (auto& actor : actors) {
    std::vector<double> mine;
    bool done = false;
    while (auto line = actor->read_line(60s)) {
      if (line->starts_with("done")) {
        done = true;
        break;
      }
      std::uint64_t version = 0;
      double ms = 0;
      if (std::sscanf(line->c_str(), "v %lu %lf", &version, &ms) == 2) {
        by_version[version].push_back(ms);
        mine.push_back(ms);
      }
    }
    ok = ok && done && actor->wait() == 0;
    per_actor_median.push_back(percentile(mine, 0.5));
  }
  std::vector<double> all_switched;
  for (const auto& [version, ms] : by_version)
    if (ms.size() == actors.size()) all_switched.push_back(*std::max_element(ms.begin(), ms.end()));
  std::string medians;
  for (double m : per_actor_median) medians += fmt::format(" {:.2f}", m);
  say(fmt::format(
      "weights {:.2f} MB ({}) every {} ms to {} actors: publish() median {:.2f} ms; {} of {} versions "
      "taken by every actor; all switched (max over actors of publish -> decoded + checksum{}) median "
      "{:.2f} ms p99 {:.2f} ms max {:.2f} ms; per-actor medians{} ms",
      static_cast<double>(w.params.size() * 4) / 1e6, what, a.period_ms, a.actors, percentile(publish_ms, 0.5),
      all_switched.size(), a.count, policy ? " + loaded" : "", percentile(all_switched, 0.5),
      percentile(all_switched, 0.99), percentile(all_switched, 1.0), medians));
  return ok && !all_switched.empty() ? 0 : 1;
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
  c.moves.assign(n, 1);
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

// ---- flood: this process floods a real surveyor-learner with valid chunks and watches its memory ----
double vm_rss_mb(pid_t pid) {
  std::ifstream in(fmt::format("/proc/{}/status", pid));
  std::string line;
  while (std::getline(in, line))
    if (line.starts_with("VmRSS:")) return std::stod(line.substr(6)) / 1024.0;  // "VmRSS:  123456 kB"
  return -1.0;                                                                  // the process is gone
}

// A chunk the learner's intake accepts for `rc` (wire::validate_chunk with learner::chunk_limits).
wire::TrajectoryChunk flood_chunk(const learner::RunConfig& rc, std::mt19937& rng) {
  const wire::ChunkLimits limits = learner::chunk_limits(rc.ppo);
  wire::TrajectoryChunk c;
  c.num_steps = static_cast<std::uint32_t>(rc.ppo.num_steps);
  c.num_envs = static_cast<std::uint32_t>(learner::actor_envs(rc));
  c.obs_channels = limits.obs_channels;
  c.obs_height = limits.obs_height;
  c.obs_width = limits.obs_width;
  std::vector<std::uint8_t> cells(c.observation_cells());
  for (auto& cell : cells) cell = wire::kObservationPalette[rng() & 3U];
  auto enc = wire::encode_observations(cells);
  c.obs_encoding = enc.encoding;
  c.observations = std::move(enc.bytes);
  const std::size_t n = c.transitions();
  c.actions.resize(n);
  for (auto& x : c.actions) x = static_cast<std::uint8_t>(rng() % wire::kNumActions);
  c.log_probs.assign(n, -2.08F);  // about log(1/8)
  c.values.assign(n, 0.1F);
  c.rewards.resize(n);
  for (auto& r : c.rewards) r = static_cast<float>(rng() % 100) * 1e-3F;
  c.dones.resize(n);
  for (auto& d : c.dones) d = rng() % 200 == 0 ? 1 : 0;
  c.moves.assign(n, 1);
  c.bootstrap_values.assign(c.num_envs, 0.1F);
  return c;
}

int flood(const Args& a) {
  const learner::RunConfig rc = learner::load_run_config(a.config, a.overrides);  // throws naming the field
  if (rc.ppo.bc_steps > 0)
    throw UsageError(
        fmt::format("flood: bc_steps {} (the learner would need maps); give --bc_steps=0", rc.ppo.bc_steps));
  const std::filesystem::path run_dir = std::filesystem::temp_directory_path() / a.run;
  std::filesystem::create_directories(run_dir);
  const std::filesystem::path log = run_dir / "learner.log";
  std::vector<std::string> argv = {"/bin/sh",
                                   "-c",
                                   "log=$1; shift; exec \"$@\" 2>\"$log\"",
                                   "sh",
                                   log.string(),
                                   a.learner,
                                   "--run",
                                   a.run,
                                   "--run-dir",
                                   run_dir.string()};
  if (!a.config.empty()) argv.insert(argv.end(), {"--config", a.config});
  argv.insert(argv.end(), a.overrides.begin(), a.overrides.end());

  const dds::Participant participant;
  const dds::RunScope scope(participant, a.run);
  dds::Reader<wire::WeightsTopic> weights(scope, dds::weights_qos());
  dds::Reader<wire::LearnerStatusTopic> statuses(scope, dds::status_qos());
  dds::Writer<wire::TrajectoryTopic> writer(scope, dds::trajectory_qos(learner::trajectory_limits(rc)));
  surveyor::dds::testing::Subprocess learner_process(argv);
  const pid_t pid = learner_process.pid();

  // The learner is ready when it has published its first weights.
  std::uint64_t version = 0;
  bool have_version = false;
  const auto start_deadline = Clock::now() + 120s;
  while (!have_version && Clock::now() < start_deadline) {
    (void)weights.wait_for_data(200ms);
    for (const auto& w : weights.take_all()) {
      version = w.version;
      have_version = true;
    }
    if (vm_rss_mb(pid) < 0) break;
  }
  if (!have_version) throw std::runtime_error(fmt::format("the learner published no weights; see {}", log.string()));

  std::mt19937 rng(12345);
  wire::TrajectoryChunk chunk = flood_chunk(rc, rng);
  const double chunk_mb =
      static_cast<double>(chunk.observations.size() + chunk.transitions() * 14 + chunk.num_envs * 4) / 1e6;
  std::vector<std::string> ids;
  ids.reserve(static_cast<std::size_t>(a.actors));
  for (int i = 0; i < a.actors; ++i) ids.push_back(fmt::format("flood-{}", i));
  std::vector<std::uint64_t> seq(ids.size(), 0);
  wire::LearnerStatus status, first_status;
  bool have_status = false;
  const double rss_start = vm_rss_mb(pid);
  double rss_peak = rss_start, rss_end = rss_start;
  std::uint64_t sent = 0, timeouts = 0;
  say(
      fmt::format("flood: learner pid {} on run {} ({}), chunks of {} envs x {} steps, {}x{}x{} obs, {:.3f} MB, {} "
                  "actor ids; reader limits {} / {} per actor; RSS at start {:.1f} MB",
                  pid, a.run, log.string(), chunk.num_envs, chunk.num_steps, chunk.obs_channels, chunk.obs_height,
                  chunk.obs_width, chunk_mb, ids.size(), learner::trajectory_limits(rc).max_samples,
                  learner::trajectory_limits(rc).max_samples_per_actor, rss_start));
  say("t_s rss_mb update env_steps sent accepted dropped rejected");
  const auto t0 = Clock::now();
  auto next_sample = t0;
  std::size_t k = 0;
  bool learner_gone = false;
  auto flood_on = [&] {
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    if (elapsed < a.seconds) return true;
    const std::uint64_t seen = have_status ? status.update - first_status.update : 0;
    return elapsed < a.max_seconds && seen < static_cast<std::uint64_t>(a.min_updates);
  };
  while (flood_on()) {
    for (const auto& w : weights.take_all()) version = w.version;
    chunk.actor_id = ids[k];
    chunk.chunk_seq = seq[k];
    chunk.policy_version = version;
    if (writer.try_publish(chunk)) {
      ++seq[k];
      ++sent;
    } else {
      ++timeouts;  // the learner's reader was full for max_blocking_time
    }
    k = (k + 1) % ids.size();
    if (Clock::now() >= next_sample) {
      next_sample += 1s;
      for (const auto& st : statuses.take_all()) {
        status = st;
        if (!have_status) first_status = st;
        have_status = true;
      }
      const double rss = vm_rss_mb(pid);
      if (rss < 0) {
        learner_gone = true;
        break;
      }
      rss_peak = std::max(rss_peak, rss);
      rss_end = rss;
      say(fmt::format("{:.0f} {:.1f} {} {} {} {} {} {}", std::chrono::duration<double>(Clock::now() - t0).count(), rss,
                      status.update, status.env_steps, sent, status.chunks_accepted, status.chunks_dropped,
                      status.chunks_rejected));
    }
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  std::this_thread::sleep_for(1500ms);  // the last status
  for (const auto& st : statuses.take_all()) status = st;
  // Stop as launch does: SIGTERM, then SIGKILL after a grace period (a learner that does not stop is a failure).
  learner_process.kill(SIGTERM);
  bool stopped = false;
  for (int i = 0; i < 300 && !stopped; ++i) {
    std::this_thread::sleep_for(100ms);
    stopped = vm_rss_mb(pid) < 0;  // exited (a zombie has no VmRSS)
  }
  if (!stopped) learner_process.kill(SIGKILL);
  const int exit_status = learner_process.wait();
  const std::uint64_t updates = status.update - (have_status ? first_status.update : 0);
  const double ratio =
      static_cast<double>(sent) / static_cast<double>(std::max<std::uint64_t>(status.chunks_accepted, 1));
  say(fmt::format(
      "flood result: {:.0f} s, sent {} chunks ({:.1f}/s, {:.0f} MB/s, {} back-pressure timeouts) = "
      "{:.1f}x the {} accepted ({:.2f}/s); dropped {} rejected {}; updates during the flood {} "
      "(update {} at the end); learner RSS start {:.1f} MB peak {:.1f} MB end {:.1f} MB; learner exit "
      "status {}",
      seconds, sent, static_cast<double>(sent) / seconds, static_cast<double>(sent) * chunk_mb / seconds, timeouts,
      ratio, status.chunks_accepted, static_cast<double>(status.chunks_accepted) / seconds, status.chunks_dropped,
      status.chunks_rejected, updates, status.update, rss_start, rss_peak, rss_end, exit_status));
  int rc_out = 0;
  auto fail = [&](const std::string& why) {
    say("FAIL: " + why);
    rc_out = 1;
  };
  if (learner_gone) fail(fmt::format("the learner died during the flood; see {}", log.string()));
  if (!stopped) fail(fmt::format("the learner did not exit within 30 s of SIGTERM (killed); see {}", log.string()));
  if (a.max_rss_mb > 0 && rss_peak > a.max_rss_mb)
    fail(fmt::format("peak RSS {:.1f} MB > --max-rss-mb {:.1f}", rss_peak, a.max_rss_mb));
  if (a.min_flood_ratio > 0 && ratio < a.min_flood_ratio)
    fail(fmt::format("sent only {:.1f}x the accepted chunks < --min-flood-ratio {:.1f}", ratio, a.min_flood_ratio));
  if (a.min_updates > 0 && updates < static_cast<std::uint64_t>(a.min_updates))
    fail(fmt::format("{} updates during the flood < --min-updates {}", updates, a.min_updates));
  if (status.chunks_rejected > 0) fail(fmt::format("{} chunks rejected", status.chunks_rejected));
  if (rc_out == 0) std::filesystem::remove_all(run_dir);
  return rc_out;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args a = parse(argc, argv);
    if (a.mode == "weights") return a.child ? weights_actor(a) : weights_learner(a);
    if (a.mode == "trajectory") return a.child ? trajectory_actor(a) : trajectory_learner(a);
    return flood(a);
  } catch (const UsageError& e) {
    std::fprintf(stderr,
                 "surveyor_transport_bench: %s\nusage: %s weights|trajectory|flood [options]  (see the "
                 "header of bench/transport_bench.cpp)\n",
                 e.what(), argv[0]);
    return 64;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "surveyor_transport_bench: %s\n", e.what());
    return 1;
  }
}
