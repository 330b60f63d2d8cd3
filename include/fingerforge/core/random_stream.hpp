#pragma once
// The random draws of Q_r, specified bit for bit (SPEC §6): SplitMix64 keyed on the seed,
// the part's name and the pose, so that a pose's perturbations are the same for every
// design, run, thread count and implementation. Lives in core so that the design search
// and the simulator draw the same numbers.
#include <cstdint>
#include <string_view>

#include "fingerforge/core/rules.hpp"  // fnv1a64, quantize6

namespace fingerforge {

inline constexpr std::uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ull;

// The SplitMix64 finaliser.
[[nodiscard]] constexpr std::uint64_t mix64(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBull;
  x ^= x >> 31;
  return x;
}

struct PoseDraw {
  double d_theta = 0.0;  // rad
  double d_y = 0.0;      // mm
};

// key = mix(mix(mix(mix(seed ^ γ) ^ part_key) ^ qθ) ^ qy), qθ = llround(θ·1e6),
// qy = llround(y_o·1e6) as two's complement.
[[nodiscard]] std::uint64_t pose_key(std::uint64_t seed, std::uint64_t part_key, double theta, double y_o);

// Draw j of a pose: Box–Muller on two uniform doubles in (0, 1), scaled by σ_θ and σ_y.
[[nodiscard]] PoseDraw pose_draw(std::uint64_t key, std::uint64_t j, double sigma_theta, double sigma_y);

}  // namespace fingerforge
