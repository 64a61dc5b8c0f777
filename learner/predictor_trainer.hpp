#pragma once
// `surveyor train-predictor`: supervised training of the map predictor (common/models/map_predictor.hpp) on
// (partial observation, true map) pairs (common/predict/dataset.hpp), then tuning of its thresholds on
// validation maps (common/predict/evaluate.hpp).
//
//   maps    the last `validation_fraction` of the map set are validation maps, never trained on;
//   loss    binary cross-entropy on P(obstacle), over the cells `loss_cells` selects (unobserved building
//           cells by default: the observed ones are overlaid anyway), observed cells weighted by
//           observed_weight, obstacle cells by obstacle_weight;
//   batches uniformly drawn samples of one size bucket (size_buckets), each under a random flip / quarter
//           turn (one orientation per batch: orient_batch), padded to the batch's largest map rounded up to
//           the network's stride;
//   output  RUN_DIR/metrics.jsonl (one record per evaluation), RUN_DIR/checkpoints/latest.safetensors (model,
//           Adam, counters: atomic, every checkpoint_seconds and at the end), RUN_DIR/predictor.safetensors
//           (weights and the tuned δs, what the planners load).
// Resuming from a checkpoint regenerates the same dataset from the seed and continues the RNG streams.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "common/grid/map.hpp"
#include "common/predict/dataset.hpp"
#include "common/util/config_table.hpp"

namespace surveyor::learner {

struct PredictorTrainConfig {
  std::string channels = "16,32,32,64,64,64,64,96,96,96,96";  // encoder widths c_1..c_L (the paper's 11 layers)
  std::string strides = "1,2,1,2,1,2,1,2,1,2,1";              // encoder strides s_1..s_L
  double validation_fraction = 0.1;  // share of the maps (the last ones) kept for validation and tuning
  std::uint64_t seed = 1;            // weights, dataset, batch order
  int episodes_per_map = 1;          // dataset: explorer episodes per map
  int snapshots_per_episode = 6;     // dataset: observations kept per episode
  double min_exposure = 0.05;        // dataset: frontier snapshot levels in [min_exposure, max_exposure]
  double max_exposure = 0.95;
  double random_walk_fraction = 0.3;          // dataset: share of random-walk episodes
  bool nearest_frontier = false;              // dataset: frontier episodes use the nearest-frontier planner (cheaper)
  int dataset_threads = 1;                    // threads making the dataset and the tuning observations
  std::string dataset_cache;                  // folder of the made datasets (train.samples, validation.samples):
                                              // read when their key matches, else made and written (empty = off)
  bool augment = true;                        // random flips and quarter turns per drawn sample
  int batch_size = 32;                        // samples per Adam step
  float learning_rate = 1e-3F;                // Adam step size at the start
  float final_lr_fraction = 0.1F;             // decays linearly to learning_rate * this at the end
  std::int64_t total_steps = 4000;            // Adam steps
  double max_minutes = 0.0;                   // also stop after this much training time (0 = no limit); lr decays on
                                              // whichever of steps or time is further along
  float max_grad_norm = 1.0F;                 // global gradient-norm clip (0 = off)
  std::string loss_cells = "unobserved";      // unobserved | building | all: cells the loss covers
  float observed_weight = 0.1F;               // weight of observed building cells (loss_cells = building | all)
  float obstacle_weight = 1.0F;               // weight of obstacle cells
  int threads = 1;                            // network threads (1..2 on this machine)
  double log_seconds = 5.0;                   // progress line interval
  int eval_every = 250;                       // steps between validation losses / metrics records
  int validation_samples = 256;               // validation observations the loss is measured on
  double checkpoint_seconds = 300.0;          // interval of RUN_DIR/checkpoints/latest.safetensors
  double target_precision = 0.95;             // δ tuner: required precision of each class on unobserved cells
  std::string tune_levels = "0.25,0.5,0.75";  // δ tuner: exposure levels of the frontier observations
  int tune_maps = 100;                        // δ tuner: validation maps used (0 = all)
};

enum class LossCells { kUnobserved, kBuilding, kAll };
// "unobserved" | "building" | "all"; throws std::invalid_argument naming loss_cells otherwise.
[[nodiscard]] LossCells parse_loss_cells(const std::string& text);

// The loss of one cell: whether it is counted (mode: unobserved building cells, all building cells, or every
// cell of the map) and its weight, observed_weight for an observed cell times obstacle_weight for an
// obstacle (an unobserved free cell weighs 1; a cell not counted weighs 0).
struct CellLoss {
  bool counted = false;
  float weight = 0.0F;
};
[[nodiscard]] CellLoss cell_loss(LossCells mode, const PredictorTrainConfig& config, bool in_building, bool observed,
                                 bool obstacle);

[[nodiscard]] ConfigTable predictor_train_config_table(PredictorTrainConfig& config);
// Throws std::invalid_argument naming the field that is out of range.
void validate(const PredictorTrainConfig& config);

struct PredictorTrainOptions {
  PredictorTrainConfig config;
  std::vector<Map> maps;
  std::string maps_label;
  std::filesystem::path run_dir;
  std::filesystem::path resume_from;  // a checkpoints/latest.safetensors to continue (empty: fresh)
};

struct PredictorTrainResult {
  std::int64_t steps = 0;
  double train_seconds = 0.0;
  double delta_free = 0.0;
  double delta_obstacle = 0.0;
  std::filesystem::path predictor;  // RUN_DIR/predictor.safetensors
};

// Gives a batch one orientation so that it pads to little more than its largest map: after their symmetries,
// every sample whose padded width and height differ (rounded up to `stride`) is as wide-or-tall as the
// batch's first such sample; one that is not gets symmetry ^ 1 (the same flip with one quarter turn more or
// less). sizes[k] = (width, height) of sample k's map before its symmetry. A uniformly drawn symmetry stays
// uniform over the 8 (^ 1 is a bijection that swaps the orientation, and the first sample's is uniform), so
// the augmentation is unchanged; maps that pad to a square (d1: 62 x 64 -> 64 x 64) are left alone, so d1
// batches are what they were. Throws std::invalid_argument when the spans differ in length or stride < 1.
void orient_batch(std::span<const std::pair<int, int>> sizes, int stride, std::span<int> symmetries);

// The training samples grouped by the padded size of their map: (long side, short side), each rounded up to
// `stride`, in order of first appearance; members in sample order. A batch draws its first sample from all
// and the rest from that sample's bucket, so every sample of a batch is still uniform over the dataset (the
// bucket is chosen with probability size / total) while the batch pads to one size: over the 1800 d2 training
// maps (longest side 135) 4,721 padded cells per map on average instead of 160 x 160 = 25,600 for one
// square canvas. One bucket (d1: every map 62 x 64) draws exactly as uniform batches did. Throws std::invalid_argument
// when stride < 1.
struct SizeBuckets {
  std::vector<std::pair<int, int>> sides;         // bucket b: padded (long, short) side
  std::vector<std::vector<std::size_t>> members;  // bucket b: sample indices
  std::vector<std::uint32_t> bucket_of;           // sample i -> its bucket
};
[[nodiscard]] SizeBuckets size_buckets(const predict::Dataset& dataset, int stride);

PredictorTrainResult train_predictor(const PredictorTrainOptions& options);

}  // namespace surveyor::learner
