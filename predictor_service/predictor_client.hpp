#pragma once
// PredictorClient: asks a surveyor-predictor service (service.hpp) for a prediction over DDS, with the call
// shape of predict::Predictor::predict, and tells the caller when the service cannot answer.
//
//   PredictorClient client({.run = "eval", .timeout = std::chrono::milliseconds{500}});
//   if (auto p = client.try_predict(cells, width, height)) { ...use *p as Predictor::predict's result... }
//   else { spdlog::warn("predictor service unavailable ({}): planning without prediction", client.last_error()); }
//
// Each call sends one request and waits up to `timeout` for the reply with its request id (first, while
// the service is not yet matched, for discovery, within the same timeout). No reply in time (no service in
// the run, a service restarting or killed, a lost reply) is "unavailable": try_predict returns nullopt,
// predict() throws PredictorUnavailable. A later call tries again, so a client recovers by itself once a
// service is back. An error reply (PREDICT_BAD_REQUEST: the caller's map is wrong) throws
// std::invalid_argument with the service's message; the other error statuses count as unavailable.
// A client is used from one thread at a time; it owns its own DDS participant.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/wire/messages.hpp"

namespace surveyor::predictor_service {

class PredictorUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ClientOptions {
  std::string run = "default";
  std::string client_id{};  // empty: "<host>-<pid>-<n>"
  std::chrono::milliseconds timeout{1000};
};

class PredictorClient {
 public:
  // Joins the run's partition (needs CYCLONEDDS_URI). Throws std::invalid_argument for a bad run name,
  // client id or timeout.
  explicit PredictorClient(ClientOptions options);
  ~PredictorClient();
  PredictorClient(const PredictorClient&) = delete;
  PredictorClient& operator=(const PredictorClient&) = delete;

  // P(obstacle) per cell [height * width], dequantized (within 1/510 of the service's model output).
  [[nodiscard]] std::vector<float> predict(std::span<const std::uint8_t> cells, int width, int height);
  // As predict(), with nullopt instead of PredictorUnavailable (why: last_error()).
  [[nodiscard]] std::optional<std::vector<float>> try_predict(std::span<const std::uint8_t> cells, int width,
                                                              int height);

  // The raw exchange: sends `request` (client_id and request_id are set here) and returns the reply with
  // its request id, or nullopt on timeout. Does not check the status. Does not validate the request
  // either, so tests can send malformed ones.
  [[nodiscard]] std::optional<wire::PredictReply> exchange(wire::PredictRequest request);

  // True once a service's request reader and reply writer are matched (discovery done, service alive).
  [[nodiscard]] bool service_matched() const;
  [[nodiscard]] const std::string& client_id() const { return options_.client_id; }
  [[nodiscard]] const std::string& last_error() const { return last_error_; }
  // Of the latest PREDICT_OK reply (0 before the first).
  [[nodiscard]] std::uint64_t model_version() const { return model_version_; }
  [[nodiscard]] std::uint32_t last_service_time_us() const { return service_time_us_; }
  [[nodiscard]] std::uint64_t timeouts() const { return timeouts_; }

 private:
  struct Dds;
  ClientOptions options_;
  std::unique_ptr<Dds> dds_;
  std::uint64_t next_request_ = 1;
  std::string last_error_;
  std::uint64_t model_version_ = 0;
  std::uint32_t service_time_us_ = 0;
  std::uint64_t timeouts_ = 0;
};

}  // namespace surveyor::predictor_service
