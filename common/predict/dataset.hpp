#pragma once
// The map predictor's training data: (partial observation, true map) pairs. Each episode drives an explorer
// over a training map from a random start and keeps snapshots of the knowledge map (common/sim) at many
// exposure levels:
//   - the cost-utility (or, with nearest_frontier, the nearest-) frontier planner (common/planning),
//     snapshots when the exposure first reaches each of
//     `snapshots_per_episode` levels drawn uniformly in [min_exposure, max_exposure];
//   - a random walk (keeps its direction with probability `walk_persistence`, otherwise a uniform move
//     among the allowed ones on the known map), snapshots after step counts drawn uniformly in 1..max_steps.
// Observations and truths are stored unpadded in the maps' own size; flips and 90-degree rotations are
// applied when a batch is drawn (apply_symmetry), and padding to the network's input happens there too.
// Deterministic: episode e of map i draws from its own stream derived from (seed, i, e), so the dataset is
// the same at any thread count.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "common/grid/map.hpp"
#include "common/sim/mapping_env.hpp"

namespace surveyor::predict {

enum class Explorer : std::uint8_t { kFrontier = 0, kRandomWalk = 1 };

struct Sample {
  int map = 0;            // index into the dataset's maps
  float exposure = 0.0F;  // exposure E of the observation
  Explorer explorer = Explorer::kFrontier;
  std::vector<std::uint8_t> observed;  // [height * width] knowledge-map codes (free 0, unknown 15, obstacle 30)
};

struct DatasetConfig {
  std::uint64_t seed = 1;         // the only source of randomness
  int episodes_per_map = 1;       // explorer episodes per map
  int snapshots_per_episode = 6;  // observations kept per episode
  double min_exposure = 0.05;     // frontier snapshot levels are drawn in [min_exposure, max_exposure]
  double max_exposure = 0.95;
  double random_walk_fraction = 0.3;  // share of the episodes driven by the random walk
  double walk_persistence = 0.8;      // probability that the random walk repeats its last move when allowed
  int max_steps = 400;                // episode length limit (the random walk's snapshot steps are in 1..max_steps)
  bool random_start = true;           // start at a uniformly drawn free cell instead of the map's start
  bool nearest_frontier = false;      // frontier episodes use the nearest-frontier planner (about 10x cheaper per
                                      // step than the cost-utility planner, which is the default)
};

// Throws std::invalid_argument naming the field that is out of range.
void validate(const DatasetConfig& config);

struct Dataset {
  std::vector<Map> maps;
  std::vector<Sample> samples;
};

[[nodiscard]] Dataset make_dataset(std::vector<Map> maps, const DatasetConfig& config, int threads = 1);

// What a dataset is made from, as one line: every DatasetConfig field and a 64-bit FNV-1a fingerprint of the
// maps (sizes, starts, obstacle and building cells). Two datasets with the same key are the same samples
// (make_dataset is deterministic), as long as the explorers' code is unchanged.
[[nodiscard]] std::string dataset_key(const std::vector<Map>& maps, const DatasetConfig& config);

// A samples file (train-predictor's dataset_cache): "SURVEYOR-SAMPLES 1" | str32 key | u64 count | per
// sample: u32 map | u32 exposure (float bits) | u8 explorer | u32 cells | cells bytes; little-endian, written
// atomically (common/util/atomic_file.hpp).
void write_samples(const std::filesystem::path& path, const std::string& key, std::span<const Sample> samples);
// Reads a samples file written for `key` over `maps`. Throws std::runtime_error naming the file when it is
// missing, damaged or truncated, was written for another key (both keys in the message), or holds a sample
// whose map index or cell count does not fit `maps`.
[[nodiscard]] std::vector<Sample> read_samples(const std::filesystem::path& path, const std::string& key,
                                               const std::vector<Map>& maps);

// The evaluation protocol: the cost-utility frontier planner from the map's own start, one snapshot when
// the exposure first reaches each of `levels` (ascending). A level the planner never reaches within
// config.max_steps gives no sample.
[[nodiscard]] std::vector<Sample> frontier_snapshots(const Map& map, int map_index, std::span<const double> levels,
                                                     const sim::EnvConfig& config);

// The 8 symmetries of the square: s & 3 quarter turns clockwise after a horizontal flip when s & 4.
inline constexpr int kSymmetries = 8;
// Width and height after symmetry s.
[[nodiscard]] std::pair<int, int> symmetric_size(int width, int height, int s);
// out (symmetric_size) = symmetry s of the width x height grid `in`, `channels` bytes per cell (interleaved, as
// an observation image's [y][x][c]).
void apply_symmetry(std::span<const std::uint8_t> in, int width, int height, int s, std::span<std::uint8_t> out,
                    int channels = 1);

}  // namespace surveyor::predict
