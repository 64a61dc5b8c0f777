// surveyor-predictor: the map predictor as a DDS service (predictor_service/service.hpp, docs/PREDICTOR.md).
//   surveyor-predictor --checkpoint FILE [--run NAME] [--max-batch N] [--max-wait-ms M] [--threads T]
//                      [--max-side S] [--stats-seconds S]
// Needs CYCLONEDDS_URI (deploy/cyclonedds/loopback.xml on one machine). SIGINT/SIGTERM: final stats, exit 0.
#include <chrono>
#include <string>

#include <spdlog/cfg/env.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "learner/stop_signal.hpp"
#include "predictor_service/service.hpp"

int main(int argc, char** argv) {
  using namespace surveyor;
  spdlog::cfg::load_env_levels();
  CLI::App app{"surveyor-predictor: map predictions over DDS, batched, with hot reload of the checkpoint"};
  std::string checkpoint;
  predictor_service::ServiceOptions o;
  double max_wait_ms = 2.0;
  double stats_seconds = 10.0;
  app.add_option("--checkpoint", checkpoint, "map predictor checkpoint (reloaded when the file changes)")->required();
  app.add_option("--run", o.run, "run name (the DDS partition; clients must use the same)")->capture_default_str();
  app.add_option("--max-batch", o.limits.max_batch, "maps per forward pass (1: batching off)")->capture_default_str();
  app.add_option("--max-wait-ms", max_wait_ms, "how long a batch's first request waits for more")
      ->capture_default_str();
  app.add_option("--threads", o.threads, "threads of the forward pass")->capture_default_str();
  app.add_option("--max-side", o.limits.max_side, "larger maps get PREDICT_BAD_REQUEST")->capture_default_str();
  app.add_option("--stats-seconds", stats_seconds, "period of the stats line (0: only at exit)")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (!(max_wait_ms >= 0.0) || max_wait_ms > 10000.0) {
      throw std::invalid_argument("--max-wait-ms " + std::to_string(max_wait_ms) + ": must be in [0, 10000]");
    }
    if (!(stats_seconds >= 0.0)) throw std::invalid_argument("--stats-seconds: must be >= 0");
    o.checkpoint = checkpoint;
    o.max_wait = std::chrono::microseconds(static_cast<std::int64_t>(max_wait_ms * 1000.0));
    o.stats_interval = std::chrono::milliseconds(static_cast<std::int64_t>(stats_seconds * 1000.0));
    learner::install_stop_handlers();
    predictor_service::PredictorService service(o);
    service.run(learner::stop_flag());
    return 0;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}
