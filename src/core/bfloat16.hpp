#pragma once
// A 16-bit float with float's exponent range and an 8-bit significand (bfloat16), for large
// buffers of values that only need three significant digits. Rounds to nearest even, so that
// BFloat16(-x) is exactly -BFloat16(x). Plain integer operations: loops that convert vectorise.

#include <bit>
#include <cstdint>

namespace mixsph {

struct BFloat16 {
  std::uint16_t bits = 0;

  BFloat16() = default;
  explicit BFloat16(float f) {
    std::uint32_t u = std::bit_cast<std::uint32_t>(f);
    u += 0x7FFFu + ((u >> 16) & 1u);  // round the dropped half to nearest, ties to even
    bits = std::uint16_t(u >> 16);
  }
  explicit BFloat16(double d) : BFloat16(float(d)) {}
  explicit operator float() const { return std::bit_cast<float>(std::uint32_t(bits) << 16); }
  explicit operator double() const { return double(float(*this)); }
};

}  // namespace mixsph
