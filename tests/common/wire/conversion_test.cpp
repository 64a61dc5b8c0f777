// Conversion between wire messages and the generated C structs, without DDS: encode hands the visitor a C
// sample, decode turns it back. Also the weights checksum and probability quantization.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "common/wire/checksum.hpp"
#include "common/wire/topics.hpp"
#include "tests/common/wire/sample_messages.hpp"

namespace surveyor::wire {
namespace {

template <class Binding>
typename Binding::Message through_c_struct(const typename Binding::Message& message) {
  typename Binding::Message out;
  struct Context {
    typename Binding::Message* out;
  } context{&out};
  const dds_return_t rc = Binding::encode(
      message,
      [](const void* sample, void* ctx) -> dds_return_t {
        Binding::decode(sample, *static_cast<Context*>(ctx)->out);
        return DDS_RETCODE_OK;
      },
      &context);
  EXPECT_EQ(rc, DDS_RETCODE_OK);
  return out;
}

TEST(Conversion, EveryMessageSurvivesEncodeThenDecode) {
  const auto w = testing::sample_weights();
  EXPECT_EQ(through_c_struct<WeightsTopic>(w), w);
  auto c = testing::sample_chunk("actor-7", 3);
  EXPECT_EQ(through_c_struct<TrajectoryTopic>(c), c);
  c.hints.assign(c.transitions(), kNoHint);  // a run with an action prior
  c.hints[1] = 4;
  EXPECT_EQ(through_c_struct<TrajectoryTopic>(c), c);
  const auto ls = testing::sample_learner_status("run");
  EXPECT_EQ(through_c_struct<LearnerStatusTopic>(ls), ls);
  const auto as = testing::sample_actor_status("actor-7");
  EXPECT_EQ(through_c_struct<ActorStatusTopic>(as), as);
  const auto rq = testing::sample_predict_request("c", 1);
  EXPECT_EQ(through_c_struct<PredictRequestTopic>(rq), rq);
  auto rp = testing::sample_predict_reply("c", 1);
  rp.status = PredictStatus::kOverloaded;
  rp.error = "queue full";
  EXPECT_EQ(through_c_struct<PredictReplyTopic>(rp), rp);
}

TEST(Conversion, EmptyMessagesRoundTrip) {
  EXPECT_EQ(through_c_struct<WeightsTopic>(PolicyWeights{}), PolicyWeights{});
  EXPECT_EQ(through_c_struct<TrajectoryTopic>(TrajectoryChunk{}), TrajectoryChunk{});
}

TEST(Conversion, DecodingIntoAReusedMessageReplacesEveryField) {
  TrajectoryChunk reused = testing::sample_chunk("big", 1, 16, 8, 32);
  const TrajectoryChunk small = testing::sample_chunk("s", 2, 1, 1, 2);
  TrajectoryTopic::encode(
      small,
      [](const void* sample, void* ctx) -> dds_return_t {
        TrajectoryTopic::decode(sample, *static_cast<TrajectoryChunk*>(ctx));
        return DDS_RETCODE_OK;
      },
      &reused);
  EXPECT_EQ(reused, small);
}

TEST(Conversion, EncodingRefusesEnumValuesTheIdlDoesNotDefine) {
  auto c = testing::sample_chunk("a", 0);
  c.obs_encoding = static_cast<ObservationEncoding>(2);
  EXPECT_THROW((void)through_c_struct<TrajectoryTopic>(c), std::invalid_argument);
  auto rp = testing::sample_predict_reply("c", 1);
  rp.status = static_cast<PredictStatus>(4);
  EXPECT_THROW((void)through_c_struct<PredictReplyTopic>(rp), std::invalid_argument);
}

TEST(Checksum, IsZlibCrc32OfTheLittleEndianBytes) {
  EXPECT_EQ(weights_checksum({}), 0U);
  // Python: zlib.crc32(struct.pack('<f', 1.0)) and zlib.crc32(struct.pack('<3f', 1.0, -2.5, 0.125))
  const std::vector<float> one = {1.0F};
  EXPECT_EQ(weights_checksum(one), 0xaca16a6aU);
  const std::vector<float> three = {1.0F, -2.5F, 0.125F};
  EXPECT_EQ(weights_checksum(three), 0x4380302bU);
  std::vector<float> params = testing::sample_weights().params;
  const std::uint32_t before = weights_checksum(params);
  params[5] = std::nextafter(params[5], 10.0F);  // one ulp
  EXPECT_NE(weights_checksum(params), before);
}

TEST(Quantization, ProbabilitiesRoundTripWithinHalfAStep) {
  for (int i = 0; i <= 1000; ++i) {
    const float p = static_cast<float>(i) / 1000.0F;
    EXPECT_NEAR(dequantize_probability(quantize_probability(p)), p, 0.5F / 255.0F + 1e-6F) << p;
  }
  EXPECT_EQ(quantize_probability(-1.0F), 0);
  EXPECT_EQ(quantize_probability(2.0F), 255);
  EXPECT_EQ(quantize_probability(std::numeric_limits<float>::quiet_NaN()), 0);
}

}  // namespace
}  // namespace surveyor::wire
