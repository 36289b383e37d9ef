#pragma once
// Shared helpers of the libFuzzer harnesses (docs/HARDENING.md).
//
// ByteReader reads little-endian fields from the front of the fuzzer's input, one after the
// other, and yields zeros once the input is used up, so every byte string is a valid input
// and the layout of a seed file is plain (fuzz/make_seeds.py writes the committed ones).
// require() reports a broken invariant with the harness's context and aborts, which
// libFuzzer records as a crash with its reproducer.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>

namespace aags::fuzz {

class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::size_t remaining() const noexcept { return size_ - position_; }

  std::uint64_t bytes(int count) noexcept {  // up to 8 bytes, little-endian
    std::uint64_t value = 0;
    for (int i = 0; i < count; ++i) {
      const std::uint64_t byte = position_ < size_ ? data_[position_++] : 0;
      value |= byte << (8 * i);
    }
    return value;
  }
  std::uint8_t u8() noexcept { return static_cast<std::uint8_t>(bytes(1)); }
  std::uint16_t u16() noexcept { return static_cast<std::uint16_t>(bytes(2)); }
  std::uint32_t u32() noexcept { return static_cast<std::uint32_t>(bytes(4)); }
  std::uint64_t u64() noexcept { return bytes(8); }

  // The 8 bytes as an IEEE double, any bit pattern (NaN, ±inf, subnormals included).
  double raw_double() noexcept {
    const std::uint64_t bits = u64();
    double value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }
  // A double in (0, 1]: (u mod 2^53 + 1) / 2^53, so 2^-53 and exactly 1 are both reachable.
  double unit_open_closed() noexcept {
    constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
    return static_cast<double>((u64() & ((std::uint64_t{1} << 53) - 1)) + 1) * kScale;
  }
  // A double in [0, 1]: u16 / 65535 (0 and 1 exactly reachable).
  double unit_closed() noexcept { return static_cast<double>(u16()) / 65535.0; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t position_ = 0;
};

[[noreturn]] inline void fail(const char* harness, const char* invariant, double a, double b) {
  std::fprintf(stderr, "%s: invariant violated: %s (%.17g vs %.17g)\n", harness, invariant, a, b);
  std::abort();
}

inline void require(bool ok, const char* harness, const char* invariant, double a = 0.0, double b = 0.0) {
  if (!ok) fail(harness, invariant, a, b);
}

inline bool all_finite(std::span<const double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace aags::fuzz
