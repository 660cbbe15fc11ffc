#pragma once
// A static friction curve fitted to (speed, torque) samples by least squares (Ceres): the
// model-based baseline of the benchmark, after Bittencourt et al. (2011), who monitor the
// parameters of such a curve identified at constant speeds. The samples should be ones where the
// torque is friction plus a load that repeats from execution to execution (near-constant speed,
// small acceleration, the same path); which ones is the caller's choice.

#include <Eigen/Core>
#include <string>

namespace repmon::monitor {

/// tau(v) = offset + sign(v) (coulomb + stribeck exp(-(v / stribeck_speed)^2)) + viscous v.
struct StaticFrictionCurve {
  double offset = 0.0;          ///< a load the samples share [N m]
  double coulomb = 0.0;         ///< [N m]
  double stribeck = 0.0;        ///< extra friction at low speed [N m]
  double stribeck_speed = 1.0;  ///< [rad/s], > 0
  double viscous = 0.0;         ///< [N m s/rad]

  double operator()(double speed) const;
  /// (offset, coulomb, stribeck, stribeck_speed, viscous), the detector's feature vector.
  Eigen::VectorXd Parameters() const;
};

struct FrictionFitOptions {
  /// The Stribeck speed the fit starts from, as a share of the largest |speed| of the samples
  /// (the other parameters start from the linear least-squares fit at that Stribeck speed).
  double initial_stribeck_share = 0.1;
  int max_iterations = 50;

  bool IsValid(std::string* why) const;
};

/// At least 10 finite samples, with positive and negative speeds (otherwise offset and Coulomb
/// friction cannot be told apart); InputError otherwise.
StaticFrictionCurve FitStaticFriction(const Eigen::Ref<const Eigen::VectorXd>& speed,
                                      const Eigen::Ref<const Eigen::VectorXd>& torque,
                                      const FrictionFitOptions& options = {});

}  // namespace repmon::monitor
