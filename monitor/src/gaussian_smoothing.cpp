#include "gaussian_smoothing.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <unsupported/Eigen/FFT>
#include <vector>

namespace repmon::monitor::detail {
namespace {

// Convolution of `signal` with a Gaussian of `sigma` grid steps, by FFT. The transform of a
// sampled Gaussian is, by Poisson summation, sigma sqrt(2 pi) exp(-sigma^2 w^2 / 2) up to aliasing
// terms of relative size exp(-2 pi^2 sigma^2): below 1e-17 for sigma >= 1.5, where this path is
// taken. So only the signal needs a transform. The transform is periodic with the FFT length P:
// outputs i and inputs j both lie in [0, n), so with P >= n + reach the circular distance between
// them, min(|i - j|, P - |i - j|), is |i - j| wherever the kernel is not below
// exp(-reach^2 / (2 sigma^2)) of its peak: zero padding on one side suffices, but it must cover
// the kernel's whole reach even when that exceeds the signal.
// The smallest even length >= n whose only prime factors are 2, 3 and 5: kissfft handles those
// radices directly, and such lengths sit far closer to n than the next power of two.
Eigen::Index FftLength(Eigen::Index n) {
  for (Eigen::Index m = std::max<Eigen::Index>(2, n + (n % 2));; m += 2) {
    Eigen::Index r = m;
    for (Eigen::Index p : {2, 3, 5}) {
      while (r % p == 0) r /= p;
    }
    if (r == 1) return m;
  }
}

Eigen::VectorXd ConvolveGaussianFft(const Eigen::VectorXd& signal, double sigma,
                                    Eigen::Index reach) {
  const Eigen::Index padded = FftLength(signal.size() + reach);
  // One FFT object per thread keeps its twiddle tables across calls; it holds no results.
  thread_local Eigen::FFT<double> fft;
  thread_local std::vector<double> buffer;
  thread_local std::vector<std::complex<double>> spectrum;
  buffer.assign(static_cast<std::size_t>(padded), 0.0);
  std::copy(signal.data(), signal.data() + signal.size(), buffer.begin());
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  fft.SetFlag(Eigen::FFT<double>::Unscaled);  // the 1/P of the inverse goes into `gain`
  fft.fwd(spectrum, buffer);
  const double two_pi_over_p = 2.0 * std::numbers::pi / static_cast<double>(padded);
  const double gain = sigma * std::sqrt(2.0 * std::numbers::pi) / static_cast<double>(padded);
  // exp(-a k^2) by the recurrence e(k+1) = e(k) r(k), r(k+1) = r(k) exp(-2a): two products per
  // frequency instead of an exponential; the relative error grows like k * 1e-16.
  const double a = 0.5 * sigma * sigma * two_pi_over_p * two_pi_over_p;
  const double ratio_step = std::exp(-2.0 * a);
  double factor = gain;
  double ratio = std::exp(-a);
  // Past the point where the factor drops below 1e-300 of the gain every product would be
  // subnormal or zero (and subnormal arithmetic is slow): those frequencies are set to zero.
  const double negligible = 1e-300 * gain;
  std::size_t k = 0;
  for (; k < spectrum.size() && factor >= negligible; ++k) {
    spectrum[k] *= factor;
    factor *= ratio;
    ratio *= ratio_step;
  }
  std::fill(spectrum.begin() + static_cast<std::ptrdiff_t>(k), spectrum.end(),
            std::complex<double>(0.0, 0.0));
  fft.inv(buffer, spectrum);
  Eigen::VectorXd result(signal.size());
  std::copy(buffer.begin(), buffer.begin() + signal.size(), result.data());
  return result;
}

Eigen::VectorXd ConvolveDirect(const Eigen::VectorXd& signal, const Eigen::VectorXd& kernel) {
  const Eigen::Index taps = (kernel.size() - 1) / 2;
  const Eigen::Index n = signal.size();
  Eigen::VectorXd result = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = signal(i);
    if (s == 0.0) continue;
    const Eigen::Index lo = std::max<Eigen::Index>(0, i - taps);
    const Eigen::Index hi = std::min<Eigen::Index>(n - 1, i + taps);
    result.segment(lo, hi - lo + 1) += s * kernel.segment(lo - i + taps, hi - lo + 1);
  }
  return result;
}

}  // namespace

Extension ExtensionFor(SampleRange range, const Grid& grid, double bandwidth, double cutoff) {
  const double step = grid.Step();
  Extension e;
  e.margin = static_cast<Eigen::Index>(std::ceil(cutoff * bandwidth / step));
  e.below = std::clamp<Eigen::Index>(
      static_cast<Eigen::Index>(std::ceil((grid.lower - range.lo) / step)), 0, e.margin);
  e.above = std::clamp<Eigen::Index>(
      static_cast<Eigen::Index>(std::ceil((range.hi - grid.upper) / step)), 0, e.margin);
  return e;
}

Eigen::VectorXd SmoothBinned(const Eigen::VectorXd& counts, const Extension& extension,
                             const Grid& grid, double bandwidth) {
  const Eigen::Index size = counts.size();
  // The direct sum needs no kernel taps beyond the signal's span; the FFT's padding must cover
  // the kernel's whole reach (see ConvolveGaussianFft).
  const Eigen::Index taps = std::min<Eigen::Index>(extension.margin, size - 1);
  const double sigma = bandwidth / grid.Step();  // kernel width in grid steps
  // Direct convolution costs size * (2 taps + 1) multiply-adds; the FFT path two real transforms
  // of P points, about 5 P log2 P. Narrow kernels (sigma < 1.5) always go direct.
  const Eigen::Index padded = FftLength(size + extension.margin);
  const double direct_cost = static_cast<double>(size) * static_cast<double>(2 * taps + 1);
  const double fft_cost =
      5.0 * static_cast<double>(padded) * std::log2(static_cast<double>(padded));
  Eigen::VectorXd smoothed;
  if (sigma >= 1.5 && fft_cost < direct_cost) {
    smoothed = ConvolveGaussianFft(counts, sigma, extension.margin);
  } else {
    Eigen::VectorXd kernel(2 * taps + 1);
    for (Eigen::Index k = -taps; k <= taps; ++k) {
      const double u = static_cast<double>(k) / sigma;
      kernel(k + taps) = std::exp(-0.5 * u * u);
    }
    smoothed = ConvolveDirect(counts, kernel);
  }
  return smoothed.segment(extension.below, grid.size);
}

}  // namespace repmon::monitor::detail
