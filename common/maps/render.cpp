#include "common/maps/render.hpp"

#include <algorithm>
#include <initializer_list>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/util/atomic_file.hpp"

namespace surveyor::maps {

RgbImage render_map(const Map& map, int scale) {
  if (scale < 1 || scale > 64) throw std::invalid_argument(fmt::format("render_map: scale {} is outside 1..64", scale));
  RgbImage image{map.width * scale, map.height * scale, {}};
  image.rgb.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3);
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      const auto colour = !map.is_building(x, y) ? kOutsideColour : map.is_obstacle(x, y) ? kWallColour : kFreeColour;
      fill_cell(image, Cell{x, y}, scale, colour);
    }
  }
  fill_cell(image, map.start, scale, kStartColour);
  return image;
}

void fill_cell(RgbImage& image, Cell cell, int scale, std::array<std::uint8_t, 3> colour) {
  for (int py = cell.y * scale; py < (cell.y + 1) * scale; ++py) {
    for (int px = cell.x * scale; px < (cell.x + 1) * scale; ++px) {
      if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
      const auto i =
          (static_cast<std::size_t>(py) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(px)) * 3;
      image.rgb[i] = colour[0];
      image.rgb[i + 1] = colour[1];
      image.rgb[i + 2] = colour[2];
    }
  }
}

void write_png(const RgbImage& image, const std::filesystem::path& path) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3) {
    throw std::invalid_argument(
        fmt::format("write_png: {}x{} image with {} bytes", image.width, image.height, image.rgb.size()));
  }
  cv::Mat bgr(image.height, image.width, CV_8UC3);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const auto i =
          (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)) * 3;
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(image.rgb[i + 2], image.rgb[i + 1], image.rgb[i]);
    }
  }
  std::vector<std::uint8_t> encoded;
  bool ok = false;
  try {
    ok = cv::imencode(".png", bgr, encoded);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(fmt::format("{}: PNG encoding failed: {}", path.string(), e.what()));
  }
  if (!ok) throw std::runtime_error(fmt::format("{}: PNG encoding failed", path.string()));
  write_file_atomically(path, std::as_bytes(std::span(encoded.data(), encoded.size())));
}

RgbImage read_rgb_image(const std::filesystem::path& path) {
  const std::string data = read_file(path);  // names the file when it is missing
  return decode_rgb_image(std::span(reinterpret_cast<const std::uint8_t*>(data.data()), data.size()), path.string());
}

namespace {

// True when `b` starts like a PNG, JPEG, BMP or PNM (P1-P6) file. Only these reach OpenCV: it would otherwise
// hand the bytes to every codec it links (DICOM, GDAL rasters, HDR, ...), and GDCM's DICOM reader aborts on a
// malformed header (fuzz finding tests/data/fuzz/image_import/regressions/dicom_header_abort.bin). OpenCV picks
// the first decoder whose signature matches, and these four come before the others in its list.
bool has_supported_signature(std::span<const std::uint8_t> b) {
  const auto starts = [&](std::initializer_list<std::uint8_t> sig) {
    return b.size() >= sig.size() && std::equal(sig.begin(), sig.end(), b.begin());
  };
  return starts({0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a}) || starts({0xff, 0xd8, 0xff}) || starts({'B', 'M'}) ||
         (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6');
}

}  // namespace

RgbImage decode_rgb_image(std::span<const std::uint8_t> encoded, const std::string& source) {
  if (encoded.empty()) throw std::runtime_error(fmt::format("{}: not a readable image (empty)", source));
  if (!has_supported_signature(encoded)) {
    throw std::runtime_error(fmt::format("{}: not a PNG, JPEG, BMP or PNM image", source));
  }
  if (encoded.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw std::runtime_error(fmt::format("{}: image file is too large", source));
  }
  cv::Mat bgr;
  try {
    const cv::Mat raw(1, static_cast<int>(encoded.size()), CV_8UC1, const_cast<std::uint8_t*>(encoded.data()));
    bgr = cv::imdecode(raw, cv::IMREAD_COLOR);  // drops alpha, expands gray, reduces 16-bit to 8-bit
  } catch (const cv::Exception& e) {
    throw std::runtime_error(fmt::format("{}: cannot decode image: {}", source, e.what()));
  }
  if (bgr.empty()) throw std::runtime_error(fmt::format("{}: not a readable image", source));
  if (bgr.cols > kMaxMapSide * 64 || bgr.rows > kMaxMapSide * 64) {
    throw std::runtime_error(fmt::format("{}: image {}x{} is too large", source, bgr.cols, bgr.rows));
  }
  RgbImage image{bgr.cols, bgr.rows, {}};
  image.rgb.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      const auto i =
          (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)) * 3;
      image.rgb[i] = p[2];
      image.rgb[i + 1] = p[1];
      image.rgb[i + 2] = p[0];
    }
  }
  return image;
}

}  // namespace surveyor::maps
