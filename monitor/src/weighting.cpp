#include "repmon/monitor/weighting.hpp"

#include "repmon/error.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace repmon::monitor {
namespace {

// Golden-section maximisation of a unimodal function on [lo, hi].
template <typename F>
double Maximise(F f, double lo, double hi) {
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = lo;
  double b = hi;
  double c = b - ratio * (b - a);
  double d = a + ratio * (b - a);
  for (int i = 0; i < 200 && b - a > 1e-12 * (1.0 + std::abs(b)); ++i) {
    if (f(c) > f(d)) {
      b = d;
    } else {
      a = c;
    }
    c = b - ratio * (b - a);
    d = a + ratio * (b - a);
  }
  return 0.5 * (a + b);
}

template <typename F>
double Bisect(F f, double lo, double hi) {  // f(lo), f(hi) of opposite signs
  const bool lo_negative = f(lo) < 0.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * (1.0 + std::abs(hi)); ++i) {
    const double mid = 0.5 * (lo + hi);
    if ((f(mid) < 0.0) == lo_negative) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double SechTanhWeighting::operator()(double speed) const {
  return amplitude * std::tanh(alpha * speed) / std::cosh(beta * speed);
}

Eigen::VectorXd SechTanhWeighting::operator()(
    const Eigen::Ref<const Eigen::VectorXd>& speeds) const {
  return speeds.unaryExpr([this](double v) { return (*this)(v); });
}

bool SechTanhWeighting::IsValid(std::string* why) const {
  if (!(std::isfinite(alpha) && alpha > 0.0 && std::isfinite(beta) && beta > 0.0 &&
        std::isfinite(amplitude) && amplitude != 0.0)) {
    if (why != nullptr) *why = "sech-tanh weighting needs alpha > 0, beta > 0 and amplitude != 0";
    return false;
  }
  return true;
}

double SechTanhWeighting::PeakSpeed() const {
  std::string why;
  if (!IsValid(&why)) throw InputError(why);
  // tanh(a v) sech(b v) rises from 0 and decays like exp(-b v): its peak lies below 20/b.
  const double sign = amplitude > 0.0 ? 1.0 : -1.0;
  return Maximise([&](double v) { return sign * (*this)(v); }, 0.0, 20.0 / beta);
}

std::pair<double, double> SechTanhWeighting::HalfMaximumBand() const {
  const double peak_speed = PeakSpeed();
  const double half = 0.5 * std::abs((*this)(peak_speed));
  auto excess = [&](double v) { return std::abs((*this)(v)) - half; };
  double far = 2.0 * peak_speed + 1.0 / beta;
  while (excess(far) > 0.0) far *= 2.0;
  return {Bisect(excess, 0.0, peak_speed), Bisect(excess, peak_speed, far)};
}

SechTanhWeighting ParseSechTanh(std::string_view text) {
  const std::string_view name = "sech-tanh";
  if (text.substr(0, name.size()) != name) {
    throw InputError(
        "expected sech-tanh or sech-tanh:ALPHA,BETA, found '" + std::string(text) + "'",
        ErrorPlace::Parameter("weighting"));
  }
  SechTanhWeighting weighting;
  if (text.size() == name.size()) return weighting;
  auto fail = [&]() {
    return InputError(
        "expected sech-tanh:ALPHA,BETA with positive numbers, found '" + std::string(text) + "'",
        ErrorPlace::Parameter("weighting"));
  };
  if (text[name.size()] != ':') throw fail();
  const std::string_view rest = text.substr(name.size() + 1);
  const auto comma = rest.find(',');
  if (comma == std::string_view::npos) throw fail();
  auto parse = [&](std::string_view part) {
    double value = 0.0;
    auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (ec != std::errc() || end != part.data() + part.size()) throw fail();
    return value;
  };
  weighting.alpha = parse(rest.substr(0, comma));
  weighting.beta = parse(rest.substr(comma + 1));
  if (!weighting.IsValid(nullptr)) throw fail();
  return weighting;
}

Eigen::VectorXd ApplyWeighting(const Eigen::Ref<const Eigen::VectorXd>& samples,
                               const Eigen::Ref<const Eigen::VectorXd>& weighting) {
  if (samples.size() != weighting.size()) {
    throw InputError("weighting: expected " + std::to_string(samples.size()) + " weights, got " +
                     std::to_string(weighting.size()));
  }
  return samples.cwiseProduct(weighting);
}

}  // namespace repmon::monitor
