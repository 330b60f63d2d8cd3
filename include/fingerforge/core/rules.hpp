#pragma once
// SPEC's small rules, each one named function, so that every module that applies a rule
// applies the same one (issue 14):
// - round9: "rounded to 9 decimals", the key every ranking and tie compares (SPEC §7, §8);
// - quantize6: llround(x·1e6), the micrometre / micro-radian key of a pose (SPEC §6, the
//   store's keys, the report's pose cells);
// - Fnv1a64 / fnv1a64: 64-bit FNV-1a (the part key of SPEC §6; cache keys; 3MF UUIDs);
// - q_net: paper eq. 20 with the job's weights (SPEC §6), in the order of operations
//   the stored results were computed with.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fingerforge/core/settings.hpp"

namespace fingerforge {

// x rounded to 9 decimals, as the integer llround(x·1e9): compare these, never the doubles.
[[nodiscard]] inline std::int64_t round9(double x) { return std::llround(x * 1e9); }

// x quantised to 1e-6, as the integer llround(x·1e6) (two's complement where it is hashed).
[[nodiscard]] inline std::int64_t quantize6(double x) { return std::llround(x * 1e6); }

// 64-bit FNV-1a over bytes added in order.
struct Fnv1a64 {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= b[i];
      h *= 0x100000001b3ull;
    }
  }
  constexpr void add(std::string_view bytes) {
    for (char c : bytes) {
      h ^= static_cast<unsigned char>(c);
      h *= 0x100000001b3ull;
    }
  }
};

// 64-bit FNV-1a of the bytes (the part's name in UTF-8: SPEC §6's part_key).
[[nodiscard]] constexpr std::uint64_t fnv1a64(std::string_view bytes) {
  Fnv1a64 f;
  f.add(bytes);
  return f.h;
}

// Q_net = w_fc·Q_fc + w_com·Q_com + w_r·Q_r + w_v·Q_v (paper eq. 20, SPEC §6), + w_hold·Q_hold
// under physical (SPEC §11.3). The weights are the job's, checked when the job is read
// (QualityWeights::validate); never rescaled. With w_hold = 0 (always under paper) the hold
// term is not added, so Q_net is the paper's sum to the last bit.
[[nodiscard]] inline double q_net(const QualityWeights& w, double q_fc, double q_com, double q_r, double q_v,
                                  double q_hold = 0.0) {
  const double paper = w.fc * q_fc + w.com * q_com + w.r * q_r + w.v * q_v;
  const double h = w.hold.value_or(0.0);  // resolved weights (QualityWeights::effective) always set it
  return h == 0 ? paper : paper + h * q_hold;
}

}  // namespace fingerforge
