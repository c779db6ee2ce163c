#pragma once
// Private helper of the io layer: JSON numbers that are never NaN or infinite in the output.
#include <Eigen/Dense>
#include <cmath>
#include <nlohmann/json.hpp>

namespace acsroute::detail {

/// A finite number as JSON, anything else as null (JSON has no NaN or infinity).
inline nlohmann::json JsonNumber(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}
/// A 3-vector as a JSON array of JsonNumber.
inline nlohmann::json JsonVector(const Eigen::Vector3d& v) {
  return {JsonNumber(v.x()), JsonNumber(v.y()), JsonNumber(v.z())};
}

}  // namespace acsroute::detail
