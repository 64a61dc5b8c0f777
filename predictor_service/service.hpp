#pragma once
// surveyor-predictor: the map predictor served over DDS (docs/PREDICTOR.md, "Service").
//
//   PredictorService service({.checkpoint = "deploy/models/predictor_d1.safetensors", .run = "eval"});
//   std::atomic<bool> stop{false};
//   service.run(stop);  // until stop is set (another thread, or a signal handler's flag)
//
// Requests (wire::PredictRequest on PredictRequestTopic in the run's partition) are validated, the ones of
// the same map size taken within max_wait of the first are answered by one predict_batch forward pass (at
// most max_batch maps each; the wait ends early once every client active in the last second has a request
// pending, so a lone client never waits), and each gets a wire::PredictReply: probabilities quantized to octets, the
// model version and the service time. A malformed or oversized request gets a PREDICT_BAD_REQUEST reply
// with the reason, is counted and logged, and changes nothing else. The checkpoint file is watched (mtime
// and size, every reload_interval): a changed file is loaded and model_version bumped; a file that fails to
// load leaves the old model serving (logged, counted, retried when the file changes again).
//
// answer_requests() is the part without DDS (validation, grouping, forward passes), for in-process tests.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "common/predict/predictor.hpp"
#include "common/wire/messages.hpp"

namespace surveyor::predictor_service {

using Clock = std::chrono::steady_clock;

struct BatchLimits {
  int max_batch = 8;              // maps per forward pass (1 = batching off)
  std::uint32_t max_side = 1024;  // wider or taller maps are refused (PREDICT_BAD_REQUEST, "oversized")
  std::size_t max_pending = 256;  // valid requests answered per round; the rest get PREDICT_OVERLOADED
};

struct ServiceOptions {
  std::filesystem::path checkpoint{};
  std::string run = "default";
  BatchLimits limits{};
  std::chrono::microseconds max_wait{2000};  // how long the first request of a batch may wait for more
  int threads = 1;                           // threads of the forward pass
  std::chrono::milliseconds reload_interval{1000};
  std::chrono::milliseconds stats_interval{10000};  // 0: no periodic stats line
};

struct ServiceStats {
  std::uint64_t requests = 0;         // received (valid or not)
  std::uint64_t replies = 0;          // written
  std::uint64_t answered = 0;         // PREDICT_OK replies
  std::uint64_t batches = 0;          // forward passes
  std::uint64_t bad_requests = 0;     // PREDICT_BAD_REQUEST replies
  std::uint64_t internal_errors = 0;  // PREDICT_INTERNAL_ERROR replies (a forward pass threw)
  std::uint64_t overloaded = 0;       // PREDICT_OVERLOADED replies (over max_pending in one round)
  std::uint64_t unsent = 0;           // replies the writer could not deliver in time
  std::uint64_t reloads = 0;          // checkpoints reloaded
  std::uint64_t reload_failures = 0;  // changed checkpoints that failed to load (the old model kept serving)
  std::uint64_t model_version = 0;
  [[nodiscard]] double mean_batch() const {
    return batches == 0 ? 0.0 : static_cast<double>(answered) / static_cast<double>(batches);
  }
};

// "requests N replies N batches N mean batch X bad N overloaded N internal N unsent N reloads N (failed N)
// model vN".
[[nodiscard]] std::string format_stats(const ServiceStats& stats);

// A request as taken from DDS, with the time it was taken (service_time_us counts from there).
struct Pending {
  wire::PredictRequest request;
  Clock::time_point dequeued;
};

// Answers every pending request: a reply per request (in the order of `pending` within each outcome:
// refused and overloaded ones first, then the answered ones by map size), appended to `out`. Valid requests
// of one map size are predicted together, max_batch at a time; valid requests past the first max_pending
// get PREDICT_OVERLOADED. Counts into `stats`; never throws on bad requests.
void answer_requests(const std::vector<Pending>& pending, predict::Predictor& predictor, std::uint64_t model_version,
                     const BatchLimits& limits, ServiceStats& stats, std::vector<wire::PredictReply>& out);

// Why a request is refused (nullopt: it is fine): the wire validation, then the service's max_side.
[[nodiscard]] std::optional<std::string> refuse_reason(const wire::PredictRequest& request, const BatchLimits& limits);

// The checkpoint file's identity for hot reload: size and mtime.
struct FileStamp {
  std::uintmax_t size = 0;
  std::filesystem::file_time_type mtime{};
  bool exists = false;
  friend bool operator==(const FileStamp&, const FileStamp&) = default;
};
[[nodiscard]] FileStamp stamp_of(const std::filesystem::path& path);

class PredictorService {
 public:
  // Loads the checkpoint (throws std::runtime_error naming the file) and joins the run's DDS partition
  // (needs CYCLONEDDS_URI). Throws std::invalid_argument naming a bad option.
  explicit PredictorService(ServiceOptions options);
  ~PredictorService();
  PredictorService(const PredictorService&) = delete;
  PredictorService& operator=(const PredictorService&) = delete;

  // Serves until `stop` is set (checked at least every 200 ms), then logs the final stats line.
  void run(const std::atomic<bool>& stop);

  // A consistent snapshot; callable from any thread while run() runs.
  [[nodiscard]] ServiceStats stats() const;
  // Checks the checkpoint file now (run() does it every reload_interval); true when a new model was loaded.
  bool check_reload();

 private:
  struct Dds;
  ServiceOptions options_;
  predict::Predictor predictor_;
  FileStamp stamp_;
  mutable std::mutex stats_mutex_;
  ServiceStats stats_;
  std::unique_ptr<Dds> dds_;
};

}  // namespace surveyor::predictor_service
