#include "predictor_service/predictor_client.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>

#include <fmt/format.h>

#include "common/dds/participant.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/run_scope.hpp"
#include "common/dds/writer.hpp"
#include "common/wire/topics.hpp"
#include "common/wire/validation.hpp"

namespace surveyor::predictor_service {
namespace {

std::string default_client_id() {
  static std::atomic<int> counter{0};
  char host[64] = {};
  if (::gethostname(host, sizeof(host) - 1) != 0 || host[0] == '\0') std::snprintf(host, sizeof(host), "host");
  return fmt::format("{}-{}-{}", host, ::getpid(), counter.fetch_add(1));
}

ClientOptions checked(ClientOptions o) {
  if (o.client_id.empty()) o.client_id = default_client_id();
  if (o.client_id.size() > wire::kMaxIdLength) {
    throw std::invalid_argument(
        fmt::format("predictor client id of {} characters: at most {}", o.client_id.size(), wire::kMaxIdLength));
  }
  if (o.timeout.count() <= 0) throw std::invalid_argument("predictor client timeout must be positive");
  dds::check_run_name(o.run);
  return o;
}

}  // namespace

struct PredictorClient::Dds {
  explicit Dds(const std::string& run)
      : scope(participant, run),
        requests(scope, dds::request_reply_qos()),
        replies(scope, dds::request_reply_qos(), dds::TakeMode::kLoan) {}
  dds::Participant participant;
  dds::RunScope scope;
  dds::Writer<wire::PredictRequestTopic> requests;
  dds::Reader<wire::PredictReplyTopic> replies;
};

PredictorClient::PredictorClient(ClientOptions options)
    : options_(checked(std::move(options))), dds_(std::make_unique<Dds>(options_.run)) {}

PredictorClient::~PredictorClient() = default;

bool PredictorClient::service_matched() const {
  return dds_->requests.matched_readers() > 0 && dds_->replies.matched_writers() > 0;
}

std::optional<wire::PredictReply> PredictorClient::exchange(wire::PredictRequest request) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + options_.timeout;
  request.client_id = options_.client_id;
  request.request_id = next_request_++;
  const auto left = [&] { return std::max(Clock::duration::zero(), deadline - Clock::now()); };
  if (!service_matched()) {
    // Discovery: a request written before the service's reader matches is lost (volatile topic).
    (void)dds_->requests.wait_for_readers(1, left());
    (void)dds_->replies.wait_for_writers([](const auto& r) { return r.matched_writers() > 0; }, left());
    if (!service_matched()) {
      ++timeouts_;
      last_error_ = fmt::format("no surveyor-predictor in run '{}' (none matched within {} ms)", options_.run,
                                options_.timeout.count());
      return std::nullopt;
    }
  }
  if (!dds_->requests.try_publish(request)) {
    ++timeouts_;
    last_error_ = "the service's request queue is full (write timed out)";
    return std::nullopt;
  }
  while (Clock::now() < deadline) {
    if (!dds_->replies.wait_for_data(left())) break;
    for (wire::PredictReply& reply : dds_->replies.take_all()) {
      // Other clients' replies and late replies to earlier (timed-out) requests are dropped.
      if (reply.client_id == request.client_id && reply.request_id == request.request_id) return std::move(reply);
    }
  }
  ++timeouts_;
  last_error_ = fmt::format("no reply from surveyor-predictor in run '{}' within {} ms (request {})", options_.run,
                            options_.timeout.count(), request.request_id);
  return std::nullopt;
}

std::optional<std::vector<float>> PredictorClient::try_predict(std::span<const std::uint8_t> cells, int width,
                                                               int height) {
  if (width <= 0 || height <= 0 || cells.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw std::invalid_argument(
        fmt::format("PredictorClient::predict: {} cells for a {} x {} map", cells.size(), width, height));
  }
  wire::PredictRequest request;
  request.width = static_cast<std::uint32_t>(width);
  request.height = static_cast<std::uint32_t>(height);
  request.cells.assign(cells.begin(), cells.end());
  std::optional<wire::PredictReply> reply = exchange(std::move(request));
  if (!reply) return std::nullopt;
  switch (reply->status) {
    case wire::PredictStatus::kOk: break;
    case wire::PredictStatus::kBadRequest:
      throw std::invalid_argument("surveyor-predictor refused the request: " + reply->error);
    default:
      last_error_ =
          fmt::format("surveyor-predictor answered status {}: {}", static_cast<int>(reply->status), reply->error);
      return std::nullopt;
  }
  if (const wire::Validation v = wire::validate_predict_reply(*reply);
      v || reply->width != static_cast<std::uint32_t>(width) || reply->height != static_cast<std::uint32_t>(height)) {
    last_error_ = "malformed reply from surveyor-predictor" + (v ? ": " + v->detail : std::string(" (map size)"));
    return std::nullopt;
  }
  model_version_ = reply->model_version;
  service_time_us_ = reply->service_time_us;
  std::vector<float> p(reply->probabilities.size());
  std::transform(reply->probabilities.begin(), reply->probabilities.end(), p.begin(), wire::dequantize_probability);
  return p;
}

std::vector<float> PredictorClient::predict(std::span<const std::uint8_t> cells, int width, int height) {
  std::optional<std::vector<float>> p = try_predict(cells, width, height);
  if (!p) throw PredictorUnavailable(last_error_);
  return std::move(*p);
}

}  // namespace surveyor::predictor_service
