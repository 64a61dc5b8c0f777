#pragma once
// A model's parameters, and optionally its Adam state, in one safetensors file:
//   tensors   "<parameter>"            e.g. "conv1.weight", float32, the parameter's shape
//             "optim.m.<parameter>"    Adam's first moment (same shape), when an optimiser is saved
//             "optim.v.<parameter>"    Adam's second moment
//   metadata  "surveyor.format_version" = "1"; with an optimiser "optim.step" (Adam's t) and "optim.config"
//             ({"lr", "beta1", "beta2", "eps"} as JSON); and every entry the caller passes (model kind,
//             architecture JSON, counters, configs, ...).
// Loading is all-or-nothing: every parameter must be present as F32 with its exact shape and no unknown
// tensor may appear; otherwise nothing is changed and the error names the file, the tensor and the problem.
#include <filesystem>
#include <string_view>

#include "common/nn/io/safetensors.hpp"
#include "common/nn/optim/adam.hpp"
#include "common/nn/parameters.hpp"

namespace surveyor::nn {

inline constexpr std::string_view kCheckpointFormatVersion = "1";

// Writes atomically. `adam` may be null (weights only, e.g. a shipped model).
void save_checkpoint(const std::filesystem::path& path, const ParameterStore& parameters, const Adam* adam,
                     const Metadata& metadata);
[[nodiscard]] std::string serialize_checkpoint(const ParameterStore& parameters, const Adam* adam,
                                               const Metadata& metadata);

struct LoadedCheckpoint {
  Metadata metadata;
  bool has_optimizer = false;  // the file held Adam state (restored when an Adam was passed)
};

// Restores parameters (and Adam's m, v, t when `adam` is given and the file has them).
LoadedCheckpoint load_checkpoint(const SafetensorsReader& file, ParameterStore& parameters, Adam* adam);
LoadedCheckpoint load_checkpoint(const std::filesystem::path& path, ParameterStore& parameters, Adam* adam);

// The metadata alone, for building the right model before loading it. Validates the whole file.
[[nodiscard]] Metadata read_checkpoint_metadata(const std::filesystem::path& path);

// The Adam configuration a checkpoint recorded ("optim.config"), or `fallback` if it has none.
[[nodiscard]] AdamConfig adam_config_from(const Metadata& metadata, const AdamConfig& fallback = {});

}  // namespace surveyor::nn
