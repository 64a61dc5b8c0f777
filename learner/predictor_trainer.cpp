#include "learner/predictor_trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "common/models/model_io.hpp"
#include "common/nn/losses/bce.hpp"
#include "common/nn/optim/adam.hpp"
#include "common/nn/optim/grad_clip.hpp"
#include "common/nn/rng.hpp"
#include "common/predict/dataset.hpp"
#include "common/predict/evaluate.hpp"
#include "learner/stop_signal.hpp"

namespace surveyor::learner {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::vector<int> int_list(const std::string& text, const std::string& field) {
  std::vector<int> out;
  for (double v : parse_number_list(text, field)) {
    if (v != std::floor(v)) throw std::invalid_argument(fmt::format("{}: '{}' holds a non-integer", field, text));
    out.push_back(static_cast<int>(v));
  }
  return out;
}

models::MapPredictorConfig model_config(const PredictorTrainConfig& c, int canvas) {
  return {.channels = int_list(c.channels, "channels"),
          .strides = int_list(c.strides, "strides"),
          .height = canvas,
          .width = canvas};
}

predict::DatasetConfig dataset_config(const PredictorTrainConfig& c, std::uint64_t stream) {
  return {.seed = c.seed * 1000003ULL + stream,
          .episodes_per_map = c.episodes_per_map,
          .snapshots_per_episode = c.snapshots_per_episode,
          .min_exposure = c.min_exposure,
          .max_exposure = c.max_exposure,
          .random_walk_fraction = c.random_walk_fraction,
          .nearest_frontier = c.nearest_frontier};
}

// One batch, padded to the batch's own size: every sample's height and width after its symmetry, rounded up
// to the network's stride, the largest of each over the batch (rows x cols). input [B][rows][cols][3] (one-hot
// free / obstacle / unknown, padding all zero), targets [B][rows][cols][1], the training loss's mask and
// weights, and the mask of unobserved building cells (the validation metric every loss mode is compared on).
// The network is convolutional, so the size may change from batch to batch; padding only to the batch's
// maps (not to the largest map of the set) is what makes varied-size sets such as d2 affordable.
struct Batch {
  nn::Tensor input, targets, grad;
  int rows = 0, cols = 0;
  std::vector<std::uint8_t> mask, unobserved;
  std::vector<float> weights;
  std::vector<std::uint8_t> observed, obstacle, building;  // one sample after its symmetry
};

}  // namespace

void orient_batch(std::span<const std::pair<int, int>> sizes, int stride, std::span<int> symmetries) {
  if (sizes.size() != symmetries.size())
    throw std::invalid_argument(
        fmt::format("orient_batch: {} sizes for {} symmetries", sizes.size(), symmetries.size()));
  if (stride < 1) throw std::invalid_argument(fmt::format("orient_batch: stride {}", stride));
  auto round_up = [stride](int v) { return (v + stride - 1) / stride * stride; };
  int wide = -1;  // the batch's orientation: 1 when its first oriented sample ends up wider than tall
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    const auto [w0, h0] = sizes[k];
    if (round_up(w0) == round_up(h0)) continue;  // pads to a square either way
    const auto [w, h] = predict::symmetric_size(w0, h0, symmetries[k]);
    const int this_wide = w > h ? 1 : 0;
    if (wide < 0) {
      wide = this_wide;
    } else if (this_wide != wide) {
      symmetries[k] ^= 1;  // one quarter turn more or less: the same flip, the other orientation
    }
  }
}

SizeBuckets size_buckets(const predict::Dataset& d, int stride) {
  if (stride < 1) throw std::invalid_argument(fmt::format("size_buckets: stride {}", stride));
  auto round_up = [stride](int v) { return (v + stride - 1) / stride * stride; };
  SizeBuckets out;
  out.bucket_of.resize(d.samples.size());
  for (std::size_t i = 0; i < d.samples.size(); ++i) {
    const Map& m = d.maps.at(static_cast<std::size_t>(d.samples[i].map));
    const std::pair<int, int> key{round_up(std::max(m.width, m.height)), round_up(std::min(m.width, m.height))};
    const auto it = std::find(out.sides.begin(), out.sides.end(), key);
    const auto b = static_cast<std::size_t>(it - out.sides.begin());
    if (it == out.sides.end()) {
      out.sides.push_back(key);
      out.members.emplace_back();
    }
    out.members[b].push_back(i);
    out.bucket_of[i] = static_cast<std::uint32_t>(b);
  }
  return out;
}

namespace {

void assemble(const predict::Dataset& d, std::span<const std::size_t> picks, std::span<const int> symmetries,
              int stride, const PredictorTrainConfig& c, Batch& b) {
  const int n = static_cast<int>(picks.size());
  auto round_up = [stride](int v) { return (v + stride - 1) / stride * stride; };
  b.rows = b.cols = stride;
  for (int k = 0; k < n; ++k) {
    const Map& m = d.maps[static_cast<std::size_t>(d.samples[picks[static_cast<std::size_t>(k)]].map)];
    const auto [w, h] = predict::symmetric_size(m.width, m.height, symmetries[static_cast<std::size_t>(k)]);
    b.rows = std::max(b.rows, round_up(h));
    b.cols = std::max(b.cols, round_up(w));
  }
  const int rows = b.rows;
  const int cols = b.cols;
  b.input.resize(n, {rows, cols, models::kPredictorInputChannels});
  b.input.set_zero();
  b.targets.resize(n, {rows, cols, 1});
  b.targets.set_zero();
  const std::size_t plane = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  b.mask.assign(plane * picks.size(), 0);
  b.unobserved.assign(plane * picks.size(), 0);
  b.weights.assign(plane * picks.size(), 0.0F);
  const LossCells mode = parse_loss_cells(c.loss_cells);
  for (int k = 0; k < n; ++k) {
    const predict::Sample& s = d.samples[picks[static_cast<std::size_t>(k)]];
    const Map& m = d.maps[static_cast<std::size_t>(s.map)];
    const int sym = symmetries[static_cast<std::size_t>(k)];
    const auto [w, h] = predict::symmetric_size(m.width, m.height, sym);
    const auto cells = static_cast<std::size_t>(m.cell_count());
    b.observed.resize(cells);
    b.obstacle.resize(cells);
    b.building.resize(cells);
    predict::apply_symmetry(s.observed, m.width, m.height, sym, b.observed);
    predict::apply_symmetry(m.obstacle, m.width, m.height, sym, b.obstacle);
    predict::apply_symmetry(m.building, m.width, m.height, sym, b.building);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const auto i = static_cast<std::size_t>(y * w + x);
        const std::uint8_t v = b.observed[i];
        const bool unknown = v == models::kCellUnknown;
        b.input.at(k, y, x, unknown ? 2 : v == models::kCellObstacle ? 1 : 0) = 1.0F;
        const bool wall = b.obstacle[i] != 0;
        b.targets.at(k, y, x, 0) = wall ? 1.0F : 0.0F;
        const std::size_t o = static_cast<std::size_t>(k) * plane + static_cast<std::size_t>(y * cols + x);
        const bool inside = b.building[i] != 0;
        b.unobserved[o] = inside && unknown ? 1 : 0;
        const CellLoss l = cell_loss(mode, c, inside, !unknown, wall);
        b.mask[o] = l.counted ? 1 : 0;
        b.weights[o] = l.weight;
      }
    }
  }
}

// make_dataset, or with dataset_cache set the samples of DATASET_CACHE/name when their key matches (a file for
// another key is an error naming it); a dataset made here is written there.
predict::Dataset cached_dataset(std::vector<Map> maps, const predict::DatasetConfig& dc, const PredictorTrainConfig& c,
                                const char* name) {
  if (c.dataset_cache.empty()) return predict::make_dataset(std::move(maps), dc, c.dataset_threads);
  const std::filesystem::path file = std::filesystem::path(c.dataset_cache) / name;
  const std::string key = predict::dataset_key(maps, dc);
  if (std::filesystem::exists(file)) {
    predict::Dataset d;
    d.samples = predict::read_samples(file, key, maps);
    d.maps = std::move(maps);
    spdlog::info("dataset: read {} observations from {}", d.samples.size(), file.string());
    return d;
  }
  predict::Dataset d = predict::make_dataset(std::move(maps), dc, c.dataset_threads);
  std::filesystem::create_directories(file.parent_path());
  predict::write_samples(file, key, d.samples);
  spdlog::info("dataset: wrote {} observations to {}", d.samples.size(), file.string());
  return d;
}

struct ValidationLoss {
  double loss = 0.0;            // the training loss on validation samples
  double bce_unobserved = 0.0;  // plain BCE over their unobserved building cells
};

ValidationLoss validation_loss(models::MapPredictor& model, const predict::Dataset& val, int count, int stride,
                               const PredictorTrainConfig& c, Batch& b) {
  ValidationLoss out;
  const int total = std::min(count, static_cast<int>(val.samples.size()));
  double cells_loss = 0.0;
  double cells_unobserved = 0.0;
  std::vector<std::size_t> picks;
  std::vector<int> identity;
  for (int first = 0; first < total; first += c.batch_size) {
    const int n = std::min(c.batch_size, total - first);
    picks.resize(static_cast<std::size_t>(n));
    // Evenly spread over the validation set (its samples come map by map, so the first `count` would be
    // the first few maps only).
    for (int k = 0; k < n; ++k)
      picks[static_cast<std::size_t>(k)] =
          static_cast<std::size_t>(first + k) * val.samples.size() / static_cast<std::size_t>(total);
    identity.assign(static_cast<std::size_t>(n), 0);
    assemble(val, picks, identity, stride, c, b);
    const nn::Tensor& logits = model.forward(b.input);
    double m1 = 0.0, m2 = 0.0;
    for (std::size_t i = 0; i < b.mask.size(); ++i) {
      m1 += b.mask[i];
      m2 += b.unobserved[i];
    }
    out.loss += nn::bce_with_logits(logits, b.targets, b.grad, {.weights = b.weights, .mask = b.mask}) * m1;
    out.bce_unobserved += nn::bce_with_logits(logits, b.targets, b.grad, {.weights = {}, .mask = b.unobserved}) * m2;
    cells_loss += m1;
    cells_unobserved += m2;
  }
  out.loss /= std::max(cells_loss, 1.0);
  out.bce_unobserved /= std::max(cells_unobserved, 1.0);
  return out;
}

struct TrainState {
  std::int64_t step = 0;
  double train_seconds = 0.0;
  nn::Rng::State rng{};
};

nlohmann::json state_json(const TrainState& s) {
  return {{"step", s.step}, {"train_seconds", s.train_seconds}, {"rng", {s.rng[0], s.rng[1], s.rng[2], s.rng[3]}}};
}

TrainState state_from(const nn::Metadata& m, const std::filesystem::path& path) {
  const auto it = m.find("predictor.state");
  if (it == m.end())
    throw std::runtime_error(fmt::format("{}: no predictor.state (not a train-predictor checkpoint)", path.string()));
  try {
    const auto j = nlohmann::json::parse(it->second);
    TrainState s;
    s.step = j.at("step").get<std::int64_t>();
    s.train_seconds = j.at("train_seconds").get<double>();
    for (std::size_t i = 0; i < 4; ++i) s.rng[i] = j.at("rng").at(i).get<std::uint64_t>();
    return s;
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: bad predictor.state: {}", path.string(), e.what()));
  }
}

}  // namespace

LossCells parse_loss_cells(const std::string& text) {
  if (text == "unobserved") return LossCells::kUnobserved;
  if (text == "building") return LossCells::kBuilding;
  if (text == "all") return LossCells::kAll;
  throw std::invalid_argument(fmt::format("loss_cells = '{}' (unobserved | building | all)", text));
}

CellLoss cell_loss(LossCells mode, const PredictorTrainConfig& c, bool in_building, bool observed, bool obstacle) {
  const bool counted = mode == LossCells::kAll || (in_building && (!observed || mode == LossCells::kBuilding));
  if (!counted) return {};
  return {.counted = true, .weight = (observed ? c.observed_weight : 1.0F) * (obstacle ? c.obstacle_weight : 1.0F)};
}

ConfigTable predictor_train_config_table(PredictorTrainConfig& c) {
  ConfigTable t;
  t.add("channels", &c.channels, "encoder widths c_1..c_L, comma-separated");
  t.add("strides", &c.strides, "encoder strides s_1..s_L (1 or 2), comma-separated");
  t.add("validation_fraction", &c.validation_fraction, "share of the maps (the last ones) kept for validation");
  t.add("seed", &c.seed, "seed of weights, dataset and batch order");
  t.add("episodes_per_map", &c.episodes_per_map, "dataset: explorer episodes per map");
  t.add("snapshots_per_episode", &c.snapshots_per_episode, "dataset: observations kept per episode");
  t.add("min_exposure", &c.min_exposure, "dataset: lowest frontier snapshot exposure");
  t.add("max_exposure", &c.max_exposure, "dataset: highest frontier snapshot exposure");
  t.add("random_walk_fraction", &c.random_walk_fraction, "dataset: share of random-walk episodes");
  t.add("nearest_frontier", &c.nearest_frontier,
        "dataset: frontier episodes use the nearest-frontier planner (cheaper)");
  t.add("dataset_threads", &c.dataset_threads, "threads making the dataset and the tuning observations");
  t.add("dataset_cache", &c.dataset_cache,
        "folder for the made datasets (train.samples, validation.samples), reused when their key matches; empty = off");
  t.add("augment", &c.augment, "random flips and quarter turns of every drawn sample");
  t.add("batch_size", &c.batch_size, "samples per Adam step");
  t.add("learning_rate", &c.learning_rate, "Adam step size at the start");
  t.add("final_lr_fraction", &c.final_lr_fraction, "the step size decays linearly to this fraction");
  t.add("total_steps", &c.total_steps, "Adam steps");
  t.add("max_minutes", &c.max_minutes, "also stop after this much training time (0 = no limit)");
  t.add("max_grad_norm", &c.max_grad_norm, "global gradient-norm clip (0 = off)");
  t.add("loss_cells", &c.loss_cells, "cells the loss covers: unobserved | building | all");
  t.add("observed_weight", &c.observed_weight, "loss weight of observed cells (loss_cells building | all)");
  t.add("obstacle_weight", &c.obstacle_weight, "loss weight of obstacle cells");
  t.add("threads", &c.threads, "threads of the network");
  t.add("log_seconds", &c.log_seconds, "progress line interval in seconds");
  t.add("eval_every", &c.eval_every, "steps between validation losses (metrics.jsonl records)");
  t.add("validation_samples", &c.validation_samples, "validation observations the loss is measured on");
  t.add("checkpoint_seconds", &c.checkpoint_seconds, "interval of checkpoints/latest.safetensors in seconds");
  t.add("target_precision", &c.target_precision, "δ tuner: required precision of each class on unobserved cells");
  t.add("tune_levels", &c.tune_levels, "δ tuner: exposure levels of the frontier observations, comma-separated");
  t.add("tune_maps", &c.tune_maps, "δ tuner: validation maps used (0 = all)");
  return t;
}

void validate(const PredictorTrainConfig& c) {
  auto fail = [](const char* field, const auto& value) {
    throw std::invalid_argument(fmt::format("predictor config: {} = {} is out of range", field, value));
  };
  (void)model_config(c, 32 * 1024);  // channels / strides parse (sizes are checked against the maps later)
  if (!(c.validation_fraction > 0.0 && c.validation_fraction < 1.0)) fail("validation_fraction", c.validation_fraction);
  predict::validate(dataset_config(c, 0));
  if (c.batch_size < 1 || c.batch_size > 4096) fail("batch_size", c.batch_size);
  if (!(c.learning_rate > 0.0F) || !std::isfinite(c.learning_rate)) fail("learning_rate", c.learning_rate);
  if (!(c.final_lr_fraction >= 0.0F && c.final_lr_fraction <= 1.0F)) fail("final_lr_fraction", c.final_lr_fraction);
  if (c.total_steps < 1) fail("total_steps", c.total_steps);
  if (!(c.max_minutes >= 0.0)) fail("max_minutes", c.max_minutes);
  if (!(c.max_grad_norm >= 0.0F)) fail("max_grad_norm", c.max_grad_norm);
  (void)parse_loss_cells(c.loss_cells);
  if (!(c.observed_weight >= 0.0F) || !(c.obstacle_weight > 0.0F))
    fail("observed_weight / obstacle_weight", c.observed_weight);
  if (c.threads < 1 || c.threads > 64) fail("threads", c.threads);
  if (c.dataset_threads < 1 || c.dataset_threads > 64) fail("dataset_threads", c.dataset_threads);
  if (!(c.log_seconds > 0.0)) fail("log_seconds", c.log_seconds);
  if (c.eval_every < 1) fail("eval_every", c.eval_every);
  if (c.validation_samples < 1) fail("validation_samples", c.validation_samples);
  if (!(c.checkpoint_seconds > 0.0)) fail("checkpoint_seconds", c.checkpoint_seconds);
  if (!(c.target_precision > 0.0 && c.target_precision <= 1.0)) fail("target_precision", c.target_precision);
  const auto levels = parse_number_list(c.tune_levels, "tune_levels");
  for (double l : levels) {
    if (!(l > 0.0 && l <= 1.0)) fail("tune_levels", c.tune_levels);
  }
  if (!std::is_sorted(levels.begin(), levels.end())) fail("tune_levels (ascending)", c.tune_levels);
  if (c.tune_maps < 0) fail("tune_maps", c.tune_maps);
}

PredictorTrainResult train_predictor(const PredictorTrainOptions& options) {
  PredictorTrainConfig c = options.config;
  validate(c);
  const auto n_maps = options.maps.size();
  const auto n_val = static_cast<std::size_t>(std::ceil(c.validation_fraction * static_cast<double>(n_maps)));
  if (n_maps < 2 || n_val < 1 || n_val >= n_maps) {
    throw std::invalid_argument(
        fmt::format("train-predictor: {} maps cannot be split {} / {} into training and validation", n_maps,
                    n_maps - std::min(n_val, n_maps), n_val));
  }
  std::vector<Map> train_maps(options.maps.begin(), options.maps.end() - static_cast<std::ptrdiff_t>(n_val));
  std::vector<Map> val_maps(options.maps.end() - static_cast<std::ptrdiff_t>(n_val), options.maps.end());
  int side = 1;
  for (const Map& m : options.maps) side = std::max({side, m.width, m.height});
  models::MapPredictorConfig mc = model_config(c, 32);
  const int stride = mc.total_stride();
  const int canvas = (side + stride - 1) / stride * stride;
  mc.height = mc.width = canvas;

  std::filesystem::create_directories(options.run_dir / "checkpoints");
  const auto latest = options.run_dir / "checkpoints" / "latest.safetensors";
  std::unique_ptr<models::MapPredictor> model;
  std::unique_ptr<nn::Adam> adam;
  TrainState state;
  state.rng = nn::Rng(c.seed ^ 0x5EEDBA7C4ULL).state();
  if (!options.resume_from.empty()) {
    auto loaded = models::load_map_predictor(options.resume_from, c.threads);
    if (!loaded.optimizer)
      throw std::runtime_error(fmt::format("{}: no optimiser state to resume from", options.resume_from.string()));
    state = state_from(loaded.metadata, options.resume_from);
    model = std::move(loaded.model);
    adam = std::move(loaded.optimizer);
    spdlog::info("resumed {} at step {} ({:.0f}s trained)", options.resume_from.string(), state.step,
                 state.train_seconds);
  } else {
    model = std::make_unique<models::MapPredictor>(mc, c.threads);
    model->initialize(c.seed);
    adam = std::make_unique<nn::Adam>(model->parameters(), nn::AdamConfig{.lr = c.learning_rate, .eps = 1e-8F});
  }
  if (model->config().total_stride() != stride || model->padded(side) != canvas) {
    throw std::runtime_error("train-predictor: the checkpoint's network does not fit these maps");
  }

  auto t0 = Clock::now();
  const predict::Dataset train = cached_dataset(std::move(train_maps), dataset_config(c, 1), c, "train.samples");
  const predict::Dataset val = cached_dataset(val_maps, dataset_config(c, 2), c, "validation.samples");
  spdlog::info(
      "dataset: {} training observations from {} maps, {} validation observations from {} maps, {:.0f}s; "
      "{} parameters, inputs padded per batch, at most {}x{}",
      train.samples.size(), train.maps.size(), val.samples.size(), val.maps.size(), seconds_since(t0),
      model->parameters().flat_size(), canvas, canvas);
  if (train.samples.empty() || val.samples.empty()) throw std::runtime_error("train-predictor: the dataset is empty");

  ConfigTable table = predictor_train_config_table(c);
  std::ofstream metrics(options.run_dir / "metrics.jsonl", std::ios::app);
  if (!metrics)
    throw std::runtime_error(
        fmt::format("{}: cannot open for appending", (options.run_dir / "metrics.jsonl").string()));
  auto save = [&](const std::filesystem::path& path, bool with_optimizer, const nn::Metadata& more) {
    nn::Metadata extra = more;
    extra["predictor.train_config"] = table.to_json().dump();
    extra["predictor.state"] = state_json(state).dump();
    extra["predictor.maps"] = options.maps_label;
    extra["predictor.validation_maps"] = fmt::format("the last {} of {} maps", n_val, n_maps);
    models::save_model(path, *model, with_optimizer ? adam.get() : nullptr, extra);
  };

  install_stop_handlers();
  nn::Rng rng;
  rng.set_state(state.rng);
  Batch batch;
  Batch val_batch;
  std::vector<std::size_t> picks(static_cast<std::size_t>(c.batch_size));
  std::vector<int> symmetries(static_cast<std::size_t>(c.batch_size));
  std::vector<std::pair<int, int>> sizes;
  const SizeBuckets buckets = size_buckets(train, stride);
  spdlog::info("batches: {} size buckets (padded long x short side: samples){}", buckets.members.size(), [&] {
    std::string text;
    for (std::size_t b = 0; b < buckets.members.size(); ++b)
      text += fmt::format(" {}x{}: {}", buckets.sides[b].first, buckets.sides[b].second, buckets.members[b].size());
    return text;
  }());
  double pixels = 0.0;  // padded input cells trained on in this run (the mean batch size goes to the log)
  const double limit_s = c.max_minutes * 60.0;
  double loss_sum = 0.0;
  int loss_count = 0;
  double last_val = std::nan("");
  const double seconds_before = state.train_seconds;
  const std::int64_t steps_before = state.step;
  auto last_log = Clock::now();
  auto last_checkpoint = Clock::now();
  auto progress = [&] {
    const double by_steps = static_cast<double>(state.step) / static_cast<double>(c.total_steps);
    return std::min(1.0, limit_s > 0.0 ? std::max(by_steps, state.train_seconds / limit_s) : by_steps);
  };
  // train_seconds counts the training steps only (not validation, logging or checkpoints).
  while (state.step < c.total_steps && !(limit_s > 0.0 && state.train_seconds >= limit_s) && !stop_flag().load()) {
    const auto step_start = Clock::now();
    const float lr = c.learning_rate * static_cast<float>(1.0 - (1.0 - c.final_lr_fraction) * progress());
    adam->set_lr(lr);
    // The first sample is drawn from all, the others from its size bucket (so each is uniform over all).
    const std::vector<std::size_t>* bucket = nullptr;
    for (std::size_t k = 0; k < picks.size(); ++k) {
      if (k == 0) {
        picks[k] = static_cast<std::size_t>(rng.next() % train.samples.size());
        bucket = &buckets.members[buckets.bucket_of[picks[k]]];
      } else {
        picks[k] = (*bucket)[static_cast<std::size_t>(rng.next() % bucket->size())];
      }
      symmetries[k] = c.augment ? static_cast<int>(rng.next() % predict::kSymmetries) : 0;
    }
    if (c.augment) {
      sizes.resize(picks.size());
      for (std::size_t k = 0; k < picks.size(); ++k) {
        const Map& m = train.maps[static_cast<std::size_t>(train.samples[picks[k]].map)];
        sizes[k] = {m.width, m.height};
      }
      orient_batch(sizes, stride, symmetries);
    }
    assemble(train, picks, symmetries, stride, c, batch);
    pixels += static_cast<double>(batch.rows) * static_cast<double>(batch.cols) * static_cast<double>(picks.size());
    const nn::Tensor& logits = model->forward(batch.input);
    const double loss =
        nn::bce_with_logits(logits, batch.targets, batch.grad, {.weights = batch.weights, .mask = batch.mask});
    model->parameters().zero_grads();
    model->backward(batch.grad);
    if (c.max_grad_norm > 0.0F) nn::clip_grad_norm(model->parameters().grads(), c.max_grad_norm);
    adam->step(model->parameters());
    ++state.step;
    loss_sum += loss;
    ++loss_count;
    state.train_seconds += seconds_since(step_start);
    const double sps = static_cast<double>((state.step - steps_before) * c.batch_size) /
                       std::max(state.train_seconds - seconds_before, 1e-9);
    if (state.step % c.eval_every == 0 || state.step == c.total_steps) {
      const ValidationLoss v = validation_loss(*model, val, c.validation_samples, stride, c, val_batch);
      last_val = v.bce_unobserved;
      metrics << nlohmann::json{{"step", state.step},
                                {"samples", state.step * c.batch_size},
                                {"epoch", static_cast<double>(state.step * c.batch_size) /
                                              static_cast<double>(train.samples.size())},
                                {"train_seconds", state.train_seconds},
                                {"charts/learning_rate", lr},
                                {"charts/samples_per_s", sps},
                                {"losses/train", loss_sum / std::max(loss_count, 1)},
                                {"losses/val", v.loss},
                                {"losses/val_bce_unobserved", v.bce_unobserved}}
                     .dump()
              << '\n'
              << std::flush;
      loss_sum = 0.0;
      loss_count = 0;
    }
    if (seconds_since(last_log) >= c.log_seconds) {
      const double remaining = (1.0 - progress()) * state.train_seconds / std::max(progress(), 1e-9);
      spdlog::info(
          "step {}/{} ({:.1f}%) | {:.0f} samples/s | mean input {:.0f} cells | loss {:.4f} | val BCE unobserved {:.4f} "
          "| "
          "lr {:.2e} | ETA {:.0f}s",
          state.step, c.total_steps, 100.0 * progress(), sps,
          pixels / static_cast<double>(std::max<std::int64_t>((state.step - steps_before) * c.batch_size, 1)), loss,
          last_val, lr, remaining);
      last_log = Clock::now();
    }
    if (seconds_since(last_checkpoint) >= c.checkpoint_seconds) {
      state.rng = rng.state();
      save(latest, true, {});
      last_checkpoint = Clock::now();
    }
  }
  state.rng = rng.state();
  save(latest, true, {});
  spdlog::info("trained {} steps in {:.0f}s; tuning the thresholds on validation maps", state.step,
               state.train_seconds);

  // δ tuning on frontier observations of the validation maps.
  std::vector<Map> tune_maps(
      val_maps.begin(),
      val_maps.begin() +
          static_cast<std::ptrdiff_t>(
              c.tune_maps == 0 ? val_maps.size() : std::min(val_maps.size(), static_cast<std::size_t>(c.tune_maps))));
  const auto levels = parse_number_list(c.tune_levels, "tune_levels");
  const auto by_level = predict::level_samples(tune_maps, levels, sim::EnvConfig{}, c.dataset_threads);
  std::vector<predict::Sample> samples;
  for (const auto& l : by_level) samples.insert(samples.end(), l.samples.begin(), l.samples.end());
  const auto probabilities = predict::predict_samples(*model, tune_maps, samples);
  const predict::TuneResult tuned =
      predict::tune_thresholds(tune_maps, samples, probabilities, {.target_precision = c.target_precision});
  nlohmann::json tuning{
      {"criterion",
       fmt::format("per class, the smallest delta on the grid whose decisions on unobserved building cells "
                   "have precision >= {}",
                   c.target_precision)},
      {"met", tuned.met},
      {"maps", tune_maps.size()},
      {"levels", levels},
      {"table", tuned.table}};
  std::size_t first = 0;
  for (const auto& l : by_level) {
    const std::vector<predict::Sample> part(samples.begin() + static_cast<std::ptrdiff_t>(first),
                                            samples.begin() + static_cast<std::ptrdiff_t>(first + l.samples.size()));
    const std::vector<std::vector<float>> p(
        probabilities.begin() + static_cast<std::ptrdiff_t>(first),
        probabilities.begin() + static_cast<std::ptrdiff_t>(first + l.samples.size()));
    first += l.samples.size();
    const auto counts = predict::count_predictions(tune_maps, part, p, tuned.thresholds);
    const auto s = predict::score(counts.synthesized);
    tuning["validation"].push_back({{"level", l.level},
                                    {"maps", counts.maps},
                                    {"synthesized", predict::to_json(s)},
                                    {"unobserved", predict::to_json(predict::score(counts.unobserved))}});
    spdlog::info(
        "validation at {:.0f}% exposure ({} maps): F1 free {:.4f} obstacle {:.4f} (decided cells: {:.4f} {:.4f}), "
        "decided {:.1f}%, accuracy {:.4f}",
        100.0 * l.level, counts.maps, s.free.f1, s.obstacle.f1, s.free.f1_decided, s.obstacle.f1_decided,
        100.0 * s.decided, s.accuracy);
  }
  spdlog::info("tuned delta_free = {}, delta_obstacle = {}{}", tuned.thresholds.delta_free,
               tuned.thresholds.delta_obstacle,
               tuned.met ? "" : " (the target precision was not reached on the grid: the most precise deltas)");
  metrics << nlohmann::json{{"step", state.step}, {"tuning", tuning}}.dump() << '\n' << std::flush;
  nn::Metadata extra{{"predictor.tuning", tuning.dump()}};
  predict::write_thresholds(tuned.thresholds, extra);
  save(latest, true, extra);
  PredictorTrainResult result;
  result.predictor = options.run_dir / "predictor.safetensors";
  save(result.predictor, false, extra);
  result.steps = state.step;
  result.train_seconds = state.train_seconds;
  result.delta_free = tuned.thresholds.delta_free;
  result.delta_obstacle = tuned.thresholds.delta_obstacle;
  spdlog::info("saved {}", result.predictor.string());
  return result;
}

}  // namespace surveyor::learner
