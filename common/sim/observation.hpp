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
//
// Optional global view (global_window > 0): a second channel, the global_window crop around the agent
// pooled to the same output side (kMean by default: the grey level of a block says how much of it is still
// unknown), so a fine local crop and a view of the whole building reach the network together. The image is
// then [output][output][2], interleaved (the network's HWC layout): byte 2 * p is the local view of pixel p,
// byte 2 * p + 1 its global view.
//
// Optional goal channels (goal_channels K > 0, the goal action space of rl::GoalActions): K more channels,
// channel base + k showing the path to the k-th ranked goal (path cells 30, the goal cell 60, everything
// else 0), drawn in the geometry of the widest view (the global crop when there is one) and max-pooled, so a
// path is never thinner than one pixel. The image is then [output][output][base + K], interleaved.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "common/grid/map.hpp"
#include "common/sim/knowledge.hpp"

namespace surveyor::sim {

enum class Pooling : std::uint8_t { kMax, kMean };

struct ObservationConfig {
  int window = 128;  // side of the agent-centred crop, in cells (even)
  int output = 64;   // side of the image handed to the network; window / output is integer
  Pooling pooling = Pooling::kMax;
  int global_window = 0;  // side of the second, global channel's crop (0: one channel only)
  Pooling global_pooling = Pooling::kMean;
  int goal_channels = 0;  // paths to the ranked goals, one channel each (0: none; at most kMaxGoalChannels)

  static constexpr int kMaxGoalChannels = 8;

  [[nodiscard]] int factor() const { return window / output; }
  [[nodiscard]] int pixels() const { return output * output; }
  [[nodiscard]] int map_channels() const { return global_window > 0 ? 2 : 1; }
  [[nodiscard]] int channels() const { return map_channels() + goal_channels; }
  // Bytes of one encoded observation: pixels() * channels().
  [[nodiscard]] int bytes() const { return pixels() * channels(); }
  // Bytes of the caller-owned scratch encode_observation needs.
  [[nodiscard]] std::size_t scratch_bytes() const;
};

// Throws std::invalid_argument naming the field when the sizes do not divide or are out of range.
void validate_observation_config(const ObservationConfig& config);
[[nodiscard]] Pooling parse_pooling(std::string_view name);
[[nodiscard]] std::string_view pooling_name(Pooling pooling);

// Writes the [output][output][channels()] row-major image into `out` (bytes() bytes). `scratch` must hold
// scratch_bytes() bytes; it is caller-owned so a vector of envs allocates once. `goal_paths` (cell indices
// y * width + x, the goal last) fill the goal channels in order: at most goal_channels paths (throws
// std::invalid_argument for more), channels without a path stay 0.
void encode_observation(const KnowledgeMap& knowledge, Cell agent, const ObservationConfig& config,
                        std::span<std::uint8_t> out, std::span<std::uint8_t> scratch,
                        std::span<const std::vector<int>> goal_paths = {});

}  // namespace surveyor::sim
