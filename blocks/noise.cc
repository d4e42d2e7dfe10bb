// The random sources of blocks.md: a new draw at every sample hit k*sample_time, held in
// between, the same sequence on every platform (engine/random_draws.h).
//
//   UniformNoise, GaussianNoise, BandLimitedWhiteNoise
//
// Each is a HeldDraws source: a std::mt19937_64 seeded with `seed` at the start of every run,
// `width` draws per hit, element 1 first. Only the rule that turns the generator into one
// element differs.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "blocks/kit.h"
#include "engine/block.h"
#include "engine/block_registry.h"
#include "engine/params.h"
#include "engine/random_draws.h"
#include "engine/value.h"

namespace wiresim {
namespace {

//   HeldDraws --> out   (width `width`)
//
// At each sample hit every element takes Draw(generator); CalcOutputs copies the held values.
class HeldDraws : public Block {
 public:
  using DrawRule = std::function<double(std::mt19937_64&)>;

  HeldDraws(const BlockParams& params, DrawRule draw) : draw_(std::move(draw)) {
    const double seed = params.Scalar("seed");
    // Whole numbers in [0, 2^64): every double there is exact, and converts without loss.
    if (!std::isfinite(seed) || seed < 0 || seed != std::floor(seed) || seed >= 0x1p64)
      throw ParamError("seed", "must be a non-negative whole number, got " + FormatDouble(seed));
    seed_ = static_cast<std::uint64_t>(seed);
    const int width = params.Integer("width");
    // At most 1e8, as for every port: 1e9 allocated 8 GB before the width check.
    if (width < 1 || width > 100000000)
      throw ParamError("width",
                       "must be a whole number from 1 to 1e8, got " + std::to_string(width));
    width_ = width;
    DeclareOutput("out", width);
    DeclareSampleTime(SampleTime::Discrete(params.Scalar("sample_time"), 0, "sample_time"));
  }

  std::unique_ptr<BlockRunData> NewRunData() const override { return std::make_unique<Run>(); }

  void Start(Context& ctx) const override {
    Run& r = ctx.data<Run>();
    r.generator.seed(seed_);
    r.last_hit_sec = std::nan("");
    r.held.assign(static_cast<size_t>(width_), 0.0);
  }

  void OnSampleHit(Context& ctx) const override {
    Run& r = ctx.data<Run>();
    if (ctx.time() == r.last_hit_sec) return;  // one draw per hit, however often asked
    r.last_hit_sec = ctx.time();
    for (double& x : r.held) x = draw_(r.generator);
  }

  void CalcOutputs(Context& ctx) const override {
    const std::vector<double>& held = ctx.data<Run>().held;
    std::copy(held.begin(), held.end(), ctx.output(0).begin());
  }

 private:
  struct Run : BlockRunData {
    std::mt19937_64 generator;
    std::vector<double> held;  // the draws of the last hit
    double last_hit_sec = 0;
  };

  DrawRule draw_;  // a pure function of the generator (the run's)
  std::uint64_t seed_ = 0;
  int width_ = 1;
};

// The parameters every random source takes, after its own.
std::vector<ParamSpec> WithDrawParams(std::vector<ParamSpec> own) {
  own.push_back({.name = "seed",
                 .default_value = "0",
                 .description = "seed of the generator, a non-negative whole number"});
  own.push_back({.name = "sample_time",
                 .default_value = "0.1",
                 .unit = "s",
                 .description = "time between draws"});
  own.push_back({.name = "width",
                 .kind = ParamKind::kInteger,
                 .default_value = "1",
                 .description = "independent draws per hit"});
  return own;
}

BlockTypeInfo RandomSourceInfo(std::string name, std::string description,
                               std::vector<ParamSpec> own_params, std::string output,
                               kit::BlockFactory make) {
  return kit::Describe({.name = std::move(name),
                        .family = "Sources",
                        .description = std::move(description),
                        .params = WithDrawParams(std::move(own_params)),
                        .outputs = {{.name = "out", .width = "width", .description = output}}},
                       std::move(make));
}

BlockTypeInfo UniformNoiseInfo() {
  return RandomSourceInfo(
      "UniformNoise",
      "A new draw from [minimum, maximum) at every sample hit k*sample_time, held in between. "
      "The sequence is the same on every platform: std::mt19937_64 seeded with `seed`, each "
      "draw minimum + (maximum - minimum) * (b >> 11) * 2^-53 from one 64-bit output b, `width` "
      "draws per hit, element 1 first.",
      {{.name = "minimum",
        .default_value = "-1",
        .description = "lower end of the range (included)"},
       {.name = "maximum",
        .default_value = "1",
        .description = "upper end of the range (excluded)"}},
      "the held draws", [](const BlockParams& p) -> std::unique_ptr<Block> {
        const double lo = kit::Finite(p, "minimum"), hi = kit::Finite(p, "maximum");
        if (lo > hi)
          throw ParamError("maximum", "must be at least minimum (" + FormatDouble(lo) + "), got " +
                                          FormatDouble(hi));
        if (!std::isfinite(hi - lo))
          throw ParamError("maximum", "the range maximum - minimum overflows a double");
        return std::make_unique<HeldDraws>(
            p, [lo, hi](std::mt19937_64& g) { return lo + (hi - lo) * UniformDraw(g); });
      });
}

BlockTypeInfo GaussianNoiseInfo() {
  return RandomSourceInfo(
      "GaussianNoise",
      "mean + sqrt(variance) * z, with z a new standard normal draw at every sample hit "
      "k*sample_time, held in between (Simulink's Random Number block). Bit-exact everywhere: "
      "std::mt19937_64 seeded with `seed`; each normal takes two uniforms u1 then u2, each "
      "(b >> 11) * 2^-53 from one 64-bit output b, and gives sqrt(-2 ln(1 - u1)) cos(2 pi u2); "
      "`width` normals per hit, element 1 first.",
      {{.name = "mean", .default_value = "0", .description = "mean of the draws"},
       {.name = "variance", .default_value = "1", .description = "variance of the draws, >= 0"}},
      "the held draws", [](const BlockParams& p) -> std::unique_ptr<Block> {
        const double mean = kit::Finite(p, "mean");
        const double sigma = std::sqrt(kit::NonNegative(p, "variance"));
        return std::make_unique<HeldDraws>(
            p, [mean, sigma](std::mt19937_64& g) { return mean + sigma * NormalDraw(g); });
      });
}

BlockTypeInfo BandLimitedWhiteNoiseInfo() {
  return RandomSourceInfo(
      "BandLimitedWhiteNoise",
      "sqrt(noise_power / sample_time) * z, with z a new standard normal draw (the rule of "
      "GaussianNoise) at every sample hit k*sample_time, held in between: Simulink's "
      "Band-Limited White Noise, whose held samples have the power spectral density "
      "noise_power at frequencies well below 1/sample_time.",
      {{.name = "noise_power",
        .default_value = "0.1",
        .description = "height of the power spectral density, >= 0"}},
      "the held draws", [](const BlockParams& p) -> std::unique_ptr<Block> {
        const double power = kit::NonNegative(p, "noise_power");
        const SampleTime st = SampleTime::Discrete(p.Scalar("sample_time"), 0, "sample_time");
        const double scale = std::sqrt(power / st.period_sec);
        return std::make_unique<HeldDraws>(
            p, [scale](std::mt19937_64& g) { return scale * NormalDraw(g); });
      });
}

}  // namespace

WIRESIM_REGISTER_BLOCK(UniformNoiseInfo);
WIRESIM_REGISTER_BLOCK(GaussianNoiseInfo);
WIRESIM_REGISTER_BLOCK(BandLimitedWhiteNoiseInfo);

}  // namespace wiresim
