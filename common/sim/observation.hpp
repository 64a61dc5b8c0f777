#pragma once
// The agent's state image (the paper's section "State and memory"): the knowledge map cropped to a
// `window` x `window` square centred on the agent, optionally pooled down by an integer factor, with the
// agent's pixel set to kAgentValue (255).
//
// Centring: the agent's cell is at crop pixel (window / 2, window / 2), so the agent never moves in the
// image; the map slides under it. Cells of the crop that fall outside the grid are filled with
// kObstacleValue (30): beyond the known outer boundary there is nothing to explore, and using the wall
// value keeps the image's alphabet to the paper's four values.
//
// With window >= 2 * max(width, height) the whole building is always in view (d1: window 128).
// Pooling: kMax keeps the palette {0, 15, 30, 255} (obstacle wins over unknown over free, which makes
// narrow doors look closed at coarse scales); kMean averages the block (keeps doors as grey, loses the
// palette). The pixel of the block holding the agent is 255 in both.
#include <cstdint>
#include <span>
#include <string_view>

#include "common/grid/map.hpp"
#include "common/sim/knowledge.hpp"

namespace surveyor::sim {

enum class Pooling : std::uint8_t { kMax, kMean };

struct ObservationConfig {
  int window = 128;  // side of the agent-centred crop, in cells (even)
  int output = 64;   // side of the image handed to the network; window / output is integer
  Pooling pooling = Pooling::kMax;

  [[nodiscard]] int factor() const { return window / output; }
  [[nodiscard]] int pixels() const { return output * output; }
};

// Throws std::invalid_argument naming the field when the sizes do not divide or are out of range.
void validate_observation_config(const ObservationConfig& config);
[[nodiscard]] Pooling parse_pooling(std::string_view name);
[[nodiscard]] std::string_view pooling_name(Pooling pooling);

// Writes the [output * output] row-major image into `out`. `scratch` must hold window * window bytes
// when factor() > 1 (unused otherwise); it is caller-owned so a vector of envs allocates once.
void encode_observation(const KnowledgeMap& knowledge, Cell agent, const ObservationConfig& config,
                        std::span<std::uint8_t> out, std::span<std::uint8_t> scratch);

}  // namespace surveyor::sim
