#include "repmon/monitor/friction_fit.hpp"

#include <ceres/ceres.h>

#include <Eigen/QR>
#include <cmath>

#include "repmon/error.hpp"

namespace repmon::monitor {
namespace {

/// The fewest samples a fit takes (twice its five parameters).
constexpr Eigen::Index kMinFrictionSamples = 10;

template <typename T>
T Sign(double v) {
  return T(v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0));
}

/// All samples' residuals in one block: parameters (offset, coulomb, stribeck, stribeck_speed,
/// viscous).
struct FrictionResiduals {
  const Eigen::VectorXd* speed;
  const Eigen::VectorXd* torque;

  template <typename T>
  bool operator()(const T* const p, T* residual) const {
    using std::exp;
    for (Eigen::Index k = 0; k < speed->size(); ++k) {
      const double v = (*speed)(k);
      const T ratio = T(v) / p[3];
      const T model = p[0] + Sign<T>(v) * (p[1] + p[2] * exp(-ratio * ratio)) + p[4] * T(v);
      residual[k] = model - T((*torque)(k));
    }
    return true;
  }
};

/// The linear least-squares fit of offset, Coulomb, Stribeck and viscous terms at a fixed
/// Stribeck speed: the starting point of the full fit.
StaticFrictionCurve LinearFit(const Eigen::VectorXd& speed, const Eigen::VectorXd& torque,
                              double stribeck_speed) {
  Eigen::MatrixXd a(speed.size(), 4);
  for (Eigen::Index k = 0; k < speed.size(); ++k) {
    const double v = speed(k);
    const double sign = Sign<double>(v);
    a.row(k) << 1.0, sign, sign * std::exp(-(v / stribeck_speed) * (v / stribeck_speed)), v;
  }
  const Eigen::Vector4d x = a.colPivHouseholderQr().solve(torque);
  return {x(0), x(1), x(2), stribeck_speed, x(3)};
}

}  // namespace

double StaticFrictionCurve::operator()(double speed) const {
  const double ratio = speed / stribeck_speed;
  return offset + Sign<double>(speed) * (coulomb + stribeck * std::exp(-ratio * ratio)) +
         viscous * speed;
}

Eigen::VectorXd StaticFrictionCurve::Parameters() const {
  Eigen::VectorXd p(5);
  p << offset, coulomb, stribeck, stribeck_speed, viscous;
  return p;
}

bool FrictionFitOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (!(initial_stribeck_share > 0.0 && initial_stribeck_share <= 1.0)) {
    return fail("friction fit: the initial Stribeck share must lie in (0, 1]");
  }
  if (max_iterations < 1) return fail("friction fit: max_iterations must be >= 1");
  return true;
}

StaticFrictionCurve FitStaticFriction(const Eigen::Ref<const Eigen::VectorXd>& speed_in,
                                      const Eigen::Ref<const Eigen::VectorXd>& torque_in,
                                      const FrictionFitOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  if (speed_in.size() != torque_in.size()) {
    throw InputError("friction fit: expected as many torques as speeds");
  }
  if (speed_in.size() < kMinFrictionSamples || !speed_in.allFinite() || !torque_in.allFinite()) {
    throw InputError("friction fit: expected at least " + std::to_string(kMinFrictionSamples) +
                     " finite samples, got " + std::to_string(speed_in.size()));
  }
  if (!(speed_in.maxCoeff() > 0.0 && speed_in.minCoeff() < 0.0)) {
    throw InputError(
        "friction fit: needs samples at positive and at negative speeds (otherwise the load "
        "and the Coulomb friction cannot be told apart)");
  }
  const Eigen::VectorXd speed = speed_in, torque = torque_in;
  const double largest = speed.cwiseAbs().maxCoeff();
  const StaticFrictionCurve start =
      LinearFit(speed, torque, options.initial_stribeck_share * largest);
  Eigen::VectorXd p = start.Parameters();
  ceres::Problem problem;
  auto* cost = new ceres::AutoDiffCostFunction<FrictionResiduals, ceres::DYNAMIC, 5>(
      new FrictionResiduals{&speed, &torque}, static_cast<int>(speed.size()));
  problem.AddResidualBlock(cost, nullptr, p.data());
  // The Stribeck speed stays within the samples' speeds: beyond them it is not identified.
  problem.SetParameterLowerBound(p.data(), 3, 1e-3 * largest);
  problem.SetParameterUpperBound(p.data(), 3, largest);
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = 1;  // results must not depend on the machine
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  return {p(0), p(1), p(2), p(3), p(4)};
}

}  // namespace repmon::monitor
