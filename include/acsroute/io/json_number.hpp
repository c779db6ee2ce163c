#pragma once
/// @file json_number.hpp
/// JSON numbers that are never NaN or infinite in the output (io layer, used by every writer).
#include <Eigen/Dense>
#include <cmath>
#include <nlohmann/json.hpp>

namespace acsroute::detail {

/// A finite number as JSON, anything else as null (JSON has no NaN or infinity).
inline nlohmann::json JsonNumber(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}
/// A vector (3 body axes, or one entry per wheel) as a JSON array of JsonNumber.
template <class Derived>
nlohmann::json JsonVector(const Eigen::MatrixBase<Derived>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(JsonNumber(v[i]));
  return a;
}

}  // namespace acsroute::detail
