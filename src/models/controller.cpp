#include "acsroute/models/controller.hpp"

namespace acsroute {

void ControllerOptions::Validate() const {
  CheckInRange("control.k_a_Nm", k_a, kGainRange);
  CheckInRange("control.k_omega_Nms", k_omega, kGainRange);
  CheckInRange("control.rate_Hz", rate, kRateRange);
}

}  // namespace acsroute
