// The predictor service in one process: answer_requests (validation, grouping by map size, batch limits,
// reply contents against the local Predictor), hot reload of the checkpoint file, and PredictorService +
// PredictorClient over DDS (concurrent clients batched, a client with no service times out).
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "common/predict/predictor.hpp"
#include "common/wire/validation.hpp"
#include "predictor_service/predictor_client.hpp"
#include "predictor_service/service.hpp"
#include "tests/predictor_service/service_test_support.hpp"
#include "tests/support/temp_dir.hpp"

namespace surveyor::predictor_service {
namespace {

using namespace std::chrono_literals;

std::string private_run() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string(info->test_suite_name()) + "." + info->name() + "-" + std::to_string(::getpid());
}

Pending request(std::string client, std::uint64_t id, int width, int height, std::uint32_t seed) {
  Pending p;
  p.request.client_id = std::move(client);
  p.request.request_id = id;
  p.request.width = static_cast<std::uint32_t>(width);
  p.request.height = static_cast<std::uint32_t>(height);
  p.request.cells = testing::random_cells(width, height, seed);
  p.dequeued = Clock::now();
  return p;
}

TEST(PredictorService, AnswersEachRequestBatchedBySizeAndRefusesMalformedOnes) {
  testing::TempDir dir;
  const auto ckpt = dir.file("p.safetensors");
  testing::write_tiny_predictor(ckpt, 1);
  predict::Predictor service_model = predict::Predictor::load(ckpt);
  predict::Predictor local = predict::Predictor::load(ckpt);

  std::vector<Pending> pending;
  pending.push_back(request("a", 1, 16, 16, 1));
  pending.push_back(request("b", 7, 12, 20, 2));  // another size: its own forward pass
  pending.push_back(request("c", 3, 16, 16, 3));
  Pending short_cells = request("d", 9, 16, 16, 4);
  short_cells.request.cells.pop_back();
  pending.push_back(short_cells);
  pending.push_back(request("e", 4, 16, 16, 5));
  Pending bad_code = request("f", 5, 8, 8, 6);
  bad_code.request.cells[3] = 77;
  pending.push_back(bad_code);
  pending.push_back(request("g", 6, 40, 8, 7));  // wider than max_side 32
  pending.push_back(request("", 8, 8, 8, 8));    // no client id

  ServiceStats stats;
  std::vector<wire::PredictReply> replies;
  answer_requests(pending, service_model, 42, {.max_batch = 2, .max_side = 32}, stats, replies);
  ASSERT_EQ(replies.size(), pending.size());
  // 16 x 16: 3 requests in batches of at most 2 -> 2 passes; 12 x 20: 1 pass.
  EXPECT_EQ(stats.batches, 3U);
  EXPECT_EQ(stats.requests, 8U);
  EXPECT_EQ(stats.answered, 4U);
  EXPECT_EQ(stats.bad_requests, 4U);
  EXPECT_DOUBLE_EQ(stats.mean_batch(), 4.0 / 3.0);
  for (const Pending& p : pending) {
    const auto it = std::find_if(replies.begin(), replies.end(), [&](const wire::PredictReply& r) {
      return r.client_id == p.request.client_id && r.request_id == p.request.request_id;
    });
    ASSERT_NE(it, replies.end()) << p.request.client_id;
    EXPECT_EQ(it->model_version, 42U);
    EXPECT_EQ(it->width, p.request.width);
    EXPECT_EQ(it->height, p.request.height);
    const bool malformed = p.request.client_id == "d" || p.request.client_id == "f" || p.request.client_id == "g" ||
                           p.request.client_id.empty();
    if (malformed) {
      EXPECT_EQ(it->status, wire::PredictStatus::kBadRequest) << p.request.client_id;
      EXPECT_FALSE(it->error.empty());
      EXPECT_TRUE(it->probabilities.empty());
      continue;
    }
    ASSERT_EQ(it->status, wire::PredictStatus::kOk) << it->error;
    EXPECT_TRUE(it->error.empty());
    EXPECT_FALSE(wire::validate_predict_reply(*it).has_value());
    const auto expected =
        local.predict(p.request.cells, static_cast<int>(p.request.width), static_cast<int>(p.request.height));
    testing::expect_close(testing::dequantized(*it), expected, p.request.client_id);
  }
  const auto reply_of = [&](const char* id) {
    return *std::find_if(replies.begin(), replies.end(), [&](const auto& r) { return r.client_id == id; });
  };
  EXPECT_NE(reply_of("d").error.find("cells"), std::string::npos) << reply_of("d").error;
  EXPECT_NE(reply_of("f").error.find("outside"), std::string::npos) << reply_of("f").error;
  EXPECT_NE(reply_of("g").error.find("oversized"), std::string::npos) << reply_of("g").error;
  EXPECT_NE(format_stats(stats).find("mean batch 1.33"), std::string::npos) << format_stats(stats);

  // Batching off: one pass per valid request.
  ServiceStats single;
  replies.clear();
  answer_requests(pending, service_model, 1, {.max_batch = 1, .max_side = 32}, single, replies);
  EXPECT_EQ(single.batches, 4U);
  EXPECT_THROW(answer_requests(pending, service_model, 1, {.max_batch = 0}, single, replies), std::invalid_argument);

  // More valid requests than max_pending: the first ones are answered, the rest told the service is overloaded.
  ServiceStats busy;
  replies.clear();
  answer_requests(pending, service_model, 1, {.max_batch = 8, .max_side = 32, .max_pending = 2}, busy, replies);
  EXPECT_EQ(busy.answered, 2U);
  EXPECT_EQ(busy.overloaded, 2U);
  EXPECT_EQ(busy.bad_requests, 4U);
  const auto overloaded = std::count_if(replies.begin(), replies.end(), [](const wire::PredictReply& r) {
    return r.status == wire::PredictStatus::kOverloaded && r.error.find("overloaded") != std::string::npos;
  });
  EXPECT_EQ(overloaded, 2);
}

TEST(PredictorService, ReloadsAChangedCheckpointAndKeepsTheOldModelWhenTheNewFileIsBad) {
  testing::TempDir dir;
  const auto ckpt = dir.file("p.safetensors");
  const auto other = dir.file("other.safetensors");
  testing::write_tiny_predictor(ckpt, 1);
  testing::write_tiny_predictor(other, 2);
  PredictorService service({.checkpoint = ckpt, .run = private_run()});
  EXPECT_EQ(service.stats().model_version, 1U);
  EXPECT_FALSE(service.check_reload());  // unchanged
  std::filesystem::copy_file(other, ckpt, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::last_write_time(ckpt, std::filesystem::last_write_time(ckpt) + 1s);  // coarse-mtime filesystems
  EXPECT_TRUE(service.check_reload());
  EXPECT_EQ(service.stats().model_version, 2U);
  EXPECT_EQ(service.stats().reloads, 1U);
  testing::TempDir scratch;
  (void)scratch.write("garbage", "not a checkpoint");
  std::filesystem::copy_file(scratch.file("garbage"), ckpt, std::filesystem::copy_options::overwrite_existing);
  EXPECT_FALSE(service.check_reload());
  EXPECT_EQ(service.stats().model_version, 2U);
  EXPECT_EQ(service.stats().reload_failures, 1U);
  EXPECT_FALSE(service.check_reload());  // the same bad file is not retried
  EXPECT_EQ(service.stats().reload_failures, 1U);
}

TEST(PredictorService, RefusesBadOptionsAndAMissingCheckpoint) {
  testing::TempDir dir;
  const auto ckpt = dir.file("p.safetensors");
  testing::write_tiny_predictor(ckpt, 1);
  EXPECT_THROW(PredictorService({.checkpoint = ckpt, .run = private_run(), .limits = {.max_batch = 0}}),
               std::invalid_argument);
  EXPECT_THROW(PredictorService({.checkpoint = ckpt, .run = private_run(), .threads = 0}), std::invalid_argument);
  try {
    PredictorService s({.checkpoint = dir.file("missing.safetensors"), .run = private_run()});
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.safetensors"), std::string::npos) << e.what();
  }
}

TEST(PredictorService, ConcurrentClientsGetBatchedRepliesOverDds) {
  testing::TempDir dir;
  const auto ckpt = dir.file("p.safetensors");
  testing::write_tiny_predictor(ckpt, 3);
  // A long max wait, so that the clients' requests of one round land in one batch even on a loaded host.
  PredictorService service(
      {.checkpoint = ckpt, .run = private_run(), .limits = {.max_batch = 4}, .max_wait = 100ms, .stats_interval = 0ms});
  std::atomic<bool> stop{false};
  std::thread server([&] { service.run(stop); });
  predict::Predictor local = predict::Predictor::load(ckpt);
  constexpr std::size_t kClients = 4;
  constexpr std::size_t kRounds = 5;
  std::vector<std::vector<std::uint8_t>> maps;
  std::vector<std::vector<float>> expected;
  for (std::size_t i = 0; i < kClients * kRounds; ++i) {
    maps.push_back(testing::random_cells(16, 16, 100 + static_cast<std::uint32_t>(i)));
    expected.push_back(local.predict(maps.back(), 16, 16));
  }
  std::vector<std::unique_ptr<PredictorClient>> clients;
  for (std::size_t c = 0; c < kClients; ++c) {
    clients.push_back(std::make_unique<PredictorClient>(ClientOptions{.run = private_run(), .timeout = 10s}));
  }
  std::vector<std::vector<std::vector<float>>> got(kClients);
  std::vector<std::thread> threads;
  for (std::size_t c = 0; c < kClients; ++c) {
    threads.emplace_back([&, c] {
      for (std::size_t r = 0; r < kRounds; ++r) {
        auto p = clients[c]->try_predict(maps[c * kRounds + r], 16, 16);
        got[c].push_back(p.value_or(std::vector<float>{}));
      }
    });
  }
  for (auto& t : threads) t.join();
  stop = true;
  server.join();
  for (std::size_t c = 0; c < kClients; ++c) {
    ASSERT_EQ(got[c].size(), kRounds);
    for (std::size_t r = 0; r < kRounds; ++r) {
      testing::expect_close(got[c][r], expected[c * kRounds + r], "client " + std::to_string(c));
    }
    EXPECT_EQ(clients[c]->model_version(), 1U);
    EXPECT_EQ(clients[c]->timeouts(), 0U) << clients[c]->last_error();
  }
  const ServiceStats s = service.stats();
  EXPECT_EQ(s.answered, std::uint64_t{kClients * kRounds});
  EXPECT_EQ(s.replies, s.answered);
  // Concurrent requests share forward passes: fewer passes than requests.
  EXPECT_LT(s.batches, s.answered) << format_stats(s);
}

TEST(PredictorClient, TimesOutWithoutAServiceAndSaysWhy) {
  PredictorClient client({.run = private_run(), .timeout = 300ms});
  const auto cells = testing::random_cells(8, 8, 1);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(client.try_predict(cells, 8, 8).has_value());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 3s);
  EXPECT_NE(client.last_error().find("no surveyor-predictor"), std::string::npos) << client.last_error();
  EXPECT_THROW((void)client.predict(cells, 8, 8), PredictorUnavailable);
  EXPECT_EQ(client.timeouts(), 2U);
  EXPECT_THROW((void)client.try_predict(cells, 8, 9), std::invalid_argument);  // 64 cells for 72
  EXPECT_THROW(PredictorClient({.run = "bad*run"}), std::invalid_argument);
}

}  // namespace
}  // namespace surveyor::predictor_service
