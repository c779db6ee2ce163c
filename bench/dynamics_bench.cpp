// Benchmark of the plant step, the inner loop of the closed-loop simulation. Target: >= 1e6
// plant steps per second on one core.
#include <benchmark/benchmark.h>

#include "acsroute/math/integrators.hpp"
#include "acsroute/models/disturbances.hpp"
#include "acsroute/models/orbit.hpp"
#include "acsroute/models/spacecraft.hpp"
#include "acsroute/simulation/dynamics.hpp"

namespace {

using namespace acsroute;

// One RK4 step (0.1 s) of the 3-wheel plant with the motor torques held and the gravity-gradient
// torque evaluated in every stage from the orbit state at the stage time (Orbit::StateAt), then
// Unpack (renormalising the quaternion) as the simulation does after each step.
void BM_PlantRk4Step(benchmark::State& state) {
  const Spacecraft sc;
  const Eigen::Matrix3d J = sc.J_B, J_inv = J.inverse();
  const WheelAssembly& wheels = sc.wheels;
  const Orbit orbit = Orbit::Circular(3.986004418e14, 6.878e6, 1.7, 0.3, 0.0);
  PlantState x;
  x.w_IB_B = Eigen::Vector3d(1e-3, -2e-3, 1.1e-3);
  x.h = WheelVector::Constant(3, 0.01);
  WheelVector tau(3);
  tau << 1e-5, -2e-5, 3e-5;
  const double h = 0.1;
  const int n = wheels.size();
  auto f = [&](double t, const PlantVector& v) {
    const PlantState y = Unpack(v, n);
    const OrbitState s = orbit.StateAt(t);
    const Eigen::Vector3d M_gg =
        GravityGradientTorque_B(orbit.mu(), y.q_IB.conjugate() * s.p_IoS_I, J);
    return PackRates(PlantDerivative(J, J_inv, wheels.axes_B, y, tau, M_gg));
  };
  double t = 0.0;
  PlantVector v = Pack(x);
  for (auto _ : state) {
    v = Pack(Unpack(Rk4Step(f, t, v, h), n));
    t += h;
    benchmark::DoNotOptimize(v.data());
  }
  state.SetItemsProcessed(state.iterations());  // plant steps per second
}
BENCHMARK(BM_PlantRk4Step);

// The same step without the orbit and gravity gradient: the cost of the plant alone.
void BM_PlantRk4StepTorqueFree(benchmark::State& state) {
  const Spacecraft sc;
  const Eigen::Matrix3d J = sc.J_B, J_inv = J.inverse();
  const WheelAssembly& wheels = sc.wheels;
  PlantState x;
  x.w_IB_B = Eigen::Vector3d(1e-3, -2e-3, 1.1e-3);
  x.h = WheelVector::Constant(3, 0.01);
  const WheelVector tau = WheelVector::Zero(3);
  const int n = wheels.size();
  auto f = [&](double, const PlantVector& v) {
    return PackRates(
        PlantDerivative(J, J_inv, wheels.axes_B, Unpack(v, n), tau, Eigen::Vector3d::Zero()));
  };
  double t = 0.0;
  PlantVector v = Pack(x);
  for (auto _ : state) {
    v = Pack(Unpack(Rk4Step(f, t, v, 0.1), n));
    t += 0.1;
    benchmark::DoNotOptimize(v.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PlantRk4StepTorqueFree);

// Allocation of a commanded torque to a 4-wheel pyramid (done once per control step).
void BM_WheelAllocatePyramid4(benchmark::State& state) {
  const Spacecraft sc;
  const WheelAssembly wheels = WheelAssembly::Pyramid4(Wheels{}, 0.6155);
  const Eigen::Vector3d M(2e-4, -1e-4, 3e-4), w(1e-3, -2e-3, 1.1e-3);
  WheelVector h(4);
  h << 0.01, -0.02, 0.03, 0.0;
  for (auto _ : state) {
    const ActuatorOutput a = AllocateWheelTorques(wheels, M, w, h);
    benchmark::DoNotOptimize(a.applied_B.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WheelAllocatePyramid4);

}  // namespace
