// The real surveyor-predictor process with 3 concurrent clients (threads of this test, each its own DDS
// participant): replies equal the local Predictor's, a malformed request gets an error reply and the
// service keeps serving, a SIGKILL mid-run makes the clients time out and a restarted service brings them
// back, copying a second checkpoint over the file switches the replies to the new model version, and
// SIGTERM ends the service with status 0 and its stats line.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

#include <gtest/gtest.h>

#include "common/predict/predictor.hpp"
#include "predictor_service/predictor_client.hpp"
#include "tests/predictor_service/service_test_support.hpp"
#include "tests/support/process.hpp"
#include "tests/support/temp_dir.hpp"

namespace surveyor::predictor_service {
namespace {

using namespace std::chrono_literals;
using testing::ChildProcess;

constexpr std::size_t kClients = 3;
constexpr int kSide = 16;

std::string private_run() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string(info->test_suite_name()) + "." + info->name() + "-" + std::to_string(::getpid());
}

// Every client calls `step(client_index)` until it returns true for all or `timeout` passes (-> false).
bool all_clients_until(const std::function<bool(std::size_t)>& step, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::vector<std::thread> threads;
  std::atomic<std::size_t> done{0};
  for (std::size_t c = 0; c < kClients; ++c) {
    threads.emplace_back([&, c] {
      while (std::chrono::steady_clock::now() < deadline) {
        if (step(c)) {
          ++done;
          return;
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  return done == kClients;
}

TEST(PredictorServiceProcess, ServesThreeClientsSurvivesBadInputRestartsAndReloads) {
  testing::TempDir dir;
  const auto model = dir.file("model.safetensors");
  const auto second = dir.file("second.safetensors");
  testing::write_tiny_predictor(model, 11);
  testing::write_tiny_predictor(second, 12);
  predict::Predictor local_first = predict::Predictor::load(model);
  predict::Predictor local_second = predict::Predictor::load(second);
  const std::string run = private_run();
  const std::vector<std::string> argv{std::string(SURVEYOR_TEST_BIN_DIR) + "/surveyor-predictor",
                                      "--checkpoint",
                                      model.string(),
                                      "--run",
                                      run,
                                      "--max-batch",
                                      "4",
                                      "--max-wait-ms",
                                      "5",
                                      "--stats-seconds",
                                      "1"};
  auto service = std::make_unique<ChildProcess>(argv, dir.file("service-1.log"));

  std::vector<std::unique_ptr<PredictorClient>> clients;
  for (std::size_t c = 0; c < kClients; ++c) {
    clients.push_back(std::make_unique<PredictorClient>(
        ClientOptions{.run = run, .client_id = "client-" + std::to_string(c), .timeout = 1500ms}));
  }
  std::vector<std::vector<std::uint8_t>> maps;
  std::vector<std::vector<float>> first, second_p;
  for (std::size_t c = 0; c < kClients; ++c) {
    maps.push_back(testing::random_cells(kSide, kSide, 50 + static_cast<std::uint32_t>(c)));
    first.push_back(local_first.predict(maps.back(), kSide, kSide));
    second_p.push_back(local_second.predict(maps.back(), kSide, kSide));
  }
  // Answers of the model `expected` within one quantization step, or no answer.
  const auto answered_like = [&](std::size_t c, const std::vector<std::vector<float>>& expected) {
    const auto p = clients[c]->try_predict(maps[c], kSide, kSide);
    if (!p) return false;
    testing::expect_close(*p, expected[c], "client " + std::to_string(c));
    return true;
  };

  // 1. Three concurrent clients, 10 answers each (the first ones may wait for the service to start).
  std::vector<int> answers(kClients, 0);
  ASSERT_TRUE(all_clients_until([&](std::size_t c) { return answered_like(c, first) && ++answers[c] == 10; }, 40s))
      << service->log();
  for (const auto& client : clients) EXPECT_EQ(client->model_version(), 1U);

  // 2. A malformed request (cells for 16 x 15 on a 16 x 16 map): an error reply naming the field; the
  // service keeps serving.
  PredictorClient rogue({.run = run, .client_id = "rogue", .timeout = 5s});
  wire::PredictRequest bad;
  bad.width = kSide;
  bad.height = kSide;
  bad.cells = testing::random_cells(kSide, kSide - 1, 9);
  const auto reply = rogue.exchange(bad);
  ASSERT_TRUE(reply.has_value()) << rogue.last_error() << service->log();
  EXPECT_EQ(reply->status, wire::PredictStatus::kBadRequest);
  EXPECT_NE(reply->error.find("cells"), std::string::npos) << reply->error;
  EXPECT_THROW((void)rogue.predict(testing::random_cells(5000, 1, 1), 5000, 1), std::invalid_argument);  // oversized
  ASSERT_TRUE(all_clients_until([&](std::size_t c) { return answered_like(c, first); }, 20s)) << service->log();
  EXPECT_TRUE(service->running());

  // The periodic stats line (every second) counts both refusals.
  const auto log_deadline = std::chrono::steady_clock::now() + 15s;
  while (service->log().find("bad 2") == std::string::npos && std::chrono::steady_clock::now() < log_deadline) {
    std::this_thread::sleep_for(100ms);
  }
  EXPECT_NE(service->log().find("bad 2"), std::string::npos) << service->log();

  // 3. SIGKILL mid-run: every client times out (and says why) ...
  service->kill(SIGKILL);
  ASSERT_TRUE(service->wait_for_exit(10s).has_value());
  const std::string first_log = service->log();
  ASSERT_TRUE(all_clients_until(
      [&](std::size_t c) { return !clients[c]->try_predict(maps[c], kSide, kSide).has_value(); }, 20s));
  for (const auto& client : clients) {
    EXPECT_GE(client->timeouts(), 1U);
    EXPECT_FALSE(client->last_error().empty());
  }
  // ... and a restarted service brings them all back, with no change on their side.
  service = std::make_unique<ChildProcess>(argv, dir.file("service-2.log"));
  ASSERT_TRUE(all_clients_until([&](std::size_t c) { return answered_like(c, first); }, 40s)) << service->log();

  // 4. Hot reload: a second checkpoint copied over the file; replies switch to model v2 and its output.
  std::filesystem::copy_file(second, model, std::filesystem::copy_options::overwrite_existing);
  ASSERT_TRUE(all_clients_until(
      [&](std::size_t c) {
        const auto p = clients[c]->try_predict(maps[c], kSide, kSide);
        return p.has_value() && clients[c]->model_version() == 2;
      },
      30s))
      << service->log();
  ASSERT_TRUE(all_clients_until(
      [&](std::size_t c) { return answered_like(c, second_p) && clients[c]->model_version() == 2; }, 20s));

  // SIGTERM: a clean exit with the final stats.
  service->kill(SIGTERM);
  const auto status = service->wait_for_exit(20s);
  ASSERT_TRUE(status.has_value()) << service->log();
  EXPECT_EQ(testing::exit_code(*status), 0) << service->log();
  const std::string log = service->log();
  EXPECT_NE(log.find("reloaded"), std::string::npos) << log;
  EXPECT_NE(log.find("model v2"), std::string::npos) << log;
  EXPECT_NE(log.find("stopping: requests"), std::string::npos) << log;
  EXPECT_NE(first_log.find("bad request"), std::string::npos) << first_log;
}

TEST(PredictorServiceProcess, RefusesABadCheckpointOrOptionWithAClearError) {
  testing::TempDir dir;
  const auto garbage = dir.write("garbage.safetensors", "not a checkpoint");
  const std::string bin = std::string(SURVEYOR_TEST_BIN_DIR) + "/surveyor-predictor";
  ChildProcess bad_file({bin, "--checkpoint", garbage.string(), "--run", private_run()}, dir.file("a.log"));
  auto st = bad_file.wait_for_exit(30s);
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(testing::exit_code(*st), 1);
  EXPECT_NE(bad_file.log().find("garbage.safetensors"), std::string::npos) << bad_file.log();
  const auto model = dir.file("model.safetensors");
  testing::write_tiny_predictor(model, 1);
  ChildProcess bad_batch({bin, "--checkpoint", model.string(), "--run", private_run(), "--max-batch", "0"},
                         dir.file("b.log"));
  st = bad_batch.wait_for_exit(30s);
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(testing::exit_code(*st), 1);
  EXPECT_NE(bad_batch.log().find("--max-batch 0"), std::string::npos) << bad_batch.log();
}

}  // namespace
}  // namespace surveyor::predictor_service
