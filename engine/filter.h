#pragma once
// Filters for acceleration channels (docs/method.md, "Auxiliary results"):
// the KRASH first-order lag,
// applied online every integration step, and the SAE J211/1 channel frequency
// class (CFC) filters, applied after the run to a whole sampled record.
//
// Lag filter
//   dy/dt = (x - y) / tau, tau = 1 / (2 pi fc).
//   Step() is the exact discretisation for an input that varies linearly over
//   the step (first-order hold): with s = (x1 - x0)/h and E = exp(-h/tau),
//     y1 = x1 - s tau + (y0 - x0 + s tau) E.
//   StepHeld() is the exact discretisation for an input held at the new value
//   over the step (zero-order hold): y1 = x1 + (y0 - x1) E.
//   Both are unconditionally stable and exact at every dt for their input
//   model; neither allocates.
//
// CFC filter (SAE J211/1, Appendix C)
//   One pass is the two-pole Butterworth low-pass of the standard,
//     wd = 2 pi CFC 2.0775, wa = tan(wd T / 2),
//     a0 = wa^2 / (1 + sqrt2 wa + wa^2), a1 = 2 a0, a2 = a0,
//     b1 = -2 (wa^2 - 1) / (1 + sqrt2 wa + wa^2),
//     b2 = (-1 + sqrt2 wa - wa^2) / (1 + sqrt2 wa + wa^2),
//     Y[t] = a0 X[t] + a1 X[t-1] + a2 X[t-2] + b1 Y[t-1] + b2 Y[t-2],
//   run forward and then backward over the record, so the phase cancels and
//   the magnitudes multiply. With r = tan(pi f T) / wa, one pass has
//   |H1|^2 = 1 / (1 + r^4) and the overall magnitude is G = |H1|^2.
//   The factor 2.0775 puts the overall -3 dB point (G = 1/sqrt2, r^4 =
//   sqrt2 - 1) at 0.8022 * 2.0775 CFC = 1.667 CFC; at f = CFC,
//   r = 1/2.0775 (for fs >> CFC) and G = 1/(1 + 2.0775^-4) = -0.45 dB,
//   within the +-0.5 dB pass band that J211/1's response corridor (its
//   Figure 1) sets up to the class frequency.
//
//   Start-up. A recursive filter started on a signal that does not begin at
//   rest rings, and the backward pass rings at the record's end the same
//   way. We pad each end with an odd (point) reflection about the end sample,
//     x[-k] = 2 x[0] - x[k],   x[n-1+k] = 2 x[n-1] - x[n-1-k],
//   which continues the record's level and slope through the end, and start
//   each pass with every delayed state set to the first (padded) sample value
//   (the "first-sample-value" initialisation). The pad is
//     m = ceil(max(10 ms, 5 / f_design) / T) samples
//   (10 ms, or 5 periods of the design frequency for the low classes, where
//   the filter's impulse response is still ringing after 10 ms). Records
//   shorter than the pad are reflected as far as they go and then held at the
//   last reflected value. The padding is removed after the backward pass.
//
//   Sample rate. The bilinear design needs the design frequency 2.0775 CFC
//   below Nyquist, i.e. fs > 4.155 CFC; below that we throw. That is a hard
//   mathematical limit, not a quality one: for a response that follows the
//   analog Butterworth closely use a rate many times 1.667 CFC (see
//   J211/1 for its recommended sample rates).
#include <cstddef>
#include <vector>

namespace openkrash {

// First-order lag, usable online: one call per integration step, no heap.
class LagFilter {
 public:
  // tau in s, >= 0 (0 passes the input through). Throws std::invalid_argument
  // for tau < 0 or not finite.
  explicit LagFilter(double tau);
  // tau = 1 / (2 pi fc); fc in Hz, > 0.
  static LagFilter FromCornerHz(double fc);

  // Output and previous input both set to y0 (the filter at rest on y0).
  void Reset(double y0) { Reset(y0, y0); }
  // Output y0, previous input x0 (e.g. Reset(0, 1) for a step at t = 0+).
  void Reset(double y0, double x0) {
    y_ = y0;
    x_prev_ = x0;
  }

  // Advance by dt > 0 with the input linear from the previous x to this x:
  //   y1 = x1 - s tau + (y0 - x0 + s tau) E,  s = (x1 - x0)/dt, E = e^(-dt/tau).
  // Inline: every mass runs three of these per integration step. With
  // tau = 0 both gains are 0, so y1 = x1.
  double Step(double x, double dt) {
    UpdateDecay(dt);
    y_ = x + (y_ - x_prev_) * decay_ - (x - x_prev_) * ramp_gain_;
    x_prev_ = x;
    return y_;
  }
  // Advance by dt > 0 with the input held at x over the step.
  double StepHeld(double x, double dt);

  double value() const { return y_; }
  double tau() const { return tau_; }
  // The two gains of Step for this dt: y1 = x1 + (y0 - x0) decay - (x1 - x0)
  // ramp_gain. For callers that run many filters of one tau as arrays.
  void Gains(double dt, double* decay, double* ramp_gain) {
    UpdateDecay(dt);
    *decay = decay_;
    *ramp_gain = ramp_gain_;
  }

 private:
  // exp(-dt/tau) and the ramp gain, cached for the last dt seen.
  void UpdateDecay(double dt) {
    if (dt != cached_dt_) SetDecay(dt);
  }
  void SetDecay(double dt);

  double tau_;
  double y_ = 0.0;
  double x_prev_ = 0.0;
  double cached_dt_ = -1.0;
  double decay_ = 0.0;      // exp(-dt/tau)
  double ramp_gain_ = 1.0;  // (1 - exp(-dt/tau)) tau/dt
};

// Channel frequency class -> design frequency 2.0775 CFC (Hz) of one pass.
// Throws std::invalid_argument unless cfc is 60, 180, 600 or 1000.
double CfcDesignHz(int cfc);
// The overall (forward+backward) -3 dB frequency of the analog design,
// 2.0775 CFC (sqrt2 - 1)^(1/4) = 1.6666 CFC.
double CfcCornerHz(int cfc);
// Samples of padding used at each end for this class and dt.
size_t CfcPadSamples(int cfc, double dt);

// Filters x[0..n) in place, phaseless (forward then backward). scratch is
// resized to n + 2 pad (no allocation once its capacity suffices), so a
// caller filtering many channels reuses one buffer. Throws
// std::invalid_argument for an unknown class, dt <= 0 or a sample rate at or
// below 4.155 CFC (the message gives the rate needed).
void FilterCfcInPlace(double* x, size_t n, double dt, int cfc,
                      std::vector<double>& scratch);
std::vector<double> FilterCfc(const std::vector<double>& x, double dt, int cfc);

}  // namespace openkrash
