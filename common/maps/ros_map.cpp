#include "common/maps/ros_map.hpp"

#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "common/maps/occupancy.hpp"
#include "common/maps/pgm.hpp"
#include "common/maps/render.hpp"
#include "common/util/atomic_file.hpp"

namespace surveyor::maps {
namespace {

constexpr std::uint8_t kRosFree = 254;
constexpr std::uint8_t kRosWall = 0;
constexpr std::uint8_t kRosUnknown = 205;

// yaml-cpp's conversion errors say neither the file nor the key: wrap them.
template <typename T>
T field(const YAML::Node& root, const char* key, const std::string& source) {
  const YAML::Node node = root[key];
  if (!node) throw std::runtime_error(fmt::format("{}: missing field '{}'", source, key));
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error(fmt::format("{}: field '{}' has the wrong type", source, key));
  }
}

// The image as gray levels: PGM strictly, anything else through OpenCV (channel average, as map_server).
GrayImage read_gray(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".pgm") return read_pgm(path);
  const RgbImage rgb = read_rgb_image(path);
  GrayImage gray{rgb.width, rgb.height, std::vector<std::uint8_t>(static_cast<std::size_t>(rgb.width * rgb.height))};
  for (std::size_t i = 0; i < gray.pixels.size(); ++i) {
    gray.pixels[i] = static_cast<std::uint8_t>((rgb.rgb[3 * i] + rgb.rgb[3 * i + 1] + rgb.rgb[3 * i + 2]) / 3);
  }
  return gray;
}

}  // namespace

RosMapYaml parse_ros_map_yaml(std::string_view text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(fmt::format("{}: invalid YAML: {}", source, e.what()));
  }
  if (!root.IsMap()) throw std::runtime_error(fmt::format("{}: not a ROS map YAML (expected a mapping)", source));
  RosMapYaml yaml;
  yaml.image = field<std::string>(root, "image", source);
  yaml.resolution = field<double>(root, "resolution", source);
  const auto origin = field<std::vector<double>>(root, "origin", source);
  yaml.negate = field<int>(root, "negate", source);
  yaml.occupied_thresh = field<double>(root, "occupied_thresh", source);
  yaml.free_thresh = field<double>(root, "free_thresh", source);
  if (!(yaml.resolution > 0.0)) {
    throw std::runtime_error(fmt::format("{}: resolution {} is not positive", source, yaml.resolution));
  }
  if (origin.size() != 3) {
    throw std::runtime_error(fmt::format("{}: origin needs 3 numbers, has {}", source, origin.size()));
  }
  if (yaml.negate != 0 && yaml.negate != 1) throw std::runtime_error(fmt::format("{}: negate must be 0 or 1", source));
  if (!(yaml.free_thresh >= 0.0 && yaml.free_thresh < yaml.occupied_thresh && yaml.occupied_thresh <= 1.0)) {
    throw std::runtime_error(fmt::format("{}: thresholds need 0 <= free_thresh < occupied_thresh <= 1", source));
  }
  if (root["mode"]) {
    const auto mode = field<std::string>(root, "mode", source);
    if (mode != "trinary" && mode != "scale") {
      throw std::runtime_error(fmt::format("{}: mode '{}' is not supported (trinary or scale)", source, mode));
    }
  }
  if (root["surveyor_start"]) {
    const auto start = field<std::vector<int>>(root, "surveyor_start", source);
    if (start.size() != 2) throw std::runtime_error(fmt::format("{}: surveyor_start needs [x, y]", source));
    yaml.start = Cell{start[0], start[1]};
  }
  if (root["surveyor_name"]) yaml.name = field<std::string>(root, "surveyor_name", source);
  return yaml;
}

Map ros_map_from_image(const RosMapYaml& yaml, const GrayImage& image, std::string name, const std::string& source) {
  Occupancy occ{image.width, image.height, std::vector<CellClass>(image.pixels.size()), yaml.start};
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const double v = image.pixels[i] / 255.0;
    const double p = yaml.negate != 0 ? v : 1.0 - v;
    occ.cells[i] = p > yaml.occupied_thresh ? CellClass::kWall
                   : p < yaml.free_thresh   ? CellClass::kFree
                                            : CellClass::kOutside;
  }
  return building_from_occupancy(occ, yaml.name.value_or(std::move(name)), source);
}

Map read_ros_map(const std::filesystem::path& yaml_path) {
  const std::string source = yaml_path.string();
  const RosMapYaml yaml = parse_ros_map_yaml(read_file(yaml_path), source);
  const GrayImage image = read_gray(yaml_path.parent_path() / yaml.image);
  return ros_map_from_image(yaml, image, yaml_path.stem().string(), source);
}

void write_ros_map(const Map& map, const std::filesystem::path& yaml_path, double resolution) {
  validate_map(map, map.name);
  GrayImage image{map.width, map.height, std::vector<std::uint8_t>(map.obstacle.size())};
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    image.pixels[i] = map.building[i] == 0 ? kRosUnknown : map.obstacle[i] != 0 ? kRosWall : kRosFree;
  }
  const std::string image_name = yaml_path.stem().string() + ".pgm";
  write_pgm(image, yaml_path.parent_path() / image_name);
  YAML::Emitter out;
  out.SetDoublePrecision(6);  // 0.196, not 0.19600000000000001
  out << YAML::BeginMap;
  out << YAML::Key << "image" << YAML::Value << image_name;
  out << YAML::Key << "resolution" << YAML::Value << resolution;
  out << YAML::Key << "origin" << YAML::Value << YAML::Flow << std::vector<double>{0.0, 0.0, 0.0};
  out << YAML::Key << "negate" << YAML::Value << 0;
  out << YAML::Key << "occupied_thresh" << YAML::Value << 0.65;
  out << YAML::Key << "free_thresh" << YAML::Value << 0.196;
  out << YAML::Key << "mode" << YAML::Value << "trinary";
  out << YAML::Key << "surveyor_start" << YAML::Value << YAML::Flow << std::vector<int>{map.start.x, map.start.y};
  out << YAML::Key << "surveyor_name" << YAML::Value << map.name;
  out << YAML::EndMap;
  write_file_atomically(yaml_path, std::string(out.c_str()) + "\n");
}

}  // namespace surveyor::maps
