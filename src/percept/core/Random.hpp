#pragma once
/// percept's random generators, identical on every platform and standard library, so that a
/// seeded run is bit-for-bit repeatable anywhere:
/// - Rng (xoshiro256**, seeded through splitmix64) with uniform and Gaussian draws: the
///   simulator's streams;
/// - SplitMix64 and XorShift64, one cheap step per draw: the RANSAC loops of the ground plane
///   and of the fall detector's floor (each keeps its own, so that their hypotheses, and the
///   shipped models trained through them, stay as they are).

#include <cmath>
#include <cstdint>

namespace percept {

/// splitmix64: mixes a 64-bit value; also used to derive independent seeds.
constexpr std::uint64_t Mix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

/// A seed for stream (a, b, c) of a run seeded with `seed` (e.g. camera, frame).
constexpr std::uint64_t SubSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0,
                                std::uint64_t c = 0) {
    return Mix(Mix(Mix(Mix(seed) ^ a) ^ (b * 0x632be59bd9b4e019ULL)) ^ (c * 0x85ebca6b));
}

/// splitmix64 as a generator: the state advances by the golden ratio, each draw is Mix of it.
class SplitMix64 {
public:
    explicit SplitMix64(std::uint64_t seed = 0) : s_(seed) {}
    std::uint64_t Next() {
        const std::uint64_t r = Mix(s_);
        s_ += 0x9e3779b97f4a7c15ULL;
        return r;
    }

private:
    std::uint64_t s_;
};

/// Marsaglia's xorshift64 (13, 7, 17). The state must not be 0.
class XorShift64 {
public:
    explicit XorShift64(std::uint64_t seed = 0x9e3779b97f4a7c15ULL) : s_(seed ? seed : 0x9e3779b97f4a7c15ULL) {}
    std::uint64_t Next() {
        s_ ^= s_ << 13, s_ ^= s_ >> 7, s_ ^= s_ << 17;
        return s_;
    }

private:
    std::uint64_t s_;
};

class Rng {
public:
    explicit Rng(std::uint64_t seed) {
        std::uint64_t x = seed;
        for (auto& s : s_) {
            x = Mix(x);
            s = x;
        }
    }
    std::uint64_t Next() {
        const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9;
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = Rotl(s_[3], 45);
        return result;
    }
    /// Uniform in [0, 1).
    double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
    double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
    /// True with probability p.
    bool Chance(double p) { return Uniform() < p; }
    /// Standard normal (Box-Muller, both values used).
    double Gaussian() {
        if (has_spare_) {
            has_spare_ = false;
            return spare_;
        }
        double u = Uniform();
        while (u <= 1e-300) u = Uniform();
        const double v = Uniform();
        const double r = std::sqrt(-2.0 * std::log(u));
        spare_ = r * std::sin(6.283185307179586 * v);
        has_spare_ = true;
        return r * std::cos(6.283185307179586 * v);
    }
    double Gaussian(double mean, double sigma) { return mean + sigma * Gaussian(); }
    /// An approximately standard normal draw from one 64-bit number (the sum of four uniforms,
    /// Irwin-Hall, scaled to unit variance): cheap image noise where exact tails do not matter.
    double QuickGaussian() {
        const std::uint64_t r = Next();
        const double sum = static_cast<double>((r & 0xffff) + ((r >> 16) & 0xffff) +
                                               ((r >> 32) & 0xffff) + (r >> 48));
        return (sum / 65536.0 - 2.0) * 1.7320508075688772;
    }

private:
    static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    std::uint64_t s_[4];
    double spare_ = 0.0;
    bool has_spare_ = false;
};

}  // namespace percept
