#include "common/wire/messages.hpp"

#include <cmath>

namespace surveyor::wire {

std::uint8_t quantize_probability(float p) {
  if (!(p > 0.0F)) return 0;  // also maps NaN to 0
  if (p >= 1.0F) return 255;
  return static_cast<std::uint8_t>(std::lround(p * 255.0F));
}

float dequantize_probability(std::uint8_t q) { return static_cast<float>(q) / 255.0F; }

}  // namespace surveyor::wire
