// ns per controller update at 1 kHz: FO-PD with Oustaloup orders 5-9 (classic and refined), GL
// memory 500 and 2000, integer PD / PID for reference. A closed loop around a trivial integrator
// keeps the inputs realistic and the work observable; the reference keeps moving (a precomputed
// sine), because a loop that has converged drives its states into subnormal numbers, whose
// arithmetic is many times slower and would not represent a working joint.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <numbers>

#include "bolter/controller/discrete_controller.hpp"

namespace bc = bolter::controller;

namespace {

bc::ControllerParams fopd() {
  bc::ControllerParams p;
  p.gains.type = bc::ControllerType::kFoPd;
  p.gains.kp = 32.0;
  p.gains.kd = 0.189;
  p.gains.mu = 0.308;
  p.output_min = -1.0;
  p.output_max = 1.0;
  return p;
}

void run(benchmark::State& state, const bc::ControllerParams& p, bool converged = false) {
  bc::DiscreteController c;
  if (!c.configure(p)) {
    state.SkipWithError("configure failed");
    return;
  }
  c.reset();
  std::array<double, 4096> ref{};
  for (std::size_t i = 0; i < ref.size(); ++i) {
    ref[i] = 0.01 * std::sin(2.0 * std::numbers::pi * static_cast<double>(i) / 4096.0);
  }
  double y = 0.0;
  std::size_t k = 0;
  for (auto _ : state) {
    const double u = c.update(converged ? 0.01 : ref[k++ & 4095], y);
    y += 1e-3 * 0.05 * u;  // plant: integrator
    benchmark::DoNotOptimize(y);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_FoPdOustaloup(benchmark::State& state) {
  bc::ControllerParams p = fopd();
  p.approximation.method = bolter::fractional::Method::kOustaloup;
  p.approximation.order = static_cast<int>(state.range(0));
  run(state, p);
}
BENCHMARK(BM_FoPdOustaloup)->DenseRange(5, 9);

void BM_FoPdRefinedOustaloup(benchmark::State& state) {
  bc::ControllerParams p = fopd();
  p.approximation.method = bolter::fractional::Method::kRefinedOustaloup;
  p.approximation.order = static_cast<int>(state.range(0));
  run(state, p);
}
BENCHMARK(BM_FoPdRefinedOustaloup)->DenseRange(5, 9);

void BM_FoPdGrunwaldLetnikov(benchmark::State& state) {
  bc::ControllerParams p = fopd();
  p.approximation.method = bolter::fractional::Method::kGrunwaldLetnikov;
  p.approximation.gl_memory = static_cast<std::size_t>(state.range(0));
  run(state, p);
}
BENCHMARK(BM_FoPdGrunwaldLetnikov)->Arg(500)->Arg(2000);

void BM_Pid(benchmark::State& state) {
  bc::ControllerParams p;
  p.gains.type = bc::ControllerType::kPid;
  p.gains.kp = 32.0;
  p.gains.ki = 2.0;
  p.gains.kd = 0.05;
  p.gains.derivative_filter_s = 0.002;
  p.output_min = -1.0;
  p.output_max = 1.0;
  run(state, p);
}
BENCHMARK(BM_Pid);

}  // namespace

// A loop at rest with a constant reference: its states decay to zero (flushed below 1e-200
// instead of running through subnormal numbers).
void BM_FoPdConvergedLoop(benchmark::State& state) {
  bc::ControllerParams p = fopd();
  p.approximation.order = 7;
  run(state, p, true);
}
BENCHMARK(BM_FoPdConvergedLoop);

void BM_PidConvergedLoop(benchmark::State& state) {
  bc::ControllerParams p;
  p.gains.type = bc::ControllerType::kPid;
  p.gains.kp = 32.0;
  p.gains.ki = 2.0;
  p.gains.kd = 0.05;
  p.gains.derivative_filter_s = 0.002;
  p.output_min = -1.0;
  p.output_max = 1.0;
  run(state, p, true);
}
BENCHMARK(BM_PidConvergedLoop);
