// Real-time filters on synthetic signals with known derivatives: sinusoids plus noise sampled
// at jittered, occasionally dropped stamps. Prints measured lag and RMS error of q, qd, qdd.
#include "rtmsk/filter/realtime.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "common/allocation_counter.h"
#include "rtmsk/filter/fir.h"
#include "rtmsk/filter/offline.h"

namespace rtmsk::filter {
namespace {

constexpr int kChannels = 3;

// Channel c: A sin(2 pi f t + phi) with a second harmonic; gait-like 1 Hz content, amplitudes
// in rad. Returns derivative `k` (0..2).
double truth(int c, double t, int k) {
  const double a1 = 0.5 + 0.1 * c, f1 = 1.0 + 0.2 * c, p1 = 0.3 * c;
  const double a2 = 0.15, f2 = 2.7 + 0.1 * c, p2 = 1.1 + c;
  const double w1 = 2 * M_PI * f1, w2 = 2 * M_PI * f2;
  switch (k) {
    case 0:
      return a1 * std::sin(w1 * t + p1) + a2 * std::sin(w2 * t + p2);
    case 1:
      return a1 * w1 * std::cos(w1 * t + p1) + a2 * w2 * std::cos(w2 * t + p2);
    default:
      return -a1 * w1 * w1 * std::sin(w1 * t + p1) - a2 * w2 * w2 * std::sin(w2 * t + p2);
  }
}

struct Sample {
  double t;
  double x[kChannels];
};

// 100 Hz nominal, +-3 ms uniform jitter, 2% of samples dropped, Gaussian noise `sigma` rad.
std::vector<Sample> makeStream(double sigma, double duration, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.003, 0.003), u(0, 1);
  std::normal_distribution<double> noise(0, sigma);
  std::vector<Sample> s;
  for (int i = 0; i * 0.01 < duration; ++i) {
    if (i > 0 && u(rng) < 0.02) continue;
    Sample smp;
    smp.t = 1.0 + i * 0.01 + (i > 0 ? jitter(rng) : 0.0);
    for (int c = 0; c < kChannels; ++c) smp.x[c] = truth(c, smp.t, 0) + noise(rng);
    s.push_back(smp);
  }
  return s;
}

struct Result {
  double rms[3] = {0, 0, 0};
  double scale[3] = {0, 0, 0};  // RMS of the true signal
  double lag_ms = 0;            // residual phase lag of q relative to output().t
  long outputs = 0;
};

Result run(WindowedKernelFilter& f, const std::vector<Sample>& stream) {
  std::vector<double> tout;
  std::vector<std::vector<double>> qout(kChannels);
  Result r;
  double sum[3] = {0, 0, 0}, ref[3] = {0, 0, 0};
  for (const Sample& s : stream) {
    if (f.push(s.t, s.x, kChannels) != FilterStatus::kOk) continue;
    const FilterOutput& o = f.output();
    if (o.t < 2.0) continue;  // skip the start-up
    ++r.outputs;
    tout.push_back(o.t);
    for (int c = 0; c < kChannels; ++c) {
      const double e[3] = {o.q[c] - truth(c, o.t, 0), o.qd[c] - truth(c, o.t, 1),
                           o.qdd[c] - truth(c, o.t, 2)};
      for (int k = 0; k < 3; ++k) {
        sum[k] += e[k] * e[k];
        ref[k] += truth(c, o.t, k) * truth(c, o.t, k);
      }
      qout[c].push_back(o.q[c]);
    }
  }
  for (int k = 0; k < 3; ++k) {
    r.rms[k] = std::sqrt(sum[k] / (r.outputs * kChannels));
    r.scale[k] = std::sqrt(ref[k] / (r.outputs * kChannels));
  }
  // Lag: the shift tau (0.1 ms steps, -50..+50 ms) minimising RMS(q_est(t) - q_true(t - tau)).
  double best = 1e300;
  for (int i = -500; i <= 500; ++i) {
    const double tau = i * 1e-4;
    double e = 0;
    for (size_t j = 0; j < tout.size(); ++j)
      for (int c = 0; c < kChannels; ++c) {
        const double d = qout[c][j] - truth(c, tout[j] - tau, 0);
        e += d * d;
      }
    if (e < best) best = e, r.lag_ms = tau * 1e3;
  }
  return r;
}

void print(const char* name, const WindowedKernelFilter& f, double sigma, const Result& r) {
  std::printf(
      "%-22s noise %.1e rad: latency %5.1f ms, residual lag %+5.1f ms, RMS q %.2e (%.2f%%) "
      "qd %.2e (%.2f%%) qdd %.2e (%.2f%%)\n",
      name, sigma, f.delay() * 1e3, r.lag_ms, r.rms[0], 100 * r.rms[0] / r.scale[0], r.rms[1],
      100 * r.rms[1] / r.scale[1], r.rms[2], 100 * r.rms[2] / r.scale[2]);
}

LowPassSmoothFilter::Parameters lpsfParams() {
  LowPassSmoothFilter::Parameters p;
  p.channels = kChannels;
  return p;
}
LocalPolynomialFilter::Parameters lpfParams() {
  LocalPolynomialFilter::Parameters p;
  p.channels = kChannels;
  return p;
}

TEST(RealtimeFilters, LagAndErrorOnNoisyJitteredSinusoids) {
  // Bounds (relative RMS error over all channels after 1 s of start-up; signals 1-3.3 Hz,
  // noise 0.1 deg = 1.7e-3 rad and 0.5 deg = 8.7e-3 rad), each about 1.3x what was measured:
  //   (a) OpenSimRT 35 / 6 Hz / 14: latency 140 ms, |residual lag| < 2 ms,
  //       q < 2.5%, qd < 5%, qdd < 8% (0.1 deg) / 10% (0.5 deg); its error is mostly the FIR's
  //       attenuation of the 3 Hz harmonic, hardly noise.
  //   (b) local quartic 19 / delay 6: latency 60 ms, |residual lag| < 2 ms,
  //       q < 0.5% / 1.5%, qd < 1.5% / 5%, qdd < 7% / 14%.
  for (double sigma : {1.7e-3, 8.7e-3}) {
    const std::vector<Sample> stream = makeStream(sigma, 20.0, 11);
    LowPassSmoothFilter a(lpsfParams());
    LocalPolynomialFilter b(lpfParams());
    const Result ra = run(a, stream), rb = run(b, stream);
    print("(a) LowPassSmooth", a, sigma, ra);
    print("(b) LocalPolynomial", b, sigma, rb);
    const bool low = sigma < 5e-3;
    for (const Result* r : {&ra, &rb}) {
      EXPECT_GT(r->outputs, 1200);
      EXPECT_LT(std::fabs(r->lag_ms), 2.0);
    }
    EXPECT_LT(ra.rms[0] / ra.scale[0], 0.025);
    EXPECT_LT(ra.rms[1] / ra.scale[1], 0.05);
    EXPECT_LT(ra.rms[2] / ra.scale[2], low ? 0.08 : 0.10);
    EXPECT_LT(rb.rms[0] / rb.scale[0], low ? 0.005 : 0.015);
    EXPECT_LT(rb.rms[1] / rb.scale[1], low ? 0.015 : 0.05);
    EXPECT_LT(rb.rms[2] / rb.scale[2], low ? 0.07 : 0.14);
    EXPECT_NEAR(a.delay(), 0.14, 1e-12);
    EXPECT_NEAR(b.delay(), 0.06, 1e-12);
  }
}

// RMS of the filter's q, qd, qdd over `stream` after 1 s of start-up (the noise it passes, for
// a stream of noise only: the filter is linear).
std::array<double, 3> outputRms(WindowedKernelFilter& f, const std::vector<Sample>& stream) {
  double sum[3] = {0, 0, 0};
  long n = 0;
  for (const Sample& s : stream) {
    if (f.push(s.t, s.x, kChannels) != FilterStatus::kOk || f.output().t < 2.0) continue;
    for (int c = 0; c < kChannels; ++c, ++n) {
      sum[0] += f.output().q[c] * f.output().q[c];
      sum[1] += f.output().qd[c] * f.output().qd[c];
      sum[2] += f.output().qdd[c] * f.output().qdd[c];
    }
  }
  return {std::sqrt(sum[0] / n), std::sqrt(sum[1] / n), std::sqrt(sum[2] / n)};
}

// The delay/noise trade-off of ik_node's local polynomial at the sensors' 100 Hz (README
// "Latency"): config/sensors_100hz.yaml's window 31, delay 10 = 100 ms (the chain's default before
// the 6 Hz lowpass_smooth) against the lower-delay ones full_chain.launch offers
// (filter:=local_polynomial with the filter_window / filter_delay args). The output is
// the value `delay` samples before the newest one, fitted from fewer samples the shorter the
// window and the closer to its end, so more of the sensor noise reaches q, qd and above all qdd
// (the noise part, measured on a stream of noise only, 0.1 deg); the wide default window in turn
// flattens fast content (the error on the clean 1-3.3 Hz signals). Asserted: each step down in
// delay passes more qdd noise, the residual lag stays < 2 ms (the stated delay is the delay),
// and the noise stays within about 1.3x of what was measured.
TEST(RealtimeFilters, DelayNoiseTradeOffAt100Hz) {
  struct Setting {
    int window, delay;
    double max_qdd_noise;  // rad/s^2 RMS at 0.1 deg noise
  };
  const Setting settings[] = {{31, 10, 0.26}, {21, 5, 1.07}, {15, 3, 3.2}};
  const double sigma = 1.7e-3;
  const std::vector<Sample> noisy = makeStream(sigma, 20.0, 11);
  std::vector<Sample> noise = noisy, clean = noisy;
  for (size_t i = 0; i < noisy.size(); ++i)
    for (int c = 0; c < kChannels; ++c) {
      clean[i].x[c] = truth(c, noisy[i].t, 0);
      noise[i].x[c] = noisy[i].x[c] - clean[i].x[c];
    }
  double previous_qdd = 0;
  for (const Setting& s : settings) {
    LocalPolynomialFilter::Parameters p = lpfParams();
    p.rate_hz = 100.0;
    p.window = s.window;
    p.delay = s.delay;
    LocalPolynomialFilter f(p), g(p);
    const Result r = run(f, clean);
    const std::array<double, 3> n = outputRms(g, noise);
    std::printf(
        "quartic %d / delay %2d: latency %5.1f ms, residual lag %+4.1f ms; noise 0.1 deg -> "
        "q %.2e rad, qd %.3f rad/s, qdd %.2f rad/s^2; error on the clean signals q %.2f%% qd "
        "%.2f%% qdd %.2f%%\n",
        s.window, s.delay, f.delay() * 1e3, r.lag_ms, n[0], n[1], n[2], 100 * r.rms[0] / r.scale[0],
        100 * r.rms[1] / r.scale[1], 100 * r.rms[2] / r.scale[2]);
    EXPECT_NEAR(f.delay(), s.delay * 0.01, 1e-12);
    EXPECT_LT(std::fabs(r.lag_ms), 2.0);
    EXPECT_LT(n[2], s.max_qdd_noise);
    EXPECT_GT(n[2], previous_qdd) << s.window << "/" << s.delay
                                  << ": a shorter delay should pass more qdd noise";
    previous_qdd = n[2];
  }
}

TEST(RealtimeFilters, KernelsEqualThePublishedPipelineOnTheWindow) {
  // OpenSimRT evaluates LowpassFIR(M/2) + GCVSpline(order) on the window every sample; our
  // kernels must give the same numbers on the resampled window.
  LowPassSmoothFilter::Parameters p = lpsfParams();
  p.channels = 1;
  LowPassSmoothFilter f(p);
  std::vector<double> window;
  double worst[3] = {0, 0, 0};
  for (int i = 0; i < 200; ++i) {
    const double t = i * 0.01, x = truth(0, t, 0) + 0.01 * std::sin(37.0 * i);
    window.push_back(x);
    if (window.size() > 35) window.erase(window.begin());
    if (f.push(t, &x, 1) != FilterStatus::kOk) continue;
    std::vector<double> knots(35);
    for (int j = 0; j < 35; ++j) knots[j] = t - (34 - j) * 0.01;
    const GcvSpline s(3, knots, lowpassFir(window, 17, 0.01, 6.0));
    const double te = knots[35 - 14 - 1];
    ASSERT_NEAR(f.output().t, te, 1e-12);
    const double ref[3] = {s.value(te), s.derivative(te, 1), s.derivative(te, 2)};
    const double got[3] = {f.output().q[0], f.output().qd[0], f.output().qdd[0]};
    for (int k = 0; k < 3; ++k) worst[k] = std::max(worst[k], std::fabs(got[k] - ref[k]));
  }
  std::printf("kernel vs direct FIR+spline: max diff q %.2e qd %.2e qdd %.2e\n", worst[0], worst[1],
              worst[2]);
  EXPECT_LT(worst[0], 1e-10);
  EXPECT_LT(worst[1], 1e-8);
  EXPECT_LT(worst[2], 1e-6);
}

TEST(RealtimeFilters, LinesOnNonUniformStampsAreExact) {
  // Resampling is linear and both kernels reproduce straight lines exactly, so a ramp sampled at
  // jittered stamps must come out exact: q = line(t), qd = slope, qdd = 0.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.004, 0.004);
  LowPassSmoothFilter a(lpsfParams());
  LocalPolynomialFilter b(lpfParams());
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    const double t = 5.0 + i * 0.01 + jitter(rng);
    double x[kChannels];
    for (int c = 0; c < kChannels; ++c) x[c] = 0.3 * c - 1.5 * t;
    for (WindowedKernelFilter* f :
         {static_cast<WindowedKernelFilter*>(&a), static_cast<WindowedKernelFilter*>(&b)}) {
      if (f->push(t, x, kChannels) != FilterStatus::kOk) continue;
      ++checked;
      const FilterOutput& o = f->output();
      for (int c = 0; c < kChannels; ++c) {
        EXPECT_NEAR(o.q[c], 0.3 * c - 1.5 * o.t, 1e-9);
        EXPECT_NEAR(o.qd[c], -1.5, 1e-7);
        EXPECT_NEAR(o.qdd[c], 0.0, 1e-4);
      }
    }
  }
  EXPECT_GT(checked, 400);
}

TEST(RealtimeFilters, RejectsBadSamplesKeepsStateAndNeverAllocates) {
  RTMSK_REQUIRE_ALLOCATION_COUNTER();
  const std::vector<Sample> stream = makeStream(1e-3, 3.0, 5);
  test::AllocationScope construction;
  LowPassSmoothFilter clean(lpsfParams()), dirty(lpsfParams());
  LocalPolynomialFilter clean_b(lpfParams()), dirty_b(lpfParams());
  const double nan_x[kChannels] = {0.1, NAN, 0.2};
  const double inf_x[kChannels] = {INFINITY, 0, 0};
  int warmups = 0;
  ASSERT_GT(construction.count(), 0u) << "allocation counter not active";
  test::AllocationScope pushes;
  for (size_t i = 0; i < stream.size(); ++i) {
    const Sample& s = stream[i];
    const FilterStatus st = clean.push(s.t, s.x, kChannels);
    EXPECT_EQ(dirty.push(s.t, s.x, kChannels), st);
    clean_b.push(s.t, s.x, kChannels);
    dirty_b.push(s.t, s.x, kChannels);
    if (st == FilterStatus::kWarmingUp) {
      ++warmups;
      EXPECT_FALSE(clean.output().valid);
    }
    if (i % 7 == 3) {  // garbage between good samples must change nothing
      EXPECT_EQ(dirty.push(s.t + 0.001, nan_x, kChannels), FilterStatus::kRejected);
      EXPECT_EQ(dirty.push(s.t + 0.001, inf_x, kChannels), FilterStatus::kRejected);
      EXPECT_EQ(dirty.push(s.t, s.x, kChannels), FilterStatus::kRejected);        // same stamp
      EXPECT_EQ(dirty.push(s.t - 0.5, s.x, kChannels), FilterStatus::kRejected);  // back in time
      EXPECT_EQ(dirty.push(NAN, s.x, kChannels), FilterStatus::kRejected);
      EXPECT_EQ(dirty.push(s.t + 0.001, s.x, 2), FilterStatus::kRejected);  // wrong size
      EXPECT_EQ(dirty_b.push(s.t + 0.001, nan_x, kChannels), FilterStatus::kRejected);
    }
    ASSERT_EQ(clean.output().valid, dirty.output().valid);
    if (clean.output().valid) {
      ASSERT_EQ(clean.output().t, dirty.output().t);
      for (int c = 0; c < kChannels; ++c) {
        ASSERT_EQ(clean.output().q[c], dirty.output().q[c]);  // bit-identical
        ASSERT_EQ(clean.output().qdd[c], dirty.output().qdd[c]);
        ASSERT_EQ(clean_b.output().qd[c], dirty_b.output().qd[c]);
      }
    }
  }
  EXPECT_EQ(pushes.count(), 0u) << "push() allocated";
  EXPECT_GE(warmups, 30);  // 35-sample window, ~2% drops
}

TEST(RealtimeFilters, GridStampsAtEpochTimesAreReleasedAtOnce) {
  // ik_node's sensor sets are stamped origin + i * period at epoch-sized times (~1.8e9 s, where a
  // double's step is 2.4e-7 s); the filter's own grid, anchored at its first stamp, meets them up
  // to that rounding. Every set must release its own grid time at once: one left for the next
  // set is a sample of latency, and when that set releases two, the first one's output is lost.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> second(0, 100000), start(0, 500);
  for (double rate : {60.0, 100.0}) {
    const double period = 1.0 / rate;
    int late = 0, pushes = 0;
    for (int run = 0; run < 50; ++run) {
      const double origin = std::ceil((1797536000.0 + second(rng)) / period) * period;
      const int first = start(rng);
      LocalPolynomialFilter::Parameters p = lpfParams();
      p.rate_hz = rate;
      LocalPolynomialFilter f(p);
      double x[kChannels] = {0};
      for (int n = 0; n < 200; ++n) {
        const double t = origin + static_cast<double>(first + n) * period;
        const FilterStatus st = f.push(t, x, kChannels);
        if (n < p.window - 1) continue;
        ++pushes;
        late += st != FilterStatus::kOk || std::fabs(f.output().t - (t - p.delay * period)) > 1e-6;
      }
    }
    std::printf("%.0f Hz: %d of %d grid stamps not released at once\n", rate, late, pushes);
    EXPECT_EQ(late, 0) << rate << " Hz";
  }
}

TEST(RealtimeFilters, LongGapRestartsTheWindow) {
  LocalPolynomialFilter f(lpfParams());
  double x[kChannels] = {0, 0, 0};
  for (int i = 0; i < 40; ++i) f.push(i * 0.01, x, kChannels);
  EXPECT_TRUE(f.output().valid);
  EXPECT_EQ(f.push(0.39 + 1.0, x, kChannels), FilterStatus::kWarmingUp);
  EXPECT_FALSE(f.output().valid);
  FilterStatus st = FilterStatus::kWarmingUp;
  for (int i = 1; i < 19; ++i) st = f.push(1.39 + i * 0.01, x, kChannels);
  EXPECT_EQ(st, FilterStatus::kOk);  // on-grid stamps: the 19th sample fills the window
  EXPECT_NEAR(f.output().t, 1.39 + 18 * 0.01 - 0.06, 1e-9);
}

TEST(RealtimeFilters, RejectsParametersOpenSimRtRejects) {
  LowPassSmoothFilter::Parameters p = lpsfParams();
  p.delay = 1;
  EXPECT_THROW(LowPassSmoothFilter{p}, std::invalid_argument);
  p = lpsfParams();
  p.memory = 4;
  EXPECT_THROW(LowPassSmoothFilter{p}, std::invalid_argument);
  p = lpsfParams();
  p.spline_order = 4;
  EXPECT_THROW(LowPassSmoothFilter{p}, std::invalid_argument);
  LocalPolynomialFilter::Parameters q = lpfParams();
  q.degree = 19;
  EXPECT_THROW(LocalPolynomialFilter{q}, std::invalid_argument);
}

}  // namespace
}  // namespace rtmsk::filter
