#include "engine/filter.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace openkrash {

LagFilter::LagFilter(double tau) : tau_(tau) {
  if (!(tau >= 0.0) || !std::isfinite(tau)) {
    throw std::invalid_argument("lag filter: tau must be >= 0 and finite, got " +
                                std::to_string(tau));
  }
}

LagFilter LagFilter::FromCornerHz(double fc) {
  if (!(fc > 0.0) || !std::isfinite(fc)) {
    throw std::invalid_argument(
        "lag filter: corner frequency must be > 0 Hz, got " +
        std::to_string(fc));
  }
  return LagFilter(1.0 / (2.0 * std::numbers::pi * fc));
}

void LagFilter::SetDecay(double dt) {
  cached_dt_ = dt;
  if (tau_ == 0.0) {
    decay_ = 0.0;
    ramp_gain_ = 0.0;  // with E = 0: y1 = x1
    return;
  }
  const double r = dt / tau_;
  decay_ = std::exp(-r);
  // s tau (1 - E) = (x1 - x0) (1 - E)/r keeps its digits when dt << tau
  // (1 - E by expm1).
  ramp_gain_ = r > 1e-8 ? -std::expm1(-r) / r : 1.0 - 0.5 * r;
}

double LagFilter::StepHeld(double x, double dt) {
  UpdateDecay(dt);
  y_ = x + (y_ - x) * decay_;
  x_prev_ = x;
  return y_;
}

double CfcDesignHz(int cfc) {
  switch (cfc) {
    case 60:
    case 180:
    case 600:
    case 1000:
      return 2.0775 * cfc;
    default:
      throw std::invalid_argument(
          "CFC filter: channel frequency class must be 60, 180, 600 or 1000, "
          "got " +
          std::to_string(cfc));
  }
}

double CfcCornerHz(int cfc) {
  return CfcDesignHz(cfc) * std::pow(std::numbers::sqrt2 - 1.0, 0.25);
}

size_t CfcPadSamples(int cfc, double dt) {
  const double fd = CfcDesignHz(cfc);
  const double span = std::max(0.010, 5.0 / fd);
  return static_cast<size_t>(std::ceil(span / dt - 1e-9));
}

namespace {

struct Biquad {
  double a0, a1, a2, b1, b2;
};

// SAE J211/1 Appendix C coefficients for one pass.
Biquad J211Coefficients(int cfc, double dt) {
  const double wd = 2.0 * std::numbers::pi * CfcDesignHz(cfc);
  const double wa = std::tan(wd * dt / 2.0);
  const double s2 = std::numbers::sqrt2;
  const double den = 1.0 + s2 * wa + wa * wa;
  Biquad q;
  q.a0 = wa * wa / den;
  q.a1 = 2.0 * q.a0;
  q.a2 = q.a0;
  q.b1 = -2.0 * (wa * wa - 1.0) / den;
  q.b2 = (-1.0 + s2 * wa - wa * wa) / den;
  return q;
}

// One pass over y[0..n) in the given direction, states started at the first
// sample visited (first-sample-value initialisation).
void RunPass(const Biquad& q, double* y, size_t n, bool forward) {
  if (n == 0) return;
  const ptrdiff_t step = forward ? 1 : -1;
  ptrdiff_t i = forward ? 0 : static_cast<ptrdiff_t>(n) - 1;
  double x1 = y[i], x2 = y[i], y1 = y[i], y2 = y[i];
  for (size_t k = 0; k < n; ++k, i += step) {
    const double x0 = y[i];
    const double y0 = q.a0 * x0 + q.a1 * x1 + q.a2 * x2 + q.b1 * y1 + q.b2 * y2;
    x2 = x1;
    x1 = x0;
    y2 = y1;
    y1 = y0;
    y[i] = y0;
  }
}

}  // namespace

void FilterCfcInPlace(double* x, size_t n, double dt, int cfc,
                      std::vector<double>& scratch) {
  const double fd = CfcDesignHz(cfc);  // validates the class
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("CFC filter: dt must be > 0, got " +
                                std::to_string(dt));
  }
  const double fs = 1.0 / dt;
  if (!(fs > 2.0 * fd)) {
    throw std::invalid_argument(
        "CFC filter: CFC " + std::to_string(cfc) + " needs a sample rate above " +
        std::to_string(2.0 * fd) + " Hz (design frequency " +
        std::to_string(fd) + " Hz below Nyquist), got " + std::to_string(fs) +
        " Hz");
  }
  if (n == 0) return;
  const size_t m = CfcPadSamples(cfc, dt);
  scratch.resize(n + 2 * m);
  double* y = scratch.data();
  // Odd reflection about each end sample; beyond the record, hold.
  const double first = x[0], last = x[n - 1];
  for (size_t k = 1; k <= m; ++k) {
    const size_t j = std::min(k, n - 1);
    y[m - k] = 2.0 * first - x[j];
    y[m + n - 1 + k] = 2.0 * last - x[n - 1 - j];
  }
  std::copy(x, x + n, y + m);
  const Biquad q = J211Coefficients(cfc, dt);
  RunPass(q, y, n + 2 * m, /*forward=*/true);
  RunPass(q, y, n + 2 * m, /*forward=*/false);
  std::copy(y + m, y + m + n, x);
}

std::vector<double> FilterCfc(const std::vector<double>& x, double dt,
                              int cfc) {
  std::vector<double> out = x;
  std::vector<double> scratch;
  FilterCfcInPlace(out.data(), out.size(), dt, cfc, scratch);
  return out;
}

}  // namespace openkrash
