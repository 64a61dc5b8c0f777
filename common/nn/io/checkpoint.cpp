#include "common/nn/io/checkpoint.hpp"

#include <charconv>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace surveyor::nn {
namespace {

constexpr std::string_view kMomentM = "optim.m.";
constexpr std::string_view kMomentV = "optim.v.";

std::vector<std::int64_t> shape_of(const ParameterInfo& p) { return {p.shape.begin(), p.shape.end()}; }

[[noreturn]] void fail(const SafetensorsReader& file, const std::string& what) {
  throw std::runtime_error(fmt::format("checkpoint {}: {}", file.source(), what));
}

SafetensorsWriter make_writer(const ParameterStore& parameters, const Adam* adam, const Metadata& metadata) {
  SafetensorsWriter writer;
  for (const auto& [key, value] : metadata) writer.set_metadata(key, value);
  writer.set_metadata("surveyor.format_version", std::string(kCheckpointFormatVersion));
  const auto& layout = parameters.layout();
  for (std::size_t i = 0; i < layout.size(); ++i) {
    writer.add_f32(layout[i].name, shape_of(layout[i]), parameters.value(static_cast<int>(i)));
  }
  if (adam != nullptr) {
    if (adam->size() != parameters.flat_size()) {
      throw std::invalid_argument(
          fmt::format("save_checkpoint: Adam of {} floats for parameters of {}", adam->size(), parameters.flat_size()));
    }
    writer.set_metadata("optim.step", std::to_string(adam->steps()));
    const AdamConfig& c = adam->config();
    writer.set_metadata("optim.config",
                        nlohmann::json{{"lr", c.lr}, {"beta1", c.beta1}, {"beta2", c.beta2}, {"eps", c.eps}}.dump());
    for (const auto& p : layout)
      writer.add_f32(std::string(kMomentM) + p.name, shape_of(p), adam->m().subspan(p.offset, p.size));
    for (const auto& p : layout)
      writer.add_f32(std::string(kMomentV) + p.name, shape_of(p), adam->v().subspan(p.offset, p.size));
  }
  return writer;
}

}  // namespace

std::string serialize_checkpoint(const ParameterStore& parameters, const Adam* adam, const Metadata& metadata) {
  return make_writer(parameters, adam, metadata).serialize();
}

void save_checkpoint(const std::filesystem::path& path, const ParameterStore& parameters, const Adam* adam,
                     const Metadata& metadata) {
  make_writer(parameters, adam, metadata).write(path);
}

LoadedCheckpoint load_checkpoint(const SafetensorsReader& file, ParameterStore& parameters, Adam* adam) {
  const auto version = file.metadata().find("surveyor.format_version");
  if (version == file.metadata().end())
    fail(file, "no surveyor.format_version in __metadata__ (not a Surveyor checkpoint)");
  if (version->second != kCheckpointFormatVersion) {
    fail(file, fmt::format("format version {} (this build reads {})", version->second, kCheckpointFormatVersion));
  }
  const auto& layout = parameters.layout();
  for (const TensorEntry& e : file.tensors()) {
    std::string_view name = e.name;
    const bool moment = name.starts_with(kMomentM) || name.starts_with(kMomentV);
    if (moment) name.remove_prefix(kMomentM.size());
    if (parameters.find(name) < 0)
      fail(file, fmt::format("unexpected tensor '{}' (the model has no such parameter)", e.name));
  }
  const bool has_optimizer = file.find(std::string(kMomentM) + layout.front().name) != nullptr;

  // Read everything into fresh buffers first, so a bad file leaves the model untouched.
  AlignedFloats values(parameters.flat_size(), 0.0f);
  AlignedFloats m;
  AlignedFloats v;
  for (const auto& p : layout) file.read_f32(p.name, shape_of(p), {values.data() + p.offset, p.size});
  std::int64_t step = 0;
  if (has_optimizer && adam != nullptr) {
    if (adam->size() != parameters.flat_size()) {
      throw std::invalid_argument(
          fmt::format("load_checkpoint: Adam of {} floats for parameters of {}", adam->size(), parameters.flat_size()));
    }
    m.assign(parameters.flat_size(), 0.0f);
    v.assign(parameters.flat_size(), 0.0f);
    for (const auto& p : layout) {
      file.read_f32(std::string(kMomentM) + p.name, shape_of(p), {m.data() + p.offset, p.size});
      file.read_f32(std::string(kMomentV) + p.name, shape_of(p), {v.data() + p.offset, p.size});
    }
    const auto it = file.metadata().find("optim.step");
    if (it == file.metadata().end()) fail(file, "optimiser moments present but no optim.step");
    const auto [end, ec] = std::from_chars(it->second.data(), it->second.data() + it->second.size(), step);
    if (ec != std::errc{} || end != it->second.data() + it->second.size() || step < 0) {
      fail(file, fmt::format("optim.step '{}' is not a non-negative integer", it->second));
    }
  }
  parameters.set_values(values);
  if (has_optimizer && adam != nullptr) {
    std::copy(m.begin(), m.end(), adam->m().begin());
    std::copy(v.begin(), v.end(), adam->v().begin());
    adam->set_steps(step);
  }
  return LoadedCheckpoint{file.metadata(), has_optimizer};
}

LoadedCheckpoint load_checkpoint(const std::filesystem::path& path, ParameterStore& parameters, Adam* adam) {
  return load_checkpoint(SafetensorsReader::from_file(path), parameters, adam);
}

Metadata read_checkpoint_metadata(const std::filesystem::path& path) {
  return SafetensorsReader::from_file(path).metadata();
}

AdamConfig adam_config_from(const Metadata& metadata, const AdamConfig& fallback) {
  const auto it = metadata.find("optim.config");
  if (it == metadata.end()) return fallback;
  const auto j = nlohmann::json::parse(it->second, nullptr, false);
  AdamConfig c = fallback;
  if (!j.is_object()) return c;
  auto get = [&](const char* key, float& out) {
    if (j.contains(key) && j.at(key).is_number()) out = j.at(key).get<float>();
  };
  get("lr", c.lr);
  get("beta1", c.beta1);
  get("beta2", c.beta2);
  get("eps", c.eps);
  return c;
}

}  // namespace surveyor::nn
