#include "acsroute/models/controller.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace acsroute {

void ControllerOptions::Validate() const {
  if (!(std::isfinite(k_a) && k_a > 0))
    throw std::invalid_argument(fmt::format("control.k_a_Nm = {}: must be > 0", k_a));
  if (!(std::isfinite(k_omega) && k_omega > 0))
    throw std::invalid_argument(fmt::format("control.k_omega_Nms = {}: must be > 0", k_omega));
  if (!(std::isfinite(rate) && rate >= 0))
    throw std::invalid_argument(fmt::format("control.rate_Hz = {}: must be >= 0", rate));
}

}  // namespace acsroute
