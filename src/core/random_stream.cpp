#include "fingerforge/core/random_stream.hpp"

#include <cmath>

namespace fingerforge {

std::uint64_t pose_key(std::uint64_t seed, std::uint64_t part_key, double theta, double y_o) {
  const auto qt = static_cast<std::uint64_t>(quantize6(theta));
  const auto qy = static_cast<std::uint64_t>(quantize6(y_o));
  return mix64(mix64(mix64(mix64(seed ^ kGoldenGamma) ^ part_key) ^ qt) ^ qy);
}

PoseDraw pose_draw(std::uint64_t key, std::uint64_t j, double sigma_theta, double sigma_y) {
  const std::uint64_t a = mix64(key + (2 * j + 1) * kGoldenGamma);
  const std::uint64_t b = mix64(key + (2 * j + 2) * kGoldenGamma);
  const double two_pow_m53 = 0x1.0p-53;
  const double u1 = (static_cast<double>(a >> 11) + 0.5) * two_pow_m53;
  const double u2 = (static_cast<double>(b >> 11) + 0.5) * two_pow_m53;
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double phi = 2.0 * M_PI * u2;
  return {sigma_theta * r * std::cos(phi), sigma_y * r * std::sin(phi)};
}

}  // namespace fingerforge
