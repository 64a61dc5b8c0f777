#include "common/predict/dataset.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "common/grid/moves.hpp"
#include "common/maps/byte_io.hpp"
#include "common/nn/rng.hpp"
#include "common/planning/frontier_planner.hpp"
#include "common/util/atomic_file.hpp"

namespace surveyor::predict {
namespace {

std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::uint64_t episode_seed(std::uint64_t seed, int map, int episode) {
  return mix(mix(mix(seed) ^ static_cast<std::uint64_t>(map)) ^ static_cast<std::uint64_t>(episode));
}

int uniform_int(nn::Rng& rng, int n) { return static_cast<int>(rng.uniform() * n) % n; }

Sample snapshot(const sim::MappingEnv& env, int map, Explorer explorer) {
  const std::uint8_t* v = env.knowledge().values();
  return Sample{.map = map,
                .exposure = static_cast<float>(env.exposure()),
                .explorer = explorer,
                .observed = std::vector<std::uint8_t>(v, v + env.truth().cell_count())};
}

Cell random_free_cell(const Map& map, nn::Rng& rng) {
  std::vector<int> free;
  for (int i = 0; i < map.cell_count(); ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (map.building[u] != 0 && map.obstacle[u] == 0) free.push_back(i);
  }
  const int i = free[static_cast<std::size_t>(uniform_int(rng, static_cast<int>(free.size())))];
  return Cell{i % map.width, i / map.width};
}

// Actions allowed on the known map (unknown and obstacle cells block).
int random_walk_action(const sim::MappingEnv& env, int previous, double persistence, nn::Rng& rng,
                       std::vector<std::uint8_t>& blocked) {
  const auto& k = env.knowledge();
  const auto n = static_cast<std::size_t>(k.width() * k.height());
  blocked.resize(n);
  for (std::size_t i = 0; i < n; ++i) blocked[i] = k.values()[i] != sim::kFreeValue ? 1 : 0;
  int allowed[kNumMoves];
  int count = 0;
  for (int a = 0; a < kNumMoves; ++a) {
    if (move_allowed(blocked.data(), k.width(), k.height(), env.agent(), a)) allowed[count++] = a;
  }
  const double keep = rng.uniform();
  if (previous >= 0 && keep < persistence && std::find(allowed, allowed + count, previous) != allowed + count)
    return previous;
  return count == 0 ? uniform_int(rng, kNumMoves) : allowed[uniform_int(rng, count)];
}

void run_episode(const Map& map, int map_index, int episode, const DatasetConfig& c, std::vector<Sample>& out) {
  nn::Rng rng(episode_seed(c.seed, map_index, episode));
  sim::EnvConfig env_config;
  env_config.max_steps = c.max_steps;
  env_config.target_exposure = 1.0;
  sim::MappingEnv env(env_config);
  const Cell start = c.random_start ? random_free_cell(map, rng) : map.start;
  env.reset(map, start);
  const bool walk = rng.uniform() < c.random_walk_fraction;
  std::vector<double> marks(static_cast<std::size_t>(c.snapshots_per_episode));
  for (double& m : marks) {
    m = walk ? 1.0 + std::floor(rng.uniform() * c.max_steps)
             : c.min_exposure + rng.uniform() * (c.max_exposure - c.min_exposure);
  }
  std::sort(marks.begin(), marks.end());
  std::size_t next = 0;
  int last_snapshot_step = -1;
  auto take_due = [&](double progress, Explorer e) {
    bool due = false;
    while (next < marks.size() && progress >= marks[next]) {
      due = true;
      ++next;
    }
    if (due && env.steps() != last_snapshot_step) {
      out.push_back(snapshot(env, map_index, e));
      last_snapshot_step = env.steps();
    }
  };
  if (walk) {
    std::vector<std::uint8_t> blocked;
    int previous = -1;
    while (next < marks.size() && !env.done()) {
      previous = random_walk_action(env, previous, c.walk_persistence, rng, blocked);
      env.step(previous);
      take_due(env.steps(), Explorer::kRandomWalk);
    }
    return;
  }
  planning::FrontierConfig frontier;
  if (c.nearest_frontier) frontier.mode = planning::FrontierMode::kNearest;
  planning::FrontierPlanner planner(frontier);
  planner.reset();
  take_due(env.exposure(), Explorer::kFrontier);
  while (next < marks.size() && !env.done()) {
    const auto action = planner.act(planning::PlannerInput{env.knowledge(), env.agent(), env.rays()});
    if (!action) break;
    env.step(*action);
    take_due(env.exposure(), Explorer::kFrontier);
  }
}

}  // namespace

void validate(const DatasetConfig& c) {
  auto fail = [](const char* field, auto value) {
    throw std::invalid_argument(fmt::format("dataset config: {} = {} is out of range", field, value));
  };
  if (c.episodes_per_map < 1) fail("episodes_per_map", c.episodes_per_map);
  if (c.snapshots_per_episode < 1) fail("snapshots_per_episode", c.snapshots_per_episode);
  if (!(c.min_exposure >= 0.0 && c.min_exposure <= 1.0)) fail("min_exposure", c.min_exposure);
  if (!(c.max_exposure >= c.min_exposure && c.max_exposure <= 1.0)) fail("max_exposure", c.max_exposure);
  if (!(c.random_walk_fraction >= 0.0 && c.random_walk_fraction <= 1.0))
    fail("random_walk_fraction", c.random_walk_fraction);
  if (!(c.walk_persistence >= 0.0 && c.walk_persistence <= 1.0)) fail("walk_persistence", c.walk_persistence);
  if (c.max_steps < 1) fail("max_steps", c.max_steps);
}

Dataset make_dataset(std::vector<Map> maps, const DatasetConfig& config, int threads) {
  validate(config);
  if (threads < 1) throw std::invalid_argument(fmt::format("make_dataset: threads = {}", threads));
  Dataset d;
  d.maps = std::move(maps);
  std::vector<std::vector<Sample>> per_map(d.maps.size());
  auto work = [&](std::size_t first) {
    for (std::size_t m = first; m < d.maps.size(); m += static_cast<std::size_t>(threads)) {
      for (int e = 0; e < config.episodes_per_map; ++e)
        run_episode(d.maps[m], static_cast<int>(m), e, config, per_map[m]);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, static_cast<std::size_t>(t));
  work(0);
  for (auto& t : pool) t.join();
  for (auto& samples : per_map) {
    for (auto& s : samples) d.samples.push_back(std::move(s));
  }
  return d;
}

std::string dataset_key(const std::vector<Map>& maps, const DatasetConfig& c) {
  std::uint64_t h = 0xCBF29CE484222325ULL;  // FNV-1a 64
  auto feed = [&h](std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) {
      h ^= (v >> (8 * i)) & 0xFFU;
      h *= 0x100000001B3ULL;
    }
  };
  for (const Map& m : maps) {
    feed(static_cast<std::uint64_t>(m.width), 4);
    feed(static_cast<std::uint64_t>(m.height), 4);
    feed(static_cast<std::uint64_t>(m.start.x), 4);
    feed(static_cast<std::uint64_t>(m.start.y), 4);
    for (std::uint8_t v : m.obstacle) feed(v, 1);
    for (std::uint8_t v : m.building) feed(v, 1);
  }
  return fmt::format(
      "seed {} episodes_per_map {} snapshots_per_episode {} exposure {}-{} random_walk_fraction {} "
      "walk_persistence {} max_steps {} random_start {} nearest_frontier {} | {} maps, fingerprint {:016x}",
      c.seed, c.episodes_per_map, c.snapshots_per_episode, c.min_exposure, c.max_exposure, c.random_walk_fraction,
      c.walk_persistence, c.max_steps, c.random_start, c.nearest_frontier, maps.size(), h);
}

namespace {
constexpr std::string_view kSamplesMagic = "SURVEYOR-SAMPLES 1";
}  // namespace

void write_samples(const std::filesystem::path& path, const std::string& key, std::span<const Sample> samples) {
  maps::detail::ByteWriter w;
  std::size_t bytes = kSamplesMagic.size() + key.size() + 16;
  for (const Sample& s : samples) bytes += 13 + s.observed.size();
  w.buffer().reserve(bytes);
  w.bytes(std::span(reinterpret_cast<const std::uint8_t*>(kSamplesMagic.data()), kSamplesMagic.size()));
  w.str32(key);
  w.u64(samples.size());
  for (const Sample& s : samples) {
    w.u32(static_cast<std::uint32_t>(s.map));
    w.u32(std::bit_cast<std::uint32_t>(s.exposure));
    w.u8(static_cast<std::uint8_t>(s.explorer));
    w.u32(static_cast<std::uint32_t>(s.observed.size()));
    w.bytes(s.observed);
  }
  write_file_atomically(path, std::as_bytes(std::span(w.buffer())));
}

std::vector<Sample> read_samples(const std::filesystem::path& path, const std::string& key,
                                 const std::vector<Map>& maps) {
  const std::string data = read_file(path);
  const std::string source = path.string();
  maps::detail::ByteReader r(std::span(reinterpret_cast<const std::uint8_t*>(data.data()), data.size()), source);
  const auto magic = r.bytes(std::min(kSamplesMagic.size(), r.remaining()));
  if (!std::equal(magic.begin(), magic.end(), kSamplesMagic.begin(), kSamplesMagic.end()))
    throw std::runtime_error(fmt::format("{}: not a samples file (no '{}' header)", source, kSamplesMagic));
  const std::string file_key = r.str32();
  if (file_key != key) {
    throw std::runtime_error(
        fmt::format("{}: made for another dataset: file key '{}', wanted '{}' (delete it or use another path)", source,
                    file_key, key));
  }
  const std::uint64_t count = r.u64();
  std::vector<Sample> out;
  out.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(count, r.remaining() / 13)));
  for (std::uint64_t i = 0; i < count; ++i) {
    r.set_context(fmt::format("sample {}", i));
    Sample s;
    const std::uint32_t map = r.u32();
    s.exposure = std::bit_cast<float>(r.u32());
    const std::uint8_t explorer = r.u8();
    const std::uint32_t cells = r.u32();
    if (map >= maps.size() || cells != static_cast<std::uint32_t>(maps[map].cell_count()) || explorer > 1) {
      throw std::runtime_error(fmt::format("{}: sample {}: map {} with {} cells, explorer {} does not fit the {} maps",
                                           source, i, map, cells, explorer, maps.size()));
    }
    s.map = static_cast<int>(map);
    s.explorer = static_cast<Explorer>(explorer);
    const auto b = r.bytes(cells);
    s.observed.assign(b.begin(), b.end());
    out.push_back(std::move(s));
  }
  if (r.remaining() != 0)
    throw std::runtime_error(fmt::format("{}: {} bytes after the last sample", source, r.remaining()));
  return out;
}

std::vector<Sample> frontier_snapshots(const Map& map, int map_index, std::span<const double> levels,
                                       const sim::EnvConfig& config) {
  sim::EnvConfig c = config;
  c.target_exposure = 1.0;
  sim::MappingEnv env(c);
  env.reset(map);
  planning::FrontierPlanner planner(planning::FrontierConfig{});
  planner.reset();
  std::vector<Sample> out;
  std::size_t next = 0;
  while (next < levels.size()) {
    if (env.exposure() >= levels[next]) {
      out.push_back(snapshot(env, map_index, Explorer::kFrontier));
      ++next;
      continue;
    }
    if (env.done()) break;
    const auto action = planner.act(planning::PlannerInput{env.knowledge(), env.agent(), env.rays()});
    if (!action) break;
    env.step(*action);
  }
  return out;
}

std::pair<int, int> symmetric_size(int width, int height, int s) {
  return (s & 1) != 0 ? std::pair{height, width} : std::pair{width, height};
}

void apply_symmetry(std::span<const std::uint8_t> in, int width, int height, int s, std::span<std::uint8_t> out,
                    int channels) {
  if (s < 0 || s >= kSymmetries || channels < 1 ||
      in.size() !=
          static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(channels) ||
      out.size() != in.size()) {
    throw std::invalid_argument(fmt::format("apply_symmetry: symmetry {} of {}x{}x{} with {} bytes in, {} out", s,
                                            width, height, channels, in.size(), out.size()));
  }
  const auto c = static_cast<std::size_t>(channels);
  const int turns = s & 3;
  const bool flip = (s & 4) != 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      int tx = flip ? width - 1 - x : x;
      int ty = y;
      int w = width;
      int h = height;
      for (int r = 0; r < turns; ++r) {  // a quarter turn clockwise: (x, y) in w x h -> (h - 1 - y, x) in h x w
        const int nx = h - 1 - ty;
        ty = tx;
        tx = nx;
        std::swap(w, h);
      }
      std::copy_n(in.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y * width + x) * c), c,
                  out.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(ty * w + tx) * c));
    }
  }
}

}  // namespace surveyor::predict
