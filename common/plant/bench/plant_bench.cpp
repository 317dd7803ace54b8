// The emulator's plant: ns per six-joint step (one control tick of 1 ms with the presets'
// substeps, and one single RK4 substep), and per ZOH linear-plant step.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>

#include "bolter/plant/cylinder_presets.hpp"
#include "bolter/plant/discrete_linear_plant.hpp"
#include "bolter/plant/hydraulic_params.hpp"

namespace bp = bolter::plant;

namespace {

std::array<bp::NonlinearCylinderParams, 6> six(int substeps) {
  std::array<bp::NonlinearCylinderParams, 6> p;
  for (std::size_t i = 0; i < 6; ++i) {
    p[i] = bp::table1_cylinder();
    p[i].mass_kg *= 1.0 + 0.1 * static_cast<double>(i);
    if (substeps > 0) p[i].substeps = substeps;
  }
  return p;
}

void run_six(benchmark::State& state, int substeps, double dt) {
  bp::SixJointPlant plant(six(substeps));
  std::array<double, 6> u{};
  double t = 0.0;
  for (auto _ : state) {
    t += dt;
    const double c = 3e-4 * std::sin(3.0 * t);  // keeps the joints moving, away from the stops
    for (std::size_t i = 0; i < 6; ++i) u[i] = c;
    benchmark::DoNotOptimize(plant.step(u, dt));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_SixJointTick1kHz(benchmark::State& state) { run_six(state, 0, 1e-3); }
BENCHMARK(BM_SixJointTick1kHz);

void BM_SixJointSingleRk4Substep(benchmark::State& state) { run_six(state, 1, 2.5e-4); }
BENCHMARK(BM_SixJointSingleRk4Substep);

void BM_DiscreteLinearPlantStep(benchmark::State& state) {
  bp::DiscreteLinearPlant plant(bp::paper_plant(), 1e-3);
  double u = 0.0;
  for (auto _ : state) {
    u = u > 1.0 ? -1.0 : u + 1e-3;
    benchmark::DoNotOptimize(plant.step(u));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DiscreteLinearPlantStep);

}  // namespace
