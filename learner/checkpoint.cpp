#include "learner/checkpoint.hpp"

#include <cstring>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "common/util/atomic_file.hpp"
#include "learner/actor_critic.hpp"

namespace surveyor::learner {
namespace {

constexpr const char* kModelKind = "surveyor.actor_critic.nature_cnn";
constexpr std::uint64_t kMaxHeader = 16 * 1024 * 1024;

struct TensorRecord {
  std::string name;
  std::vector<int> shape;
  const float* data;
  std::size_t count;
};

std::string rng_text(const nn::Rng::State& s) { return fmt::format("{} {} {} {}", s[0], s[1], s[2], s[3]); }

nn::Rng::State rng_from_text(const std::string& text, const std::string& where) {
  nn::Rng::State s{};
  std::istringstream in(text);
  for (auto& w : s) {
    if (!(in >> w)) throw std::runtime_error(fmt::format("{}: malformed RNG state '{}'", where, text));
  }
  return s;
}

// The safetensors layout: u64 LE header length, JSON header, then the raw little-endian tensors.
std::string encode(const std::vector<TensorRecord>& tensors, const nlohmann::json& metadata) {
  nlohmann::json header = nlohmann::json::object();
  std::size_t offset = 0;
  for (const auto& t : tensors) {
    const std::size_t bytes = t.count * sizeof(float);
    header[t.name] = {{"dtype", "F32"}, {"shape", t.shape}, {"data_offsets", {offset, offset + bytes}}};
    offset += bytes;
  }
  nlohmann::json meta = nlohmann::json::object();
  for (const auto& [k, v] : metadata.items()) meta[k] = v.is_string() ? v.get<std::string>() : v.dump();
  header["__metadata__"] = meta;
  std::string h = header.dump();
  while ((8 + h.size()) % 8 != 0) h.push_back(' ');  // keep the data 8-byte aligned, as safetensors does
  std::string out(8, '\0');
  const std::uint64_t n = h.size();
  for (int i = 0; i < 8; ++i) out[static_cast<std::size_t>(i)] = static_cast<char>((n >> (8 * i)) & 0xFF);
  out += h;
  for (const auto& t : tensors) out.append(reinterpret_cast<const char*>(t.data), t.count * sizeof(float));
  return out;
}

struct Decoded {
  nlohmann::json header;
  std::string file;
  std::size_t data_start = 0;
};

Decoded decode(const std::filesystem::path& path) {
  Decoded d;
  d.file = read_file(path);
  const std::string where = path.string();
  if (d.file.size() < 8) throw std::runtime_error(fmt::format("{}: truncated checkpoint ({} bytes)", where, d.file.size()));
  std::uint64_t n = 0;
  for (int i = 0; i < 8; ++i) n |= static_cast<std::uint64_t>(static_cast<unsigned char>(d.file[static_cast<std::size_t>(i)])) << (8 * i);
  if (n > kMaxHeader || 8 + n > d.file.size()) {
    throw std::runtime_error(fmt::format("{}: header length {} exceeds the file ({} bytes)", where, n, d.file.size()));
  }
  try {
    d.header = nlohmann::json::parse(d.file.substr(8, n));
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(fmt::format("{}: header is not valid JSON: {}", where, e.what()));
  }
  if (!d.header.is_object()) throw std::runtime_error(fmt::format("{}: header is not a JSON object", where));
  d.data_start = 8 + n;
  return d;
}

// Copies tensor `name` into `out`, checking dtype, shape and offsets.
void read_tensor(const Decoded& d, const std::string& where, const std::string& name, const std::vector<int>& shape,
                 std::span<float> out) {
  if (!d.header.contains(name)) throw std::runtime_error(fmt::format("{}: tensor '{}' is missing", where, name));
  const auto& t = d.header.at(name);
  if (!t.is_object() || t.value("dtype", "") != "F32") throw std::runtime_error(fmt::format("{}: tensor '{}' is not F32", where, name));
  if (!t.contains("shape") || t.at("shape") != nlohmann::json(shape)) {
    throw std::runtime_error(fmt::format("{}: tensor '{}' has shape {}, expected {}", where, name,
                                         t.contains("shape") ? t.at("shape").dump() : "none", nlohmann::json(shape).dump()));
  }
  const auto& off = t.at("data_offsets");
  if (!off.is_array() || off.size() != 2 || !off[0].is_number_unsigned() || !off[1].is_number_unsigned()) {
    throw std::runtime_error(fmt::format("{}: tensor '{}' has malformed data_offsets", where, name));
  }
  const auto b = off[0].get<std::uint64_t>();
  const auto e = off[1].get<std::uint64_t>();
  if (e < b || e - b != out.size() * sizeof(float) || d.data_start + e > d.file.size()) {
    throw std::runtime_error(fmt::format("{}: tensor '{}' data [{}, {}) does not fit {} floats in the file", where, name, b, e, out.size()));
  }
  std::memcpy(out.data(), d.file.data() + d.data_start + b, out.size() * sizeof(float));
}

std::string meta(const Decoded& d, const std::string& where, const char* key) {
  const auto& m = d.header.contains("__metadata__") ? d.header.at("__metadata__") : nlohmann::json();
  if (!m.is_object() || !m.contains(key) || !m.at(key).is_string()) {
    throw std::runtime_error(fmt::format("{}: metadata field '{}' is missing", where, key));
  }
  return m.at(key).get<std::string>();
}

}  // namespace

void save_policy_checkpoint(const std::filesystem::path& path, const rl::Policy& policy, const Adam* adam,
                            const PolicyCheckpoint& info) {
  const nn::ParameterStore& p = policy.graph().parameters();
  std::vector<TensorRecord> tensors;
  for (const auto& t : p.layout()) tensors.push_back({t.name, t.shape, p.values().data() + t.offset, t.size});
  if (adam != nullptr) {
    tensors.push_back({"optim.m", {static_cast<int>(adam->m().size())}, adam->m().data(), adam->m().size()});
    tensors.push_back({"optim.v", {static_cast<int>(adam->v().size())}, adam->v().data(), adam->v().size()});
  }
  PpoConfig config = info.config;
  const nlohmann::json metadata{
      {"model_kind", kModelKind},
      {"format_version", "1"},
      {"architecture", policy.graph().architecture().dump()},
      {"ppo_config", ppo_config_table(config).to_json().dump()},
      {"maps", info.maps_label},
      {"updates", std::to_string(info.counters.updates)},
      {"env_steps", std::to_string(info.counters.env_steps)},
      {"policy_version", std::to_string(info.counters.policy_version)},
      {"sampling_rng", rng_text(info.counters.sampling_rng)},
      {"shuffle_rng", rng_text(info.counters.shuffle_rng)},
      {"env_rng", std::to_string(info.counters.env_rng)},
      {"optim_steps", std::to_string(adam != nullptr ? adam->steps() : 0)},
      {"extra", info.extra.is_null() ? "{}" : info.extra.dump()}};
  write_file_atomically(path, encode(tensors, metadata));
}

LoadedPolicy load_policy_checkpoint(const std::filesystem::path& path, int threads) {
  const std::string where = path.string();
  const Decoded d = decode(path);
  if (meta(d, where, "model_kind") != kModelKind) {
    throw std::runtime_error(fmt::format("{}: model_kind '{}' is not a Surveyor PPO policy", where, meta(d, where, "model_kind")));
  }
  LoadedPolicy out;
  try {
    ConfigTable table = ppo_config_table(out.info.config);
    table.load_json(nlohmann::json::parse(meta(d, where, "ppo_config")), where + ": ppo_config");
    out.info.counters.updates = std::stoll(meta(d, where, "updates"));
    out.info.counters.env_steps = std::stoll(meta(d, where, "env_steps"));
    out.info.counters.policy_version = std::stoull(meta(d, where, "policy_version"));
    out.info.counters.env_rng = std::stoull(meta(d, where, "env_rng"));
    out.info.extra = nlohmann::json::parse(meta(d, where, "extra"));
  } catch (const std::logic_error& e) {  // stoll / json parse failures
    throw std::runtime_error(fmt::format("{}: malformed metadata: {}", where, e.what()));
  }
  out.info.counters.sampling_rng = rng_from_text(meta(d, where, "sampling_rng"), where);
  out.info.counters.shuffle_rng = rng_from_text(meta(d, where, "shuffle_rng"), where);
  out.info.maps_label = meta(d, where, "maps");
  validate(out.info.config);
  const rl::VecEnvConfig env = vec_env_config(out.info.config, 1, 0);
  auto graph = make_actor_critic(env.observation.output, threads, 0);
  nn::ParameterStore& p = graph->parameters();
  for (const auto& t : p.layout()) read_tensor(d, where, t.name, t.shape, p.values().subspan(t.offset, t.size));
  out.has_optimizer = d.header.contains("optim.m");
  out.policy = std::make_unique<rl::Policy>(std::move(graph), env.observation, out.info.config.obs_scale);
  return out;
}

void load_optimizer_state(const std::filesystem::path& path, Adam& adam) {
  const std::string where = path.string();
  const Decoded d = decode(path);
  read_tensor(d, where, "optim.m", {static_cast<int>(adam.m().size())}, adam.m());
  read_tensor(d, where, "optim.v", {static_cast<int>(adam.v().size())}, adam.v());
  adam.set_steps(std::stoll(meta(d, where, "optim_steps")));
}

}  // namespace surveyor::learner
