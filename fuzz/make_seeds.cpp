// Writes the seed corpora of the fuzz targets into <out>/<target>/seeds/ (tests/data/fuzz/ in the tree):
// small good files made the way the unit tests make theirs. Run: surveyor_fuzz_make_seeds tests/data/fuzz
// from the source root. The seeds are committed, so the replay tests and the fuzzers start from them.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>

#include <unistd.h>
#include <zlib.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/maps/generate.hpp"
#include "common/maps/map_set.hpp"
#include "common/maps/render.hpp"
#include "common/maps/ros_map.hpp"
#include "common/nn/io/safetensors.hpp"
#include "common/util/atomic_file.hpp"
#include "common/wire/topics.hpp"
#include "tests/common/wire/sample_messages.hpp"

namespace {

namespace fs = std::filesystem;
using namespace surveyor;

void write(const fs::path& path, std::string_view bytes) {
  fs::create_directories(path.parent_path());
  write_file_atomically(path, bytes);
  std::printf("%s (%zu bytes)\n", path.c_str(), bytes.size());
}

void write(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  write(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

// A small hand-drawn building with an inner wall, so the seeds stay a few hundred bytes.
Map small_map() {
  const int w = 12, h = 9;
  Map map{"small", w, h, std::vector<std::uint8_t>(w * h, 1), std::vector<std::uint8_t>(w * h, 0), Cell{2, 2}};
  for (int y = 1; y < h - 1; ++y) {
    for (int x = 1; x < w - 1; ++x) {
      const auto i = static_cast<std::size_t>(map.index(x, y));
      map.building[i] = 1;
      const bool ring = x == 1 || y == 1 || x == w - 2 || y == h - 2;
      const bool inner = x == 6 && y != 4;
      map.obstacle[i] = ring || inner ? 1 : 0;
    }
  }
  return map;
}

// The uncompressed payload of a map-set file (what map_set_fuzz wraps in a header when the input does not
// start with 'S').
std::vector<std::uint8_t> payload_of(const std::vector<std::uint8_t>& file) {
  std::uint64_t size = 0;
  for (int i = 0; i < 8; ++i) size |= static_cast<std::uint64_t>(file[16 + static_cast<std::size_t>(i)]) << (8 * i);
  std::vector<std::uint8_t> payload(size);
  uLongf len = static_cast<uLongf>(size);
  if (uncompress(payload.data(), &len, file.data() + 32, static_cast<uLong>(file.size() - 32)) != Z_OK) {
    throw std::runtime_error("cannot decompress a map set just written");
  }
  return payload;
}

void map_set_seeds(const fs::path& dir) {
  maps::MapSet imported;
  imported.source = "small.pgm (ros)";
  imported.maps = {small_map()};
  const std::pair<const char*, maps::MapSet> sets[] = {
      {"d1_two_maps", maps::generate_map_set(maps::MapKind::kD1, 2, 7)},
      {"d2_one_map", maps::generate_map_set(maps::MapKind::kD2, 1, 3)},
      {"imported_small", imported},
  };
  for (const auto& [name, set] : sets) {
    const std::vector<std::uint8_t> file = maps::encode_map_set(set, "seed");
    write(dir / (std::string(name) + ".svymaps"), file);
    write(dir / (std::string(name) + ".payload"), payload_of(file));
  }
}

// yaml, NUL, pgm: what ros_map_fuzz reads.
void ros_map_seeds(const fs::path& dir, const fs::path& tmp) {
  for (const auto& [name, map] : {std::pair<std::string, Map>{"small", small_map()},
                                  std::pair<std::string, Map>{"d2", maps::generate_map(maps::MapKind::kD2, 3, 0)}}) {
    maps::write_ros_map(map, tmp / (name + ".yaml"));
    std::string bytes = read_file(tmp / (name + ".yaml"));
    bytes.push_back('\0');
    bytes += read_file(tmp / (name + ".pgm"));
    write(dir / (name + "_p5.rosmap"), bytes);
  }
  std::string ascii =
      "image: a.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 1\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196\nmode: scale\n";
  ascii.push_back('\0');
  ascii += "P2\n# a comment\n4 3\n255\n255 255 255 255\n255 0 0 255\n255 255 255 255\n";
  write(dir / "ascii_p2_negate.rosmap", ascii);
}

void image_seeds(const fs::path& dir, const fs::path& tmp) {
  const auto png = [&](const maps::RgbImage& image, const std::string& name) {
    maps::write_png(image, tmp / name);
    write(dir / name, read_file(tmp / name));
  };
  png(maps::render_map(small_map(), 1), "small_render.png");
  png(maps::render_map(maps::generate_map(maps::MapKind::kD1, 7, 0), 1), "d1_render.png");
  // DungeonMaps style: 127-gray walls, a 195-gray room of 8-px blocks, a yellow (gray 208) start block.
  maps::RgbImage dungeon{64, 48, std::vector<std::uint8_t>(64 * 48 * 3, 127)};
  const auto block = [&](int cx, int cy, std::array<std::uint8_t, 3> c) {
    for (int y = cy * 8; y < cy * 8 + 8; ++y) {
      for (int x = cx * 8; x < cx * 8 + 8; ++x) {
        const auto i = static_cast<std::size_t>(y * 64 + x) * 3;
        dungeon.rgb[i] = c[0];
        dungeon.rgb[i + 1] = c[1];
        dungeon.rgb[i + 2] = c[2];
      }
    }
  };
  for (int cy = 1; cy <= 3; ++cy) {
    for (int cx = 1; cx <= 4; ++cx) block(cx, cy, {195, 195, 194});
  }
  block(2, 2, {255, 216, 0});
  png(dungeon, "dungeon_synthetic.png");
}

void houseexpo_seeds(const fs::path& dir, const fs::path& source_root) {
  for (const char* name : {"houseexpo_l_shape.json", "houseexpo_square.json"}) {
    write(dir / name, read_file(source_root / "tests/data/maps" / name));
  }
}

void config_seeds(const fs::path& dir) {
  write(dir / "yaml_all_types.yaml",
        "i: 64\ni64: -9000000000\nu64: 18000000000000000000\nf: 3e-4\nd: 0.99\n"
        "b: false\ns: run-7\n");
  write(dir / "json_all_types.json", R"({"i": 8, "i64": -1, "u64": 1, "f": 0.5, "d": 1e-8, "b": true, "s": "x"})");
  write(dir / "overrides.txt", "i=12\nb=yes\ns=name with spaces\n");
}

// One byte topic, one byte flags (0 = little-endian), then the CDR payload Cyclone writes.
template <class Topic>
void cdr_seed(const fs::path& path, std::uint8_t topic, const typename Topic::Message& message) {
  struct Context {
    std::vector<std::uint8_t> bytes;
  } context;
  const auto visit = [](const void* sample, void* ctx) -> dds_return_t {
    const dds_topic_descriptor_t& desc = Topic::descriptor();
    dds_ostream_t os;
    dds_ostream_init(&os, 0, dds_stream_minimum_xcdr_version(desc.m_ops));
    if (dds_stream_write(&os, static_cast<const char*>(sample), desc.m_ops) == nullptr) return DDS_RETCODE_ERROR;
    auto& out = static_cast<Context*>(ctx)->bytes;
    out.assign(os.m_buffer, os.m_buffer + os.m_index);
    dds_ostream_fini(&os);
    return DDS_RETCODE_OK;
  };
  if (Topic::encode(message, visit, &context) != DDS_RETCODE_OK) throw std::runtime_error("CDR encoding failed");
  context.bytes.insert(context.bytes.begin(), {topic, 0});
  write(path, context.bytes);
}

void wire_seeds(const fs::path& dir) {
  using namespace surveyor::wire;
  cdr_seed<TrajectoryTopic>(dir / "chunk.cdr", 0, testing::sample_chunk("actor-1", 3));
  TrajectoryChunk raw = testing::sample_chunk("actor-2", 4, 2, 1, 3);
  raw.obs_encoding = ObservationEncoding::kRawU8;
  raw.observations.assign(raw.observation_cells(), 15);
  cdr_seed<TrajectoryTopic>(dir / "chunk_raw.cdr", 0, raw);
  cdr_seed<WeightsTopic>(dir / "weights.cdr", 1, testing::sample_weights());
  cdr_seed<PredictRequestTopic>(dir / "predict_request.cdr", 2, testing::sample_predict_request("client", 9));
  cdr_seed<PredictReplyTopic>(dir / "predict_reply.cdr", 3, testing::sample_predict_reply("client", 9));
  cdr_seed<LearnerStatusTopic>(dir / "learner_status.cdr", 4, testing::sample_learner_status("run"));
  cdr_seed<ActorStatusTopic>(dir / "actor_status.cdr", 5, testing::sample_actor_status("actor-1"));
}

// A checkpoint-like file (F32 weights and biases, metadata), and one with other dtypes and a scalar.
void safetensors_seeds(const fs::path& dir) {
  nn::SafetensorsWriter w;
  const std::vector<float> weight{0.5F, -1.0F, 2.0F, 0.0F, 1e-3F, 7.0F};
  const std::vector<float> bias{0.1F, -0.2F};
  w.add_f32("conv1.weight", {2, 1, 1, 3}, weight);
  w.add_f32("conv1.bias", {2}, bias);
  w.set_metadata("format", "pt");
  w.set_metadata("surveyor.update", "12");
  write(dir / "checkpoint.safetensors", w.serialize());
  nn::SafetensorsWriter m;
  const std::vector<std::byte> u8{std::byte{1}, std::byte{2}, std::byte{3}};
  const std::vector<std::byte> i64(8, std::byte{0xff});
  m.add("mask", nn::DType::kU8, {3}, u8);
  m.add("step", nn::DType::kI64, {}, i64);
  write(dir / "mixed_dtypes.safetensors", m.serialize());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR   (run from the source root; OUT_DIR is usually tests/data/fuzz)\n",
                 argv[0]);
    return 2;
  }
  try {
    const fs::path out = argv[1];
    const fs::path tmp = fs::temp_directory_path() / ("surveyor_seeds_" + std::to_string(::getpid()));
    fs::create_directories(tmp);
    map_set_seeds(out / "map_set/seeds");
    ros_map_seeds(out / "ros_map/seeds", tmp);
    image_seeds(out / "image_import/seeds", tmp);
    houseexpo_seeds(out / "houseexpo/seeds", fs::current_path());
    config_seeds(out / "config/seeds");
    wire_seeds(out / "wire/seeds");
    safetensors_seeds(out / "safetensors/seeds");
    fs::remove_all(tmp);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
