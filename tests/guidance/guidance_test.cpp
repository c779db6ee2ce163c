// Tests of the reference motion synthesis (paper sec. 2).
#include "acsroute/guidance/guidance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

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

/// Points of a route about `spacing` [m] apart along it from p0 back `lead` metres and forward
/// to the first point at or past p1 plus `lead` metres, with a waypoint exactly at p0, as
/// geodetic lat/lon; `i0` is that waypoint's index and `p_knot` the chord-length parameter of
/// each waypoint (SplineRoute's knots: cumulative chords on the ellipsoid).
struct SampledRoute {
  std::vector<LatLon> w;
  std::vector<double> p_knot;
  std::size_t i0 = 0;
  std::size_t i1 = 0;  // first waypoint at or past p1
};
SampledRoute SampleRoute(const Ellipsoid& ell, const Route& route, double p0, double p1,
                         double spacing, double lead) {
  std::vector<double> ps;
  for (double p = p0, s = 0; s < lead - 1e-9; s += spacing) {
    p -= spacing / route.Tangent(p).norm();
    ps.insert(ps.begin(), p);
  }
  SampledRoute r;
  r.i0 = ps.size();
  double p = p0;
  ps.push_back(p);
  while (p < p1) ps.push_back(p += spacing / route.Tangent(p).norm());
  r.i1 = ps.size() - 1;
  for (double s = 0; s < lead - 1e-9; s += spacing)
    ps.push_back(p += spacing / route.Tangent(p).norm());
  Eigen::Vector3d prev = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const Geodetic g = CartesianToGeodetic(ell, route.Evaluate(ps[i]).value());
    r.w.push_back({g.lat, g.lon});
    const Eigen::Vector3d y = GeodeticToCartesian(ell, {g.lat, g.lon, 0.0});
    r.p_knot.push_back(i == 0 ? 0.0 : r.p_knot.back() + (y - prev).norm());
    prev = y;
  }
  return r;
}

/// Largest relative differences of w_IR_R and d/dt w_IR_R between two references on the same
/// time grid: max over samples of |w_b - w_a| / |w_a| (and the same for the derivative), with
/// the time where each occurs.
struct ReferenceDifference {
  double w = 0.0, wdot = 0.0, t_w = 0.0, t_wdot = 0.0;
  double min_wdot = INFINITY;  // [rad/s^2] smallest |wdot_a| (the relative measure's scale)
};
ReferenceDifference CompareReferences(const ReferenceTrajectory& a, const ReferenceTrajectory& b) {
  ReferenceDifference d;
  EXPECT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < std::min(a.samples.size(), b.samples.size()); ++i) {
    const ReferenceSample &x = a.samples[i], &y = b.samples[i];
    EXPECT_EQ(x.t, y.t);
    const double ew = (y.w_IR_R - x.w_IR_R).norm() / x.w_IR_R.norm();
    const double ed = (y.wdot_IR_R - x.wdot_IR_R).norm() / x.wdot_IR_R.norm();
    if (ew > d.w) d.w = ew, d.t_w = x.t;
    if (ed > d.wdot) d.wdot = ed, d.t_wdot = x.t;
    d.min_wdot = std::min(d.min_wdot, x.wdot_IR_R.norm());
  }
  return d;
}

TEST(Guidance, SplineThroughPaperRoutePointsGivesThePaperReference) {
  // Issue 14's acceptance test. The paper scenario (scenarios/paper-l1000.json: l = 1000, 300 s
  // from 60 deg N, limits as there) with the analytic route (13), and with a quintic spline
  // through points of that route 500 m apart: the reference rate w_IR_R and its derivative must
  // agree to 1 % over the whole imaged span, ends included. The reference is
  // parameter-independent (the p-equation absorbs the parameter), so both are compared at the
  // same times; the spline's imaged start is the same ground point (a waypoint at the paper's
  // p_begin, reached through AlongRouteSpan).
  //
  // Error budget of the spline (interior): its third derivative errs by O(h^3) relative to the
  // route's scale, (500 m / 640 km)^3 ~ 1e-9 (the feature scale 1 / l of (13) in p is 640 km of
  // ground), far below 1 %; what can remain is the end condition: natural ends put the third
  // derivative to zero where the curve's is ~ 1 / (640 km)^2, an O(1) error of wdot at the
  // start whatever the spacing.
  PaperSetup ps(1000);
  ps.options.min_sin_zeta = std::sqrt(3.0) / 2;  // the scenario's limit
  const ReferenceTrajectory paper = SynthesizeReference(ps.gen(), ps.options);
  ASSERT_FALSE(paper.failure) << paper.failure->message;
  const Ellipsoid ell = ps.earth.ellipsoid;
  const double p0 = ps.route.p_begin(), p1 = paper.samples.back().p;

  struct Case {
    const char* name;
    double lead;  // [m] lead-in and lead-out beyond the imaged span
    SplineEnds ends;
    double max_error;  // bound on both relative differences
  };
  for (const Case& c : {Case{"lead-in, not-a-knot", 20e3, SplineEnds::kNotAKnot, 0.01},
                        Case{"no lead-in, not-a-knot", 0.0, SplineEnds::kNotAKnot, 0.01},
                        Case{"lead-in, natural", 20e3, SplineEnds::kNatural, 0.01},
                        Case{"no lead-in, natural", 0.0, SplineEnds::kNatural, INFINITY}}) {
    const SampledRoute sr = SampleRoute(ell, ps.route, p0, p1, 500.0, c.lead);
    SplineRouteOptions o;
    o.ends = c.ends;
    const SplineRoute whole(ell, sr.w, o);
    // The imaged span: from the waypoint at p0 to the first waypoint past p1 (the lead-out
    // beyond it).
    o.span = AlongRouteSpan::Metres(whole.DistanceAtParameter(sr.p_knot[sr.i0]),
                                    whole.DistanceAtParameter(sr.p_knot[sr.i1]));
    const SplineRoute spline(ell, sr.w, o);
    // Same ground point at the start: the knot of the waypoint at p0, to the 1 mm of
    // Route::Length (|dp_EoT/dp| ~ 1: ~1 mm on the ground).
    EXPECT_NEAR(spline.p_begin(), sr.p_knot[sr.i0], 1e-2) << c.name;
    EXPECT_LE((spline.Evaluate(spline.p_begin()).value() - ps.route.Evaluate(p0).value()).norm(),
              1e-2)
        << c.name;
    const ReferenceTrajectory ref =
        SynthesizeReference(ReferenceGenerator(ps.earth, ps.orbit, ps.camera, spline), ps.options);
    ASSERT_FALSE(ref.failure) << c.name << ": " << ref.failure->message;
    const ReferenceDifference d = CompareReferences(paper, ref);
    std::printf(
        "%-24s %zu points: max |dw|/|w| %.3g at t = %.1f s, max |dwdot|/|wdot| %.3g at "
        "t = %.1f s (min |wdot| %.3g rad/s^2)\n",
        c.name, sr.w.size(), d.w, d.t_w, d.wdot, d.t_wdot, d.min_wdot);
    EXPECT_LT(d.w, c.max_error) << c.name;
    EXPECT_LT(d.wdot, c.max_error) << c.name;
    if (c.ends == SplineEnds::kNatural && c.lead == 0.0) {
      // The finding: natural ends make wdot wrong at the start by several per cent.
      EXPECT_GT(d.wdot, 0.05) << c.name;
      EXPECT_LT(d.t_wdot, 1.0) << c.name;
    }
  }
}

TEST(Guidance, SmoothingRoundedWaypointsRestoresTheReferenceAcceleration) {
  // Issue 14's complaint: interpolated digitising noise becomes curvature, and the angular
  // acceleration (the feed-forward torque J dw/dt) explodes. Points of the paper route 5 km
  // apart rounded to 0.01 deg (a 1.1 km quantum): the interpolant's reference has a largest
  // |d/dt w_IR_R| many times the analytic route's; the smoothing spline at the rounding's own
  // tolerance (CoordinatePrecisionTolerance) brings it back to the analytic one's order.
  PaperSetup ps(1000);  // min_sin_zeta 0.5: the interpolant's wiggles turn the tangent
  const ReferenceTrajectory paper = SynthesizeReference(ps.gen(), ps.options);
  ASSERT_FALSE(paper.failure) << paper.failure->message;
  const Ellipsoid ell = ps.earth.ellipsoid;
  SampledRoute sr =
      SampleRoute(ell, ps.route, ps.route.p_begin(), paper.samples.back().p, 5e3, 20e3);
  for (LatLon& x : sr.w) {
    x.lat = std::round(x.lat * kDegPerRad * 100) / 100 * kRadPerDeg;
    x.lon = std::round(x.lon * kDegPerRad * 100) / 100 * kRadPerDeg;
  }
  auto max_wdot = [&](const Route& route) {
    const ReferenceTrajectory t =
        SynthesizeReference(ReferenceGenerator(ps.earth, ps.orbit, ps.camera, route), ps.options);
    EXPECT_FALSE(t.failure) << route.Describe() << ": " << (t.failure ? t.failure->message : "");
    double m = 0.0;
    for (const ReferenceSample& s : t.samples) m = std::max(m, s.wdot_IR_R.norm());
    return m;
  };
  SplineRouteOptions o;
  // The imaged span starts at the (rounded) waypoint nearest the paper's start, after 20 km of
  // lead-in, measured along the interpolant; on the smoothing spline the same distance lands
  // within about the tolerance of it (no matter here: only the peak is compared).
  o.span = AlongRouteSpan::Metres(SplineRoute(ell, sr.w).DistanceAtParameter(sr.p_knot[sr.i0]),
                                  AlongRouteSpan::kCurveEnd);
  const SplineRoute interp(ell, sr.w, o);
  o.tolerance_m = CoordinatePrecisionTolerance(ell, 2, sr.w);
  const SplineRoute smooth(ell, sr.w, o);
  const double a_paper = [&] {
    double m = 0.0;
    for (const ReferenceSample& s : paper.samples) m = std::max(m, s.wdot_IR_R.norm());
    return m;
  }();
  const double a_interp = max_wdot(interp), a_smooth = max_wdot(smooth);
  std::printf(
      "max |d/dt w_IR_R| [rad/s^2]: analytic %.4g, interpolant of 0.01-deg points %.4g, "
      "smoothing spline (tol %.4g m, max deviation %.4g m at waypoint %zu) %.4g\n",
      a_paper, a_interp, smooth.fit().tolerance_m, smooth.fit().max_deviation_m,
      smooth.fit().max_deviation_index, a_smooth);
  // Measured: 5.44e-5 (analytic), 1.75 (interpolant: 3e4 times), 4.79e-5 (smoothing).
  EXPECT_GT(a_interp, 1e3 * a_paper);
  EXPECT_LT(a_smooth, 1.5 * a_paper);
  EXPECT_GT(a_smooth, 0.5 * a_paper);
}

}  // namespace
}  // namespace acsroute
