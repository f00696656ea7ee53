#include "rtmsk/filter/realtime.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "rtmsk/filter/fir.h"
#include "rtmsk/filter/offline.h"

namespace rtmsk::filter {

WindowedKernelFilter::WindowedKernelFilter(int channels, double rate_hz, int window,
                                           int delay_samples, double max_gap_s)
    : channels_(channels),
      dt_(1.0 / rate_hz),
      window_(window),
      delay_samples_(delay_samples),
      max_gap_(max_gap_s) {
  if (channels < 1) throw std::invalid_argument("real-time filter: channels must be >= 1");
  if (!(rate_hz > 0) || !std::isfinite(rate_hz))
    throw std::invalid_argument("real-time filter: rate must be > 0");
  if (window < 2) throw std::invalid_argument("real-time filter: window must be >= 2");
  if (!(max_gap_s > 0)) throw std::invalid_argument("real-time filter: max gap must be > 0");
  ring_ = Eigen::MatrixXd::Zero(channels, window);
  x_prev_ = Eigen::VectorXd::Zero(channels);
  out_.q = Eigen::VectorXd::Zero(channels);
  out_.qd = Eigen::VectorXd::Zero(channels);
  out_.qdd = Eigen::VectorXd::Zero(channels);
  for (auto& k : k_) k = Eigen::VectorXd::Zero(window);
}

void WindowedKernelFilter::setKernels(const Eigen::VectorXd& k0, const Eigen::VectorXd& k1,
                                      const Eigen::VectorXd& k2) {
  k_[0] = k0;
  k_[1] = k1;
  k_[2] = k2;
}

const Eigen::VectorXd& WindowedKernelFilter::kernel(int derivative_order) const {
  if (derivative_order < 0 || derivative_order > 2)
    throw std::invalid_argument("kernel: derivative order must be 0..2");
  return k_[derivative_order];
}

void WindowedKernelFilter::reset() {
  head_ = 0;
  filled_ = 0;
  have_prev_ = false;
  next_index_ = 0;
  out_.valid = false;
}

void WindowedKernelFilter::addGridSample(const double* x_prev, const double* x, double a) {
  for (int c = 0; c < channels_; ++c) ring_(c, head_) = x_prev[c] + a * (x[c] - x_prev[c]);
  head_ = (head_ + 1) % window_;
  if (filled_ < window_) ++filled_;
}

void WindowedKernelFilter::evaluate() {
  out_.q.setZero();
  out_.qd.setZero();
  out_.qdd.setZero();
  // When the ring is full, head_ is the oldest sample.
  for (int i = 0; i < window_; ++i) {
    const int col = (head_ + i) % window_;
    out_.q.noalias() += k_[0][i] * ring_.col(col);
    out_.qd.noalias() += k_[1][i] * ring_.col(col);
    out_.qdd.noalias() += k_[2][i] * ring_.col(col);
  }
  out_.t = t_anchor_ + static_cast<double>(next_index_ - 1 - delay_samples_) * dt_;
  out_.valid = true;
}

FilterStatus WindowedKernelFilter::push(double t, const double* x, int size) {
  if (size != channels_ || x == nullptr || !std::isfinite(t)) return FilterStatus::kRejected;
  for (int c = 0; c < channels_; ++c)
    if (!std::isfinite(x[c])) return FilterStatus::kRejected;
  if (have_prev_) {
    if (!(t > t_prev_)) return FilterStatus::kRejected;
    if (t - t_prev_ > max_gap_) reset();  // too long to interpolate across: start again
  }
  if (!have_prev_) {
    t_anchor_ = t;
    next_index_ = 1;
    addGridSample(x, x, 0.0);
    t_prev_ = t;
    for (int c = 0; c < channels_; ++c) x_prev_[c] = x[c];
    have_prev_ = true;
    return FilterStatus::kWarmingUp;
  }
  bool produced = false;
  // A grid point within rounding after t counts as reached: stamps that are on the grid up to
  // rounding must not wait for the next sample (that adds one step of lag, and the next push then
  // releases two grid points, of which only the newest is evaluated). Rounding is a millionth of
  // a step, or a few of the double's steps at t's magnitude (2.4e-7 s at epoch-sized stamps of
  // ~1.8e9 s, more than a millionth of 10 ms).
  const double tolerance =
      std::max(1e-6 * dt_, 8 * std::numeric_limits<double>::epsilon() * std::fabs(t));
  for (;;) {
    const double tg = t_anchor_ + static_cast<double>(next_index_) * dt_;
    if (tg > t + tolerance) break;
    addGridSample(x_prev_.data(), x, std::min(1.0, (tg - t_prev_) / (t - t_prev_)));
    ++next_index_;
    produced = true;
  }
  t_prev_ = t;
  for (int c = 0; c < channels_; ++c) x_prev_[c] = x[c];
  if (filled_ < window_) return FilterStatus::kWarmingUp;
  if (!produced) return FilterStatus::kNoNewSample;
  evaluate();
  return FilterStatus::kOk;
}

// --------------------------------------------------------------------------------------------

LowPassSmoothFilter::LowPassSmoothFilter(const Parameters& p)
    : WindowedKernelFilter(p.channels, p.rate_hz, p.memory, p.delay, p.max_gap_s), p_(p) {
  if (p.memory - 4 <= 0) throw std::invalid_argument("LowPassSmoothFilter: memory must be > 4");
  if (p.delay < 2 || p.delay > p.memory - 2)
    throw std::invalid_argument("LowPassSmoothFilter: delay must be in 2..memory-2");
  if (p.spline_order < 1 || p.spline_order > 7 || p.spline_order % 2 == 0)
    throw std::invalid_argument("LowPassSmoothFilter: spline order must be odd, 1..7");
  if (!(p.cutoff_hz > 0)) throw std::invalid_argument("LowPassSmoothFilter: cutoff must be > 0");
  const int n = p.memory;
  const double dt = 1.0 / p.rate_hz;
  // Knots relative to the window start: the spline depends only on knot differences, and
  // relative knots keep the kernel independent of the absolute time.
  std::vector<double> knots(n);
  for (int i = 0; i < n; ++i) knots[i] = i * dt;
  const double t_eval = knots[n - p.delay - 1];
  Eigen::VectorXd k0(n), k1(n), k2(n);
  std::vector<double> impulse(n, 0.0);
  for (int j = 0; j < n; ++j) {
    impulse.assign(n, 0.0);
    impulse[j] = 1.0;
    const std::vector<double> xf = lowpassFir(impulse, n / 2, dt, p.cutoff_hz);
    const GcvSpline s(p.spline_order, knots, xf);
    k0[j] = s.value(t_eval);
    k1[j] = s.derivative(t_eval, 1);
    k2[j] = s.derivative(t_eval, 2);
  }
  setKernels(k0, k1, k2);
}

LocalPolynomialFilter::LocalPolynomialFilter(const Parameters& p)
    : WindowedKernelFilter(p.channels, p.rate_hz, p.window, p.delay, p.max_gap_s), p_(p) {
  if (p.degree < 2 || p.degree >= p.window)
    throw std::invalid_argument("LocalPolynomialFilter: need 2 <= degree < window");
  if (p.delay < 0 || p.delay >= p.window)
    throw std::invalid_argument("LocalPolynomialFilter: need 0 <= delay < window");
  const int n = p.window, d = p.degree;
  const double dt = 1.0 / p.rate_hz;
  // Least squares in sample units centred on the evaluation point (well conditioned), then
  // scaled to seconds: coefficient k of the fit is the k-th derivative / k!.
  Eigen::MatrixXd a(n, d + 1);
  for (int i = 0; i < n; ++i) {
    const double u = i - (n - 1 - p.delay);
    double pw = 1.0;
    for (int k = 0; k <= d; ++k, pw *= u) a(i, k) = pw;
  }
  const Eigen::MatrixXd pinv =
      a.colPivHouseholderQr().solve(Eigen::MatrixXd::Identity(n, n));  // (d+1) x n
  setKernels(pinv.row(0).transpose(), pinv.row(1).transpose() / dt,
             2.0 * pinv.row(2).transpose() / (dt * dt));
}

}  // namespace rtmsk::filter
