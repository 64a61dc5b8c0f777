// Fuzz target: every DDS sample type Surveyor's processes take from the network. The input is one byte
// choosing the topic, one byte of flags (bit 0: big-endian CDR), then a CDR payload, taken the way Cyclone
// DDS takes a received sample: normalise (bounds, lengths, enum and bool ranges checked in place), then
// deserialise into the idlc-generated C struct. From there it is Surveyor's code: Topic::decode into the
// message struct, then the validator the receiving service runs (common/wire/validation.hpp).
// A sample the validator accepts must be safe for its consumer, which the target then does.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "common/wire/observation_codec.hpp"
#include "common/wire/topics.hpp"
#include "common/wire/validation.hpp"
#include "fuzz/fuzz_support.hpp"

namespace {

using namespace surveyor;
using namespace surveyor::wire;

// The validator's verdict, for SURVEYOR_FUZZ_VERBOSE.
bool rejected(const Validation& v) {
  if (v) fuzz::note("rejected: " + std::string(to_string(v->reason)) + ": " + v->detail);
  else fuzz::note("accepted");
  return v.has_value();
}

// Normalises and deserialises `cdr` as Cyclone does on receipt; false when Cyclone would drop it.
template <class Topic>
bool decode_cdr(std::span<const std::uint8_t> cdr, bool big_endian, typename Topic::Message& out) {
  const dds_topic_descriptor_t& desc = Topic::descriptor();
  const std::uint32_t xcdr = dds_stream_minimum_xcdr_version(desc.m_ops);
  if (cdr.size() > (1u << 24)) return false;
  // Never empty: an empty vector's data() is null, which Cyclone's nonnull parameters do not allow (a real
  // received sample always has a buffer; fuzz finding wire/regressions/empty-payload).
  std::vector<char> buffer(std::max<std::size_t>(cdr.size(), 1));
  std::copy(cdr.begin(), cdr.end(), buffer.begin());
  std::uint32_t offset = 0;
  const bool bswap = big_endian != (DDSRT_ENDIAN == DDSRT_BIG_ENDIAN);
  if (dds_stream_normalize_data(buffer.data(), &offset, static_cast<std::uint32_t>(cdr.size()), bswap, xcdr,
                                desc.m_ops) == nullptr) {
    fuzz::note(std::string(Topic::kName) + ": dropped by CDR normalisation");
    return false;
  }
  void* sample = dds_alloc(desc.m_size);
  dds_istream_t is;
  dds_istream_init(&is, offset, buffer.data(), xcdr);
  dds_stream_read(&is, static_cast<char*>(sample), desc.m_ops);
  dds_istream_fini(&is);
  Topic::decode(sample, out);
  dds_sample_free(sample, &desc, DDS_FREE_ALL);
  fuzz::note(std::string(Topic::kName) + ": decoded");
  return true;
}

void chunk(std::span<const std::uint8_t> cdr, bool big_endian) {
  TrajectoryChunk c;
  if (!decode_cdr<TrajectoryTopic>(cdr, big_endian, c)) return;
  ChunkLimits limits;
  if (rejected(validate_chunk(c, limits))) return;
  (void)check_policy_version(c.policy_version, 1000, 4);
  // Accepted: the learner decodes the observations and indexes every per-step array by t * N + n.
  const std::vector<std::uint8_t> cells = decode_observations(c.obs_encoding, c.observations, c.observation_cells());
  for (const std::uint8_t v : cells) {
    if (c.obs_encoding == ObservationEncoding::kPalette2Bit && v != 0 && v != 15 && v != 30 && v != 255) {
      fuzz::fuzz_fail("palette decode produced an off-palette cell");
    }
  }
  const std::size_t last = c.transitions() - 1;
  if (c.actions.at(last) >= kNumActions || c.dones.at(last) > 1 || c.moves.at(last) == 0)
    fuzz::fuzz_fail("accepted chunk has bad values");
  (void)c.log_probs.at(last);
  (void)c.values.at(last);
  (void)c.rewards.at(last);
  (void)c.bootstrap_values.at(c.num_envs - 1);
}

void weights(std::span<const std::uint8_t> cdr, bool big_endian) {
  PolicyWeights w;
  if (!decode_cdr<WeightsTopic>(cdr, big_endian, w)) return;
  if (rejected(validate_weights(w))) return;
  // Accepted: the actor copies each tensor out of params by its layout.
  std::size_t offset = 0;
  for (const TensorLayout& t : w.layout) {
    std::size_t n = 1;
    for (const std::uint32_t d : t.shape) n *= d;
    if (n > w.params.size() - offset) fuzz::fuzz_fail("accepted weights whose layout overruns params");
    offset += n;
  }
  if (offset != w.params.size()) fuzz::fuzz_fail("accepted weights whose layout does not cover params");
}

void predict_request(std::span<const std::uint8_t> cdr, bool big_endian) {
  PredictRequest r;
  if (!decode_cdr<PredictRequestTopic>(cdr, big_endian, r)) return;
  if (rejected(validate_predict_request(r))) return;
  if (r.cells.size() != std::size_t{r.width} * r.height || !fits_palette(r.cells)) {
    fuzz::fuzz_fail("accepted a predict request whose cells do not match its map");
  }
}

void predict_reply(std::span<const std::uint8_t> cdr, bool big_endian) {
  PredictReply r;
  if (!decode_cdr<PredictReplyTopic>(cdr, big_endian, r)) return;
  if (rejected(validate_predict_reply(r))) return;
  if (r.status == PredictStatus::kOk && r.probabilities.size() != std::size_t{r.width} * r.height) {
    fuzz::fuzz_fail("accepted a predict reply whose probabilities do not match its map");
  }
  for (const std::uint8_t q : r.probabilities) (void)dequantize_probability(q);
}

// Status topics have no validator (they are only logged and counted); decoding must still be safe.
void learner_status(std::span<const std::uint8_t> cdr, bool big_endian) {
  LearnerStatus s;
  (void)decode_cdr<LearnerStatusTopic>(cdr, big_endian, s);
}

void actor_status(std::span<const std::uint8_t> cdr, bool big_endian) {
  ActorStatus s;
  (void)decode_cdr<ActorStatusTopic>(cdr, big_endian, s);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::span<const std::uint8_t> cdr(data + 2, size - 2);
  const bool big_endian = (data[1] & 1u) != 0;
  switch (data[0] % 6) {
    case 0: chunk(cdr, big_endian); break;
    case 1: weights(cdr, big_endian); break;
    case 2: predict_request(cdr, big_endian); break;
    case 3: predict_reply(cdr, big_endian); break;
    case 4: learner_status(cdr, big_endian); break;
    default: actor_status(cdr, big_endian); break;
  }
  return 0;
}
