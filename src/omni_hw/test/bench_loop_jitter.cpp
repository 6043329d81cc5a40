// Loop period jitter at 500 Hz: our absolute-deadline MonotonicRate against the
// named baseline, a naive loop of relative 2 ms sleeps (std::this_thread::sleep_for).
// Reported as counters (p50/p99 of |period - 2 ms| in microseconds); compare the
// two rows of the same run, since machines are noisy.
#include <benchmark/benchmark.h>

#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <thread>

#include "omni_hw/loop_timing.hpp"

namespace {
constexpr double kRate = 500.0;
constexpr int kCycles = 2500;  // five seconds of loop

void report(benchmark::State& state, const omni_hw::LoopTimingStats& stats, double elapsed) {
  state.counters["jitter_p50_us"] = stats.jitterQuantile(0.50) * 1e6;
  state.counters["jitter_p99_us"] = stats.jitterQuantile(0.99) * 1e6;
  state.counters["period_p50_us"] = stats.periodQuantile(0.50) * 1e6;
  state.counters["mean_period_us"] = elapsed / kCycles * 1e6;
}

void BM_MonotonicRate500Hz(benchmark::State& state) {
  for (auto _ : state) {
    omni_hw::LoopTimingStats stats(1.0 / kRate, kCycles);
    omni_hw::MonotonicRate rate(kRate);
    const double start = omni_hw::monotonicNow();
    for (int i = 0; i < kCycles; ++i) stats.addCycle(rate.sleep(), 0.0);
    report(state, stats, omni_hw::monotonicNow() - start);
  }
}

void BM_Baseline_RelativeSleep500Hz(benchmark::State& state) {
  for (auto _ : state) {
    omni_hw::LoopTimingStats stats(1.0 / kRate, kCycles);
    double last = omni_hw::monotonicNow();
    const double start = last;
    for (int i = 0; i < kCycles; ++i) {
      std::this_thread::sleep_for(std::chrono::microseconds(2000));
      const double now = omni_hw::monotonicNow();
      stats.addCycle(now - last, 0.0);
      last = now;
    }
    report(state, stats, omni_hw::monotonicNow() - start);
  }
}
}  // namespace

// The same pacer in a SCHED_FIFO thread, as the control-loop node runs with
// ~realtime_priority > 0 (needs root or CAP_SYS_NICE).
void BM_MonotonicRate500Hz_Fifo(benchmark::State& state) {
  sched_param param{};
  param.sched_priority = 50;
  if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) != 0) {
    state.SkipWithError("SCHED_FIFO not permitted");
    for (auto _ : state) {
    }
    return;
  }
  BM_MonotonicRate500Hz(state);
  param.sched_priority = 0;
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &param);
}

BENCHMARK(BM_Baseline_RelativeSleep500Hz)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MonotonicRate500Hz)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MonotonicRate500Hz_Fifo)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
