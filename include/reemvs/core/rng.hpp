#pragma once
// The only random source of reemvs: a seeded xoshiro256** generator with its
// own Gaussian, so that a scenario and a seed give the same numbers on every
// platform and standard library (std::normal_distribution does not).
#include <cstdint>

namespace reemvs {

class Rng {
 public:
  // A generator for `seed`; `stream` separates independent consumers
  // (encoders, perception noise, drop-outs) that share one scenario seed.
  explicit Rng(std::uint64_t seed, std::uint64_t stream = 0);

  std::uint64_t next();
  // Uniform in [0, 1).
  double uniform();
  // Standard normal (Marsaglia polar method).
  double normal();

 private:
  std::uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// Stream ids: one per consumer, fixed so that adding one keeps the others.
enum RngStream : std::uint64_t {
  kStreamEncoders = 1,
  kStreamPerceptionNoise = 2,
  kStreamPerceptionDropout = 3,
  kStreamImageNoise = 4,
};

}  // namespace reemvs
