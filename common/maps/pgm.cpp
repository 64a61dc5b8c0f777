#include "common/maps/pgm.hpp"

#include <cctype>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "common/grid/map.hpp"
#include "common/util/atomic_file.hpp"

namespace surveyor::maps {
namespace {

class PgmScanner {
 public:
  PgmScanner(std::string_view data, std::string_view source) : data_(data), source_(source) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(fmt::format("{}: bad PGM: {}", source_, what));
  }

  // Skips whitespace and '#' comments (allowed between header tokens).
  void skip_space() {
    while (pos_ < data_.size()) {
      if (data_[pos_] == '#') {
        while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(data_[pos_])) != 0) {
        ++pos_;
      } else {
        break;
      }
    }
  }

  // A decimal number in [lo, hi]; `what` names it in errors.
  int number(const char* what, int lo, int hi) {
    skip_space();
    long long v = 0;
    const std::size_t begin = pos_;
    while (pos_ < data_.size() && std::isdigit(static_cast<unsigned char>(data_[pos_])) != 0 && pos_ - begin < 12) {
      v = v * 10 + (data_[pos_] - '0');
      ++pos_;
    }
    if (pos_ == begin)
      fail(pos_ >= data_.size() ? fmt::format("file ends before the {}", what)
                                : fmt::format("{} is not a number", what));
    if (v < lo || v > hi) fail(fmt::format("{} {} is outside {}..{}", what, v, lo, hi));
    return static_cast<int>(v);
  }

  std::size_t pos_ = 0;
  std::string_view data_;

 private:
  std::string_view source_;
};

}  // namespace

GrayImage parse_pgm(std::string_view data, std::string_view source) {
  PgmScanner in(data, source);
  if (data.size() < 2 || data[0] != 'P' || (data[1] != '5' && data[1] != '2')) {
    in.fail("magic is not P5 (binary) or P2 (ASCII)");
  }
  const bool binary = data[1] == '5';
  in.pos_ = 2;
  if (in.pos_ < data.size() && std::isspace(static_cast<unsigned char>(data[in.pos_])) == 0 && data[in.pos_] != '#') {
    in.fail("magic must be followed by whitespace");
  }
  GrayImage image;
  image.width = in.number("width", 1, kMaxMapSide);
  image.height = in.number("height", 1, kMaxMapSide);
  const int maxval = in.number("maxval", 1, 65535);
  if (maxval != 255) in.fail(fmt::format("maxval {} is not supported (expected 255)", maxval));
  const auto n = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  image.pixels.resize(n);
  if (binary) {
    // Exactly one whitespace byte separates the header from the pixels.
    if (in.pos_ >= data.size() || std::isspace(static_cast<unsigned char>(data[in.pos_])) == 0) {
      in.fail("no whitespace after maxval");
    }
    ++in.pos_;
    const std::size_t available = data.size() - in.pos_;
    if (available < n) {
      in.fail(fmt::format("pixel data is {} bytes, expected {} for {}x{}", available, n, image.width, image.height));
    }
    for (std::size_t i = 0; i < n; ++i) image.pixels[i] = static_cast<std::uint8_t>(data[in.pos_ + i]);
    in.pos_ += n;
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      in.skip_space();
      if (in.pos_ >= data.size()) in.fail(fmt::format("pixel data ends after {} of {} pixels", i, n));
      image.pixels[i] = static_cast<std::uint8_t>(in.number("pixel value", 0, maxval));
    }
  }
  in.skip_space();  // a trailing newline is common; anything else means the header lied about the size
  if (in.pos_ != data.size()) {
    in.fail(
        fmt::format("{} unexpected bytes after the {}x{} pixels", data.size() - in.pos_, image.width, image.height));
  }
  return image;
}

GrayImage read_pgm(const std::filesystem::path& path) { return parse_pgm(read_file(path), path.string()); }

void write_pgm(const GrayImage& image, const std::filesystem::path& path) {
  std::string out = fmt::format("P5\n{} {}\n255\n", image.width, image.height);
  out.append(image.pixels.begin(), image.pixels.end());
  write_file_atomically(path, out);
}

}  // namespace surveyor::maps
