/**
 * @file FoamRandom.h
 * @brief A reproducible random stream: the same seed gives the same numbers on every platform.
 *
 * std::mt19937_64 is specified exactly by the standard; the standard distributions are not, so the
 * conversions to doubles are written here.
 */
#ifndef FoamRandom_h
#define FoamRandom_h

#include <cmath>
#include <cstdint>
#include <random>

namespace foam
{
class Random
{
public:
  explicit Random(std::uint64_t seed)
    : Engine(seed)
  {
  }
  /** Uniform in [0, 1), 53 random bits. */
  double Uniform() { return static_cast<double>(this->Engine() >> 11) * 0x1.0p-53; }
  /** Uniform in (0, 1]. */
  double UniformOpen() { return (static_cast<double>(this->Engine() >> 11) + 1.0) * 0x1.0p-53; }
  /** Standard normal (Box-Muller). */
  double Normal()
  {
    const double u = this->UniformOpen();
    const double v = this->Uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }

private:
  std::mt19937_64 Engine;
};
} // namespace foam

#endif
