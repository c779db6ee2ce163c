// Tests of the reference motion synthesis (paper sec. 2).
#include "acsroute/guidance/guidance.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "acsroute/math/angles.hpp"
#include "range_boundaries.hpp"

namespace acsroute {
namespace {

/// The paper's sec. 4 set-up as in scenarios/paper-l1000.json (built here without the loader so
/// this module's tests stand alone).
struct PaperSetup {
  EarthModel earth;
  Orbit orbit = Orbit::Circular(3.986004418e14, 7.0e6, 90 * kRadPerDeg, 180 * kRadPerDeg,
                                117.75 * kRadPerDeg);
  Camera camera;  // f = 6 m, V = 0.05 m/s
  PaperRoute route;
  ReferenceOptions options;
  explicit PaperSetup(double l = 1000)
      : route(Ellipsoid::Krasovsky1940(), 0.05, 100, l,
              PaperRoute::ParameterAtLatitude(100, 60 * kRadPerDeg), 0.031) {
    earth.ellipsoid = Ellipsoid::Krasovsky1940();
    options.duration = 300;
    options.min_sin_zeta = 0.5;
  }
  ReferenceGenerator gen() const { return ReferenceGenerator(earth, orbit, camera, route); }
};

/// The equator of a sphere of radius r, p the longitude [rad]; derivatives in closed form.
class EquatorRoute final : public Route {
 public:
  EquatorRoute(double radius, double p0, double p1) : r_(radius), p0_(p0), p1_(p1) {}
  RouteJet Evaluate(double p) const override {
    const double c = std::cos(p), s = std::sin(p);
    RouteJet j;
    j.c[0] = r_ * Eigen::Vector3d(c, s, 0);
    j.c[1] = r_ * Eigen::Vector3d(-s, c, 0);
    j.c[2] = r_ * Eigen::Vector3d(-c, -s, 0) / 2.0;
    j.c[3] = r_ * Eigen::Vector3d(s, -c, 0) / 6.0;
    return j;
  }
  double p_begin() const override { return p0_; }
  double p_end() const override { return p1_; }
  std::string Describe() const override { return "equator"; }

 private:
  double r_, p0_, p1_;
};

TEST(Guidance, ImageVelocityConstraintsHoldAtEverySample) {
  for (double l : {1000.0, 3000.0}) {
    PaperSetup ps(l);
    const ReferenceGenerator gen = ps.gen();
    const ReferenceTrajectory traj = SynthesizeReference(gen, ps.options);
    ASSERT_FALSE(traj.failure) << traj.failure->message;
    ASSERT_EQ(traj.samples.size(), 3001u);
    for (const ReferenceSample& s : traj.samples) {
      // Acceptance criterion of the issue: constraints (2) to 1e-9 V. By construction the
      // residual is rounding (~1e-16 V); 1e-9 leaves room for any honest evaluation order.
      ASSERT_LT(s.image_velocity_residual, 1e-9 * ps.camera.image_velocity) << "t = " << s.t;
      // R_IR orthonormal: columns built by normalisation and a cross product, rounding ~1e-16.
      ASSERT_LT((s.R_IR.transpose() * s.R_IR - Eigen::Matrix3d::Identity()).norm(), 1e-13);
      ASSERT_NEAR(s.R_IR.determinant(), 1.0, 1e-13);
    }
  }
}

TEST(Guidance, RateComponentsMatchEquation3) {
  // Eq. (3): w2 = -(Omega_E x N r_p - V_s, e3) / rho, w3 = (Omega_E x N r_p - V_s, e2)/rho + V/f:
  // an independent route to two components of the rate obtained from Poisson's equation.
  PaperSetup ps;
  const ReferenceGenerator gen = ps.gen();
  for (double t : {0.0, 77.7, 150.0, 299.0}) {
    const double p = ps.route.p_begin() + 2.3e-6 * t;  // any (t, p) on the route: eq. (3) is local
    const ReferenceSample s = gen.Evaluate(t, p);
    const Eigen::Vector3d target_I = ps.earth.R_IE(t) * s.p_EoT_E;
    const Eigen::Vector3d u = ps.earth.w_IE_I().cross(target_I) - s.v_IoS_I;
    const double w2 = -u.dot(s.R_IR.col(2)) / s.range;
    const double w3 =
        u.dot(s.R_IR.col(1)) / s.range + ps.camera.image_velocity / ps.camera.focal_length;
    // Terms are ~1e-2 rad/s computed from ~1e4 m/s / 1e6 m: rounding ~1e-17 rad/s.
    EXPECT_NEAR(s.w_IR_R.y(), w2, 1e-14);
    EXPECT_NEAR(s.w_IR_R.z(), w3, 1e-14);
  }
}

/// Central-difference errors of the rotation and rate along the synthesised trajectory.
struct FdErrors {
  double poisson = 0.0;  // max |(R(t+h) - R(t-h)) / 2h - R [w]x|
  double wdot = 0.0;     // max |(w(t+h) - w(t-h)) / 2h - wdot|
};
FdErrors FiniteDifferenceErrors(const ReferenceTrajectory& traj, int stride) {
  FdErrors e;
  const auto& s = traj.samples;
  const double h = s[stride].t - s[0].t;
  for (std::size_t i = stride; i + stride < s.size(); i += 7) {
    const Eigen::Matrix3d dR = (s[i + stride].R_IR - s[i - stride].R_IR) / (2 * h);
    const Eigen::Vector3d w = s[i].w_IR_R;
    Eigen::Matrix3d wx;
    wx << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
    // Poisson (1) for R_RI = B: B' = -[w]x B, i.e. R_IR' = R_IR [w]x.
    e.poisson = std::max(e.poisson, (dR - s[i].R_IR * wx).cwiseAbs().maxCoeff());
    const Eigen::Vector3d dw = (s[i + stride].w_IR_R - s[i - stride].w_IR_R) / (2 * h);
    e.wdot = std::max(e.wdot, (dw - s[i].wdot_IR_R).cwiseAbs().maxCoeff());
  }
  return e;
}

TEST(Guidance, PoissonEquationAndRateDerivativeAgreeWithFiniteDifferences) {
  PaperSetup ps(3000);  // the sharper route: larger derivatives, a harder test
  ps.options.duration = 120;
  const ReferenceGenerator gen = ps.gen();
  const ReferenceTrajectory traj = SynthesizeReference(gen, ps.options);
  ASSERT_FALSE(traj.failure);
  // Central differences err by h^2/6 f''' + rounding ~1e-16/h. With h = 0.2 s and 0.4 s the
  // truncation term dominates, so halving h must divide the error by ~4 (second order); a wrong
  // w (not the derivative of R) would leave an h-independent error instead.
  const FdErrors e1 = FiniteDifferenceErrors(traj, 2);  // h = 0.2 s
  const FdErrors e2 = FiniteDifferenceErrors(traj, 4);  // h = 0.4 s
  EXPECT_GT(e2.poisson / e1.poisson, 3.5);
  EXPECT_LT(e2.poisson / e1.poisson, 4.5);
  EXPECT_GT(e2.wdot / e1.wdot, 3.5);
  EXPECT_LT(e2.wdot / e1.wdot, 4.5);
  // Size: |R'''| <~ |w|^3 + 3|w||w'| + |w''| with |w| <= 0.06 rad/s, |w'| <= 3e-3 rad/s^2 and
  // |w''| <~ |w'| * 0.06 s^-1 on this route: <~ 1e-3 s^-3, so h^2/6 * 1e-3 ~ 7e-6 at h = 0.2 s.
  EXPECT_LT(e1.poisson, 1e-5);
  EXPECT_LT(e1.wdot, 1e-5);
}

TEST(Guidance, NadirTrackingOnNonRotatingSphereRotatesAtOrbitalRate) {
  // Non-rotating spherical Earth, polar circular orbit over the meridian route lambda = 0
  // (alpha = 0), V chosen so the target moves at the nadir point's ground speed n R: the target
  // stays at nadir and R rotates with the orbital frame, w_IR_R = (0, 0, -n) (e3 = -orbit
  // normal, see the derivation in docs/reference-motion.md), dw/dt = 0.
  EarthModel earth;
  earth.ellipsoid = {6371e3, 0.0};
  earth.rotation_rate = 0.0;
  const double r = 7.0e6, R = earth.ellipsoid.a;
  const Orbit orbit =
      Orbit::Circular(earth.mu, r, 90 * kRadPerDeg, 180 * kRadPerDeg, 120 * kRadPerDeg);
  const double n = orbit.mean_motion();
  Camera camera;
  camera.image_velocity = camera.focal_length * n * R / (r - R);
  const double k = 100;
  const PaperRoute route(earth.ellipsoid, 0.0, k, 1000,
                         PaperRoute::ParameterAtLatitude(k, 60 * kRadPerDeg),
                         PaperRoute::ParameterAtLatitude(k, 0.0));
  ReferenceOptions o;
  o.duration = 200;
  const ReferenceGenerator gen(earth, orbit, camera, route);
  const ReferenceTrajectory traj = SynthesizeReference(gen, o);
  ASSERT_FALSE(traj.failure) << traj.failure->message;
  for (const ReferenceSample& s : traj.samples) {
    // p(t) is linear here, which RK4 integrates exactly: only rounding remains, amplified by the
    // ratio of coordinates (7e6 m) to the range (6e5 m): ~1e-15 relative.
    EXPECT_NEAR(s.w_IR_R.x(), 0.0, 1e-12 * n);
    EXPECT_NEAR(s.w_IR_R.y(), 0.0, 1e-12 * n);
    EXPECT_NEAR(s.w_IR_R.z(), -n, 1e-12 * n);
    EXPECT_LT(s.wdot_IR_R.norm(), 1e-12 * n * n);
    EXPECT_LT(s.off_nadir, 1e-9);
    EXPECT_NEAR(s.range, r - R, 1e-6);
    EXPECT_NEAR(s.p_dot, n / k, 1e-12 * n / k);
  }
  // Route length = ground speed n R times the span; Simpson-free RK4 quadrature of a constant.
  EXPECT_NEAR(traj.route_length, n * R * 200, 1e-6);
}

TEST(Guidance, RungeKuttaIsFourthOrderInTheRouteParameter) {
  PaperSetup ps(3000);
  ps.options.duration = 100;
  ps.options.sample_interval = 1.0;
  auto end_p = [&](double step) {
    ReferenceOptions o = ps.options;
    o.step = step;
    const ReferenceGenerator gen = ps.gen();
    return SynthesizeReference(gen, o).samples.back().p;
  };
  const double p1 = end_p(1.0), p2 = end_p(0.5), p3 = end_p(0.25);
  // Error ~ C h^4: successive differences shrink by 2^4 = 16 (13..19 allows the next term).
  const double ratio = (p1 - p2) / (p2 - p3);
  EXPECT_GT(ratio, 13.0);
  EXPECT_LT(ratio, 19.0);
}

TEST(Guidance, DenseOutputMatchesDirectSamples) {
  PaperSetup ps(3000);
  ps.options.duration = 60;
  ps.options.sample_interval = 1.0;
  ps.options.step = 0.05;
  const ReferenceGenerator gen = ps.gen();
  const ReferenceTrajectory coarse = SynthesizeReference(gen, ps.options);
  ReferenceOptions fine_o = ps.options;
  fine_o.sample_interval = 0.05;
  const ReferenceTrajectory fine = SynthesizeReference(gen, fine_o);
  ASSERT_FALSE(coarse.failure);
  ASSERT_FALSE(fine.failure);
  // Same RK4 steps in both runs, so nodes coincide; between nodes the quintic Hermite
  // interpolant errs by O(h^6 p^(6)) ~ (0.05 s)^6 * |p'| / T^5 with T ~ 10 s: ~1e-13 of p'.
  double worst = 0.0;
  for (std::size_t i = 1; i + 1 < fine.samples.size(); i += 3) {
    const double tm = fine.samples[i].t + 0.025;  // mid-step
    const double pm_coarse = coarse.PAt(tm);
    const double pm_fine = fine.PAt(tm);
    worst = std::max(worst, std::abs(pm_coarse - pm_fine));
    EXPECT_NEAR(coarse.PAt(fine.samples[i].t), fine.samples[i].p, 1e-15);
  }
  EXPECT_LT(worst, 1e-15);
  EXPECT_THROW(coarse.PAt(1e6), std::out_of_range);
}

TEST(Guidance, ReportsOffNadirAboveLimitWithTimeAndParameter) {
  PaperSetup ps;
  ps.options.max_off_nadir = 20 * kRadPerDeg;  // the start looks ~29 deg forward
  const ReferenceGenerator gen = ps.gen();
  const ReferenceTrajectory traj = SynthesizeReference(gen, ps.options);
  ASSERT_TRUE(traj.failure);
  EXPECT_EQ(traj.failure->kind, GeometryFailureKind::kOffNadirAboveLimit);
  EXPECT_EQ(traj.failure->t, 0.0);
  EXPECT_DOUBLE_EQ(traj.failure->p, ps.route.p_begin());
  EXPECT_TRUE(traj.samples.empty());
  EXPECT_NE(traj.failure->message.find("above the limit 20.000 deg at t = 0.000 s"),
            std::string::npos)
      << traj.failure->message;
}

TEST(Guidance, ReportsOffNadirLaterInTheSpan) {
  PaperSetup ps;
  ps.options.max_off_nadir = 32 * kRadPerDeg;  // passes at the start (29.4 deg), fails near the end
  const ReferenceGenerator gen = ps.gen();
  const ReferenceTrajectory traj = SynthesizeReference(gen, ps.options);
  ASSERT_TRUE(traj.failure);
  EXPECT_EQ(traj.failure->kind, GeometryFailureKind::kOffNadirAboveLimit);
  EXPECT_GT(traj.failure->t, 200.0);
  ASSERT_FALSE(traj.samples.empty());
  // The samples stop right before the failure.
  EXPECT_NEAR(traj.samples.back().t, traj.failure->t - ps.options.sample_interval, 1e-9);
  EXPECT_LE(traj.samples.back().off_nadir, 32 * kRadPerDeg);
  EXPECT_GT(traj.failure->value, 32 * kRadPerDeg);
}

TEST(Guidance, ReportsSinZetaBelowLimit) {
  PaperSetup ps;
  ps.options.min_sin_zeta = 0.99;  // sin(zeta) is 0.969 at the start
  const ReferenceGenerator gen = ps.gen();
  const ReferenceTrajectory traj = SynthesizeReference(gen, ps.options);
  ASSERT_TRUE(traj.failure);
  EXPECT_EQ(traj.failure->kind, GeometryFailureKind::kSinZetaBelowLimit);
  EXPECT_LT(traj.failure->value, 0.99);
  EXPECT_NE(traj.failure->message.find("below the limit 0.990000"), std::string::npos);
}

TEST(Guidance, ReportsTargetBelowHorizon) {
  PaperSetup ps;
  // Satellite on the far side of the Earth (argument of latitude + 180 deg).
  ps.orbit = Orbit::Circular(ps.earth.mu, 7.0e6, 90 * kRadPerDeg, 180 * kRadPerDeg,
                             (117.75 + 180) * kRadPerDeg);
  const ReferenceGenerator gen = ps.gen();
  const ReferenceTrajectory traj = SynthesizeReference(gen, ps.options);
  ASSERT_TRUE(traj.failure);
  EXPECT_EQ(traj.failure->kind, GeometryFailureKind::kNotVisible);
  EXPECT_LT(traj.failure->value, 0.0);
  EXPECT_NE(traj.failure->message.find("below the satellite's horizon at t = 0.000 s"),
            std::string::npos);
}

TEST(Guidance, ReportsDegenerateTangentWithoutNaN) {
  // Satellite on the route's tangent line: equatorial orbit through (R, d, 0), target at (R, 0, 0),
  // tangent +y: the boresight is along the route, (N tau, e2) = 0.
  EarthModel earth;
  earth.ellipsoid = {6371e3, 0.0};
  earth.rotation_rate = 0.0;
  const double R = earth.ellipsoid.a, d = 6.0e5;
  const Orbit orbit = Orbit::Circular(earth.mu, std::hypot(R, d), 0.0, 0.0, std::atan2(d, R));
  Camera camera;
  const EquatorRoute route(R, 0.0, 0.5);
  ReferenceOptions o;
  o.duration = 10;
  const ReferenceGenerator gen(earth, orbit, camera, route);
  const ReferenceSample s = gen.Evaluate(0.0, 0.0);
  EXPECT_LT(s.sin_zeta, 1e-12);
  EXPECT_FALSE(std::isnan(s.off_nadir));
  const ReferenceTrajectory traj = SynthesizeReference(gen, o);
  ASSERT_TRUE(traj.failure);
  EXPECT_EQ(traj.failure->kind, GeometryFailureKind::kDegenerateTangent);
  EXPECT_EQ(traj.failure->t, 0.0);
}

TEST(Guidance, ReportsRouteEndedBeforeDuration) {
  PaperSetup ps;
  ps.route = PaperRoute(Ellipsoid::Krasovsky1940(), 0.05, 100, 1000,
                        PaperRoute::ParameterAtLatitude(100, 60 * kRadPerDeg),
                        PaperRoute::ParameterAtLatitude(100, 58 * kRadPerDeg));
  const ReferenceGenerator gen = ps.gen();
  const ReferenceTrajectory traj = SynthesizeReference(gen, ps.options);
  ASSERT_TRUE(traj.failure);
  EXPECT_EQ(traj.failure->kind, GeometryFailureKind::kRouteEnded);
  EXPECT_GT(traj.failure->t, 0.0);
  EXPECT_LT(traj.failure->t, 300.0);
  EXPECT_LE(traj.samples.back().p, ps.route.p_end());
}

TEST(Guidance, WithoutDurationStopsAtRouteEnd) {
  PaperSetup ps;
  ps.route = PaperRoute(Ellipsoid::Krasovsky1940(), 0.05, 100, 1000,
                        PaperRoute::ParameterAtLatitude(100, 60 * kRadPerDeg),
                        PaperRoute::ParameterAtLatitude(100, 58 * kRadPerDeg));
  ps.options.duration = NAN;
  const ReferenceGenerator gen = ps.gen();
  const ReferenceTrajectory traj = SynthesizeReference(gen, ps.options);
  EXPECT_FALSE(traj.failure);
  ASSERT_FALSE(traj.samples.empty());
  EXPECT_LE(traj.samples.back().p, ps.route.p_end());
  // The next sample would be past the end: p' * dt beyond it.
  EXPECT_GT(traj.samples.back().p + traj.samples.back().p_dot * ps.options.sample_interval * 1.01,
            ps.route.p_end());
}

TEST(Guidance, OptionsValidationNamesTheKey) {
  ReferenceOptions o;
  o.step = 0.5;
  o.sample_interval = 0.1;
  try {
    o.Validate();
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "imaging.step_s = 0.5: expected a number > 0 and <= sample_interval_s = 0.1");
  }
  o = ReferenceOptions{};
  o.max_off_nadir = 95 * kRadPerDeg;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(Guidance, LoaderAndValidateRejectTheSameBoundaryValues) {
  using O = ReferenceOptions;
  const std::string dir = std::string(ACSROUTE_SOURCE_DIR) + "/tests/data/scenario";
  test_support::ExpectLoaderAndValidateAgree<O>(
      ReadJsonFile(dir + "/paper.json"), dir,
      {{"imaging", "start_s", O::kStartRange, [](O& o, double v) { o.t_start = v; }},
       {"imaging", "duration_s", O::kDurationRange, [](O& o, double v) { o.duration = v; }},
       // The loader's default step is min(0.1 s, sample_interval_s).
       {"imaging", "sample_interval_s", O::kSampleIntervalRange,
        [](O& o, double v) {
          o.sample_interval = v;
          o.step = std::min(o.step, v);
        }},
       {"imaging", "step_s", O::kStepRange, [](O& o, double v) { o.step = v; }},
       {"limits", "max_off_nadir_deg", O::kMaxOffNadirDegRange,
        [](O& o, double v) { o.max_off_nadir = v * kPi / 180; }},
       {"limits", "min_sin_zeta", O::kMinSinZetaRange,
        [](O& o, double v) { o.min_sin_zeta = v; }}});
}

TEST(Guidance, TheSpanEndIsAlwaysASample) {
  // 300 s is no multiple of 7 s: the grid 0, 7, ..., 294 and then the end at 300.
  PaperSetup ps;
  ps.options.sample_interval = 7;
  const ReferenceGenerator gen = ps.gen();
  const ReferenceTrajectory traj = SynthesizeReference(gen, ps.options);
  ASSERT_FALSE(traj.failure);
  ASSERT_EQ(traj.samples.size(), 44u);
  EXPECT_EQ(traj.samples[42].t, 294.0);
  EXPECT_EQ(traj.samples.back().t, 300.0);
  // A sample interval above the span (1e300 used to simulate 0 s of 300): t = 0 and the end,
  // integrated in steps of 0.1 s, the same steps as the 0.1 s grid; p agrees with that grid's
  // last sample to rounding (3000 RK4 steps of 1e-16 relative each, far below 1e-12).
  ps.options.sample_interval = 1e300;
  const ReferenceTrajectory two = SynthesizeReference(gen, ps.options);
  ASSERT_EQ(two.samples.size(), 2u);
  EXPECT_EQ(two.samples.back().t, 300.0);
  EXPECT_EQ(two.nodes.size(), 3001u);
  ps.options.sample_interval = 0.1;
  const ReferenceTrajectory fine = SynthesizeReference(gen, ps.options);
  ASSERT_EQ(fine.samples.back().t, 300.0);
  EXPECT_NEAR(two.samples.back().p, fine.samples.back().p, 1e-12 * fine.samples.back().p);
  EXPECT_NEAR(Summarize(two).route_length, Summarize(fine).route_length, 1e-6);
}

TEST(Guidance, WorkIsEstimatedAndRefusedBeforeAnyAllocation) {
  PaperSetup ps;
  const ReferenceGenerator gen = ps.gen();
  ps.options.duration = 1e20;  // used to be a float-to-long overflow, then vector::reserve
  try {
    SynthesizeReference(gen, ps.options);
    FAIL() << "expected a WorkLimitError";
  } catch (const WorkLimitError& e) {
    EXPECT_STREQ(e.what(),
                 "the reference would take 1e+21 samples (imaging.duration_s 1e+20 / "
                 "imaging.sample_interval_s 0.1); the limit is 1e+06 "
                 "(limits.max_reference_samples): raise imaging.sample_interval_s, shorten the "
                 "span or raise the limit");
  }
  ps.options.duration = 300;
  ps.options.sample_interval = 1e-300;
  ps.options.step = 1e-300;
  EXPECT_THROW(SynthesizeReference(gen, ps.options), WorkLimitError);
  // The estimate is exact: 300 s at 0.1 s is 3001 samples and 3000 steps.
  ps.options.sample_interval = ps.options.step = 0.1;
  const ReferenceOptions::Size z = ps.options.EstimateSize(gen.orbit().period());
  EXPECT_EQ(z.samples, 3001);
  EXPECT_EQ(z.steps, 3000);
  ps.options.work.max_reference_samples = 3000;
  EXPECT_THROW(SynthesizeReference(gen, ps.options), WorkLimitError);
  ps.options.work.max_reference_samples = 3001;
  EXPECT_EQ(SynthesizeReference(gen, ps.options).samples.size(), 3001u);
}

}  // namespace
}  // namespace acsroute
