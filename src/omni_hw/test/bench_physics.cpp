// Real-time factor of the physics at its 1 kHz step on one core, beside the named
// baseline: Bullet stepping the same chassis body with no wheel model at all.
#include <benchmark/benchmark.h>

#include "omni_hw/omni_physics.hpp"
#include "sim_test_model.hpp"

namespace {
using namespace omni_hw;

void BM_Physics1kHz(benchmark::State& state) {
  OmniPhysics sim(test::defaultModel(), floorByName("carpet"), {}, {}, {});
  sim.reset(0.0, 1.2, 0.0);
  sim.setWheelTargets(test::paperJointSpeeds(0.2, 0.1, 0.5));
  for (auto _ : state) sim.step();
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * sim.stepSize(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Physics1kHz);
}  // namespace

BENCHMARK_MAIN();
