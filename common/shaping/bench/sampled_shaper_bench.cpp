// ns per SampledShaper::update() at 1 kHz for shapers of 2 to 5 impulses (4 to 10 taps).
#include <benchmark/benchmark.h>

#include "bolter/shaping/sampled_shaper.hpp"

namespace {

using bolter::shaping::ShaperType;

void BM_SampledShaperUpdate(benchmark::State& state) {
  const auto type = static_cast<ShaperType>(state.range(0));
  bolter::shaping::SampledShaper s(bolter::shaping::design_shaper(type, 345.8105, 0.0176), 1e-3);
  double r = 0.0;
  for (auto _ : state) {
    r += 1e-6;
    benchmark::DoNotOptimize(s.update(r));
  }
  state.SetLabel(std::string(bolter::shaping::to_string(type)) +
                 " taps=" + std::to_string(s.taps().size()));
}
BENCHMARK(BM_SampledShaperUpdate)
    ->Arg(static_cast<int>(ShaperType::kZv))
    ->Arg(static_cast<int>(ShaperType::kZvd))
    ->Arg(static_cast<int>(ShaperType::kEi))
    ->Arg(static_cast<int>(ShaperType::kEi3Hump));

}  // namespace
