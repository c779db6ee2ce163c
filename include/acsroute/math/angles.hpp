#pragma once
/// @file angles.hpp
/// The one place for pi and the degree conversions (SI radians inside; degrees only at the user
/// boundary, keys ending in _deg). Named by direction so that a factor cannot be misread:
/// x_deg * kRadPerDeg is radians, x_rad * kDegPerRad is degrees. Layer: math.

#include <numbers>

#include "acsroute/math/angles.hpp"

namespace acsroute {

inline constexpr double kPi =
    std::numbers::pi;  ///< the same double as M_PI (POSIX, not standard C++)
inline constexpr double kRadPerDeg = kPi / 180.0;  ///< [rad/deg]
inline constexpr double kDegPerRad = 180.0 / kPi;  ///< [deg/rad]

}  // namespace acsroute
