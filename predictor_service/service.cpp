#include "predictor_service/service.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/dds/participant.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/run_scope.hpp"
#include "common/dds/writer.hpp"
#include "common/wire/topics.hpp"
#include "common/wire/validation.hpp"

namespace surveyor::predictor_service {
namespace {

wire::PredictReply reply_for(const wire::PredictRequest& r, std::uint64_t model_version) {
  wire::PredictReply reply;
  reply.client_id = r.client_id;
  reply.request_id = r.request_id;
  reply.width = r.width;
  reply.height = r.height;
  reply.model_version = model_version;
  return reply;
}

std::uint32_t micros_since(Clock::time_point t) {
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t).count();
  return static_cast<std::uint32_t>(std::clamp<std::int64_t>(us, 0, UINT32_MAX));
}

// A client id fit for a log line (it may be the malformed field).
std::string printable(const std::string& id) {
  std::string out = id.substr(0, 64);
  for (char& c : out) {
    if (c < 0x20 || c > 0x7e) c = '?';
  }
  return out;
}

}  // namespace

std::string format_stats(const ServiceStats& s) {
  return fmt::format(
      "requests {} replies {} batches {} mean batch {:.2f} bad {} overloaded {} internal {} unsent {} reloads {} "
      "(failed {}) model v{}",
      s.requests, s.replies, s.batches, s.mean_batch(), s.bad_requests, s.overloaded, s.internal_errors, s.unsent,
      s.reloads, s.reload_failures, s.model_version);
}

std::optional<std::string> refuse_reason(const wire::PredictRequest& r, const BatchLimits& limits) {
  if (const wire::Validation v = wire::validate_predict_request(r)) {
    return fmt::format("{}: {}", wire::to_string(v->reason), v->detail);
  }
  if (r.width > limits.max_side || r.height > limits.max_side) {
    return fmt::format("oversized: map {} x {} exceeds this service's max side {}", r.width, r.height, limits.max_side);
  }
  return std::nullopt;
}

void answer_requests(const std::vector<Pending>& pending, predict::Predictor& predictor, std::uint64_t model_version,
                     const BatchLimits& limits, ServiceStats& stats, std::vector<wire::PredictReply>& out) {
  if (limits.max_batch < 1) throw std::invalid_argument("answer_requests: max_batch must be >= 1");
  stats.requests += pending.size();
  // Valid requests grouped by map size, in order of arrival within a group.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<const Pending*>> groups;
  std::size_t accepted = 0;
  for (const Pending& p : pending) {
    if (auto why = refuse_reason(p.request, limits)) {
      wire::PredictReply reply = reply_for(p.request, model_version);
      reply.status = wire::PredictStatus::kBadRequest;
      reply.error = std::move(*why);
      reply.service_time_us = micros_since(p.dequeued);
      spdlog::warn("predictor: bad request {} from '{}': {}", p.request.request_id, printable(p.request.client_id),
                   reply.error);
      ++stats.bad_requests;
      out.push_back(std::move(reply));
      continue;
    }
    if (accepted == limits.max_pending) {
      wire::PredictReply reply = reply_for(p.request, model_version);
      reply.status = wire::PredictStatus::kOverloaded;
      reply.error = fmt::format("overloaded: more than {} requests waiting", limits.max_pending);
      reply.service_time_us = micros_since(p.dequeued);
      ++stats.overloaded;
      out.push_back(std::move(reply));
      continue;
    }
    ++accepted;
    groups[{p.request.width, p.request.height}].push_back(&p);
  }
  std::vector<std::uint8_t> cells;
  std::vector<float> probabilities;
  for (const auto& [size, group] : groups) {
    const auto [width, height] = size;
    const std::size_t n_cells = std::size_t{width} * height;
    for (std::size_t begin = 0; begin < group.size(); begin += static_cast<std::size_t>(limits.max_batch)) {
      const std::size_t end = std::min(group.size(), begin + static_cast<std::size_t>(limits.max_batch));
      const int batch = static_cast<int>(end - begin);
      cells.clear();
      for (std::size_t i = begin; i < end; ++i) {
        cells.insert(cells.end(), group[i]->request.cells.begin(), group[i]->request.cells.end());
      }
      std::string failure;
      try {
        predictor.predict_batch(cells, batch, static_cast<int>(width), static_cast<int>(height), probabilities);
        ++stats.batches;
      } catch (const std::exception& e) {
        failure = e.what();
        spdlog::error("predictor: forward pass of {} map(s) of {} x {} failed: {}", batch, width, height, failure);
      }
      for (std::size_t i = begin; i < end; ++i) {
        wire::PredictReply reply = reply_for(group[i]->request, model_version);
        if (failure.empty()) {
          const float* p = probabilities.data() + (i - begin) * n_cells;
          reply.probabilities.resize(n_cells);
          std::transform(p, p + n_cells, reply.probabilities.begin(), wire::quantize_probability);
          ++stats.answered;
        } else {
          reply.status = wire::PredictStatus::kInternalError;
          reply.error = "forward pass failed: " + failure;
          ++stats.internal_errors;
        }
        reply.service_time_us = micros_since(group[i]->dequeued);
        out.push_back(std::move(reply));
      }
    }
  }
}

FileStamp stamp_of(const std::filesystem::path& path) {
  std::error_code ec;
  FileStamp s;
  s.size = std::filesystem::file_size(path, ec);
  if (ec) return {};
  s.mtime = std::filesystem::last_write_time(path, ec);
  if (ec) return {};
  s.exists = true;
  return s;
}

struct PredictorService::Dds {
  explicit Dds(const std::string& run)
      : scope(participant, run),
        requests(scope, dds::request_reply_qos(), dds::TakeMode::kLoan),
        replies(scope, dds::request_reply_qos()) {}
  dds::Participant participant;
  dds::RunScope scope;
  dds::Reader<wire::PredictRequestTopic> requests;
  dds::Writer<wire::PredictReplyTopic> replies;
};

namespace {
ServiceOptions checked(ServiceOptions o) {
  if (o.limits.max_batch < 1)
    throw std::invalid_argument(fmt::format("--max-batch {}: must be >= 1", o.limits.max_batch));
  if (o.max_wait.count() < 0) throw std::invalid_argument("--max-wait-ms: must be >= 0");
  if (o.threads < 1) throw std::invalid_argument(fmt::format("--threads {}: must be >= 1", o.threads));
  if (o.limits.max_side < 1 || o.limits.max_side > wire::kMaxPredictSide) {
    throw std::invalid_argument(
        fmt::format("--max-side {}: must be in [1, {}]", o.limits.max_side, wire::kMaxPredictSide));
  }
  if (o.reload_interval.count() <= 0) throw std::invalid_argument("reload interval must be positive");
  return o;
}
}  // namespace

PredictorService::PredictorService(ServiceOptions options)
    : options_(checked(std::move(options))),
      predictor_(predict::Predictor::load(options_.checkpoint, options_.threads)),
      stamp_(stamp_of(options_.checkpoint)) {
  stats_.model_version = 1;
  dds_ = std::make_unique<Dds>(options_.run);
  spdlog::info("predictor: serving {} (model v1) in run '{}': max batch {}, max wait {} us, {} thread(s)",
               options_.checkpoint.string(), options_.run, options_.limits.max_batch, options_.max_wait.count(),
               options_.threads);
}

PredictorService::~PredictorService() = default;

ServiceStats PredictorService::stats() const {
  std::lock_guard lock(stats_mutex_);
  return stats_;
}

bool PredictorService::check_reload() {
  const FileStamp now = stamp_of(options_.checkpoint);
  if (now == stamp_) return false;
  stamp_ = now;  // a file that fails to load is retried only once it changes again
  if (!now.exists) {
    spdlog::error("predictor: checkpoint {} is gone; still serving model v{}", options_.checkpoint.string(),
                  stats().model_version);
    return false;
  }
  try {
    predict::Predictor fresh = predict::Predictor::load(options_.checkpoint, options_.threads);
    predictor_ = std::move(fresh);
    std::lock_guard lock(stats_mutex_);
    ++stats_.reloads;
    ++stats_.model_version;
    spdlog::info("predictor: reloaded {} as model v{}", options_.checkpoint.string(), stats_.model_version);
    return true;
  } catch (const std::exception& e) {
    std::lock_guard lock(stats_mutex_);
    ++stats_.reload_failures;
    spdlog::error("predictor: reload of {} failed, still serving model v{}: {}", options_.checkpoint.string(),
                  stats_.model_version, e.what());
    return false;
  }
}

void PredictorService::run(const std::atomic<bool>& stop) {
  using std::chrono::milliseconds;
  auto next_reload = Clock::now() + options_.reload_interval;
  auto next_stats = Clock::now() + options_.stats_interval;
  std::vector<Pending> pending;
  std::vector<wire::PredictReply> replies;
  // Clients seen in the last second: each sends one request at a time, so once every recently active
  // client has a request pending, waiting longer cannot grow the batch (a lone client never waits).
  std::unordered_map<std::string, Clock::time_point> last_seen;
  const auto active_clients = [&](Clock::time_point t) {
    std::erase_if(last_seen, [&](const auto& entry) { return t - entry.second > std::chrono::seconds{1}; });
    return std::max<std::size_t>(1, last_seen.size());
  };
  const auto take = [&](Clock::time_point t) {
    for (wire::PredictRequest& r : dds_->requests.take_all()) {
      if (r.client_id.size() <= wire::kMaxIdLength) last_seen[r.client_id] = t;
      pending.push_back({std::move(r), t});
    }
  };
  while (!stop.load()) {
    auto now = Clock::now();
    auto wake = std::min(next_reload, now + milliseconds{200});
    if (options_.stats_interval.count() > 0) wake = std::min(wake, next_stats);
    if (dds_->requests.wait_for_data(std::max(Clock::duration::zero(), wake - now))) {
      pending.clear();
      take(Clock::now());
      // Collect more of the same burst for up to max_wait after the first request (batching).
      const auto deadline = Clock::now() + options_.max_wait;
      const std::size_t want =
          std::min(static_cast<std::size_t>(options_.limits.max_batch), active_clients(Clock::now()));
      while (!pending.empty() && pending.size() < want) {
        now = Clock::now();
        if (now >= deadline || !dds_->requests.wait_for_data(deadline - now)) break;
        take(Clock::now());
      }
      if (!pending.empty()) {
        replies.clear();
        const std::uint64_t version = stats().model_version;
        ServiceStats delta;
        answer_requests(pending, predictor_, version, options_.limits, delta, replies);
        for (const wire::PredictReply& reply : replies) {
          if (dds_->replies.try_publish(reply)) {
            ++delta.replies;
          } else {
            ++delta.unsent;
          }
        }
        std::lock_guard lock(stats_mutex_);
        stats_.requests += delta.requests;
        stats_.replies += delta.replies;
        stats_.answered += delta.answered;
        stats_.batches += delta.batches;
        stats_.bad_requests += delta.bad_requests;
        stats_.internal_errors += delta.internal_errors;
        stats_.overloaded += delta.overloaded;
        stats_.unsent += delta.unsent;
      }
    }
    now = Clock::now();
    if (now >= next_reload) {
      check_reload();
      next_reload = Clock::now() + options_.reload_interval;
    }
    if (options_.stats_interval.count() > 0 && now >= next_stats) {
      spdlog::info("predictor: {}", format_stats(stats()));
      next_stats = now + options_.stats_interval;
    }
  }
  spdlog::info("predictor: stopping: {}", format_stats(stats()));
}

}  // namespace surveyor::predictor_service
