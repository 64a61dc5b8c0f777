#include "common/sim/observation.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace surveyor::sim {
namespace {

// Copies the window x window crop with top-left grid cell (x0, y0) into `dst` (row stride = window).
void crop(const KnowledgeMap& k, int x0, int y0, int window, std::uint8_t* dst) {
  const int w = k.width();
  const int h = k.height();
  // Columns of the crop that lie on the grid: [lo, hi).
  const int lo = std::clamp(-x0, 0, window);
  const int hi = std::clamp(w - x0, 0, window);
  for (int r = 0; r < window; ++r) {
    std::uint8_t* row = dst + static_cast<std::ptrdiff_t>(r) * window;
    const int y = y0 + r;
    if (y < 0 || y >= h || lo >= hi) {
      std::memset(row, kObstacleValue, static_cast<std::size_t>(window));
      continue;
    }
    std::memset(row, kObstacleValue, static_cast<std::size_t>(lo));
    std::memcpy(row + lo, k.values() + static_cast<std::ptrdiff_t>(y) * w + x0 + lo, static_cast<std::size_t>(hi - lo));
    std::memset(row + hi, kObstacleValue, static_cast<std::size_t>(window - hi));
  }
}

// Reduces each factor x factor block of `src` (window x window) to one pixel. The block loop is
// written per pooling mode and row-wise so the compiler vectorises it (a branch per pixel made the
// 128 -> 64 max pool 30x slower than the crop itself).
void pool(const std::uint8_t* src, int window, int factor, Pooling pooling, std::uint8_t* dst) {
  const int out = window / factor;
  if (factor == 2 && pooling == Pooling::kMax) {  // the default 128 -> 64 view: byte-wide, vectorises
    for (int oy = 0; oy < out; ++oy) {
      const std::uint8_t* r0 = src + static_cast<std::ptrdiff_t>(2 * oy) * window;
      const std::uint8_t* r1 = r0 + window;
      std::uint8_t* o = dst + static_cast<std::ptrdiff_t>(oy) * out;
      for (int ox = 0; ox < out; ++ox) {
        const std::uint8_t a = std::max(r0[2 * ox], r0[2 * ox + 1]);
        const std::uint8_t b = std::max(r1[2 * ox], r1[2 * ox + 1]);
        o[ox] = std::max(a, b);
      }
    }
    return;
  }
  const auto area = static_cast<unsigned>(factor * factor);
  std::vector<unsigned> acc(static_cast<std::size_t>(out));
  for (int oy = 0; oy < out; ++oy) {
    std::fill(acc.begin(), acc.end(), 0U);
    for (int dy = 0; dy < factor; ++dy) {
      const std::uint8_t* row = src + static_cast<std::ptrdiff_t>(oy * factor + dy) * window;
      if (pooling == Pooling::kMax) {
        for (int ox = 0; ox < out; ++ox) {
          for (int dx = 0; dx < factor; ++dx)
            acc[static_cast<std::size_t>(ox)] =
                std::max<unsigned>(acc[static_cast<std::size_t>(ox)], row[ox * factor + dx]);
        }
      } else {
        for (int ox = 0; ox < out; ++ox) {
          for (int dx = 0; dx < factor; ++dx) acc[static_cast<std::size_t>(ox)] += row[ox * factor + dx];
        }
      }
    }
    std::uint8_t* o = dst + static_cast<std::ptrdiff_t>(oy) * out;
    if (pooling == Pooling::kMax) {
      for (int ox = 0; ox < out; ++ox) o[ox] = static_cast<std::uint8_t>(acc[static_cast<std::size_t>(ox)]);
    } else {
      for (int ox = 0; ox < out; ++ox)
        o[ox] = static_cast<std::uint8_t>((acc[static_cast<std::size_t>(ox)] + area / 2) / area);
    }
  }
}

}  // namespace

void validate_observation_config(const ObservationConfig& config) {
  if (config.window < 2 || config.window > 1024 || config.window % 2 != 0) {
    throw std::invalid_argument(
        fmt::format("observation config: window = {} must be even and in 2..1024", config.window));
  }
  if (config.output < 1 || config.output > config.window || config.window % config.output != 0) {
    throw std::invalid_argument(
        fmt::format("observation config: output = {} must divide window = {}", config.output, config.window));
  }
  if (config.global_window != 0 && (config.global_window < config.output || config.global_window > 1024 ||
                                    config.global_window % 2 != 0 || config.global_window % config.output != 0)) {
    throw std::invalid_argument(fmt::format(
        "observation config: global_window = {} must be 0 (off) or an even multiple of output = {} up to 1024",
        config.global_window, config.output));
  }
  if (config.goal_channels < 0 || config.goal_channels > ObservationConfig::kMaxGoalChannels) {
    throw std::invalid_argument(fmt::format("observation config: goal_channels = {} must be in 0..{}",
                                            config.goal_channels, ObservationConfig::kMaxGoalChannels));
  }
}

Pooling parse_pooling(std::string_view name) {
  if (name == "max") return Pooling::kMax;
  if (name == "mean") return Pooling::kMean;
  throw std::invalid_argument(fmt::format("unknown pooling '{}' (expected max or mean)", name));
}

std::string_view pooling_name(Pooling pooling) { return pooling == Pooling::kMax ? "max" : "mean"; }

namespace {

// One channel: the window crop around the agent, pooled to config.output, with the agent's pixel marked.
// `scratch` holds window * window bytes when the crop is pooled.
void encode_channel(const KnowledgeMap& knowledge, Cell agent, int window, int output, Pooling pooling,
                    std::uint8_t* out, std::uint8_t* scratch) {
  const int factor = window / output;
  const int x0 = agent.x - window / 2;
  const int y0 = agent.y - window / 2;
  if (factor == 1) {
    crop(knowledge, x0, y0, window, out);
  } else {
    crop(knowledge, x0, y0, window, scratch);
    pool(scratch, window, factor, pooling, out);
  }
  const int c = (window / 2) / factor;
  out[static_cast<std::size_t>(c * output + c)] = kAgentValue;
}

}  // namespace

std::size_t ObservationConfig::scratch_bytes() const {
  const auto side = static_cast<std::size_t>(std::max(window, global_window));
  const std::size_t planes =
      global_window > 0 || goal_channels > 0 ? static_cast<std::size_t>(map_channels() * pixels()) : 0;
  return side * side + planes;
}

namespace {

// Draws each path into its goal channel of the interleaved image `out` (channels c, the goal channels
// from `first`), in the crop of side `window` around the agent pooled by window / output.
void draw_goal_paths(const KnowledgeMap& knowledge, Cell agent, int window, int output, int channels, int first,
                     std::span<const std::vector<int>> goal_paths, std::uint8_t* out) {
  constexpr std::uint8_t kPathValue = kObstacleValue;  // on the map's scale (obs_scale makes it 1)
  constexpr std::uint8_t kGoalValue = 2 * kObstacleValue;
  const int factor = window / output;
  const int x0 = agent.x - window / 2;
  const int y0 = agent.y - window / 2;
  const int w = knowledge.width();
  for (std::size_t g = 0; g < goal_paths.size(); ++g) {
    const std::vector<int>& path = goal_paths[g];
    for (std::size_t j = 0; j < path.size(); ++j) {
      const int cx = path[j] % w - x0;
      const int cy = path[j] / w - y0;
      if (cx < 0 || cy < 0 || cx >= window || cy >= window) continue;
      std::uint8_t& px = out[static_cast<std::size_t>(((cy / factor) * output + cx / factor) * channels + first) + g];
      px = std::max(px, j + 1 == path.size() ? kGoalValue : kPathValue);
    }
  }
}

}  // namespace

void encode_observation(const KnowledgeMap& knowledge, Cell agent, const ObservationConfig& config,
                        std::span<std::uint8_t> out, std::span<std::uint8_t> scratch,
                        std::span<const std::vector<int>> goal_paths) {
  if (out.size() != static_cast<std::size_t>(config.bytes())) {
    throw std::invalid_argument(
        fmt::format("encode_observation: out has {} bytes, expected {}", out.size(), config.bytes()));
  }
  if (goal_paths.size() > static_cast<std::size_t>(config.goal_channels)) {
    throw std::invalid_argument(
        fmt::format("encode_observation: {} goal paths for {} goal channels", goal_paths.size(), config.goal_channels));
  }
  const bool pooled = config.factor() > 1 || config.global_window > 0 || config.goal_channels > 0;
  if (pooled && scratch.size() < config.scratch_bytes()) {
    throw std::invalid_argument(
        fmt::format("encode_observation: scratch has {} bytes, expected {}", scratch.size(), config.scratch_bytes()));
  }
  if (config.global_window == 0 && config.goal_channels == 0) {
    encode_channel(knowledge, agent, config.window, config.output, config.pooling, out.data(), scratch.data());
    return;
  }
  const auto n = static_cast<std::size_t>(config.pixels());
  const int maps = config.map_channels();
  std::uint8_t* local = scratch.data() + (scratch.size() - static_cast<std::size_t>(maps) * n);
  std::uint8_t* global = local + n;
  encode_channel(knowledge, agent, config.window, config.output, config.pooling, local, scratch.data());
  if (maps == 2)
    encode_channel(knowledge, agent, config.global_window, config.output, config.global_pooling, global,
                   scratch.data());
  const auto c = static_cast<std::size_t>(config.channels());
  if (config.goal_channels > 0) std::fill(out.begin(), out.end(), std::uint8_t{0});
  for (std::size_t p = 0; p < n; ++p) {
    out[c * p] = local[p];
    if (maps == 2) out[c * p + 1] = global[p];
  }
  if (config.goal_channels > 0) {
    const int view = maps == 2 ? config.global_window : config.window;
    draw_goal_paths(knowledge, agent, view, config.output, config.channels(), maps, goal_paths, out.data());
  }
}

}  // namespace surveyor::sim
