// ns per sample of the fractional operators at 1 kHz (FO-PD's derivative term).
#include <benchmark/benchmark.h>

#include <cmath>

#include "bolter/fractional/fractional_operator.hpp"

namespace bf = bolter::fractional;

namespace {

void run(benchmark::State& state, const bf::OperatorSpec& spec) {
  bf::FractionalOperator op(spec, 1e-3);
  double x = 0.0, acc = 0.0;
  for (auto _ : state) {
    x += 1e-3;
    acc += op.step(std::sin(x));
    benchmark::DoNotOptimize(acc);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_OustaloupSos(benchmark::State& state) {
  bf::OperatorSpec s;
  s.alpha = 0.308;
  s.order = static_cast<int>(state.range(0));
  run(state, s);
}
BENCHMARK(BM_OustaloupSos)->DenseRange(5, 9);

void BM_GrunwaldLetnikov(benchmark::State& state) {
  bf::OperatorSpec s;
  s.alpha = 0.308;
  s.method = bf::Method::kGrunwaldLetnikov;
  s.gl_memory = static_cast<std::size_t>(state.range(0));
  run(state, s);
}
BENCHMARK(BM_GrunwaldLetnikov)->Arg(500)->Arg(2000);

}  // namespace
