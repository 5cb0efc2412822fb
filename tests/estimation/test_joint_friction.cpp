// Joint friction identification (estimation/joint_friction_estimator.hpp):
// a floating robot in free fall (every leg "in swing", no contact), driven
// by random smooth joint torques, integrated by forward dynamics with four
// sub-steps per 2 ms tick, with a plant friction the model does not have
// (different per joint). The estimator recovers each joint's damping and
// Coulomb friction, and the error of the model's rotor inertia when the
// plant's differs; legs marked as not sampling keep the prior; non-finite
// input leaves the estimate untouched.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "quadctl/dynamics/dynamics.hpp"
#include "quadctl/estimation/joint_friction_estimator.hpp"
#include "test_models.hpp"

using namespace quadctl;
using namespace quadctl_test;
using M4 = Model<4, 3>;

namespace {
constexpr double kDt = 0.002;
constexpr double kVc = 0.05;  // the estimator's and the plant's Coulomb tanh width

struct Run {
  M4::JointVector D_true, F_true;
  estimation::JointFrictionEstimator<M4> est;
};

// ticks of free fall with the estimator sampling the legs in `sampling`;
// the plant integrates `plant`, the estimator sees `model`'s M and h.
void simulate(const M4& plant, const M4& model, Run& r, const std::array<bool, 4>& sampling, int ticks,
              unsigned seed, const estimation::JointFrictionEstimatorConfig& c = {}, double assist = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 2.0 * M_PI);
  std::array<double, 12> ph{}, fr{};
  for (int j = 0; j < 12; ++j) {
    ph[j] = U(rng);
    fr[j] = 1.0 + 0.5 * U(rng);  // rad/s: 1-4 Hz content
  }
  Data<M4> d, dp;
  M4::ConfigVector q = neutralConfiguration(model);
  M4::TangentVector v = M4::TangentVector::Zero();
  for (int k = 0; k < ticks; ++k) {
    const double t = k * kDt;
    M4::TangentVector tau = M4::TangentVector::Zero();
    for (int j = 0; j < 12; ++j) tau[6 + j] = 4.0 * std::sin(fr[j] * t + ph[j]) + 1.5 * std::sin(3.1 * fr[j] * t);
    // Restoring term keeps the joints within +-1 rad: part of the command, known to the estimator.
    for (int j = 0; j < 12; ++j) tau[6 + j] -= 8.0 * q[7 + j];
    // A push along the motion, as friction compensation gives: it makes the
    // joint acceleration correlate with sign(qd), so an armature error
    // projects onto the Coulomb regressor.
    for (int j = 0; j < 12; ++j) tau[6 + j] += assist * std::tanh(v[6 + j] / kVc);
    const M4::JointVector tau_cmd = tau.tail<12>();
    for (int s = 0; s < 4; ++s) {
      M4::TangentVector tt = tau;
      for (int j = 0; j < 12; ++j) {
        const double qd = v[6 + j];
        tt[6 + j] -= r.D_true[j] * qd + r.F_true[j] * std::tanh(qd / kVc);
      }
      const auto a = forwardDynamics(plant, dp, q, v, tt);
      v += 0.25 * kDt * a;
      q = integrate(model, q, v, 0.25 * kDt);
    }
    computeAllTerms(model, d, q, v);
    r.est.update(c, d.M, d.h, v, tau_cmd, sampling, kDt);
  }
}
}  // namespace

TEST_CASE("joint friction estimator: recovers per-joint damping and Coulomb friction from swing legs") {
  const M4 model = makeRandomLeggedModel<4, 3>(5);
  Run r;
  for (int j = 0; j < 12; ++j) {
    r.D_true[j] = 0.5 + 0.15 * j;       // 0.5 .. 2.15 N m s/rad
    r.F_true[j] = 0.1 + 0.02 * (j % 5);  // 0.1 .. 0.18 N m
  }
  estimation::JointFrictionEstimatorConfig c;
  const M4::JointVector D0 = M4::JointVector::Constant(0.01), F0 = M4::JointVector::Constant(0.2);
  r.est.reset(c, D0, F0);
  const std::array<bool, 4> legs{true, true, true, false};  // leg 3 "in stance": never sampled
  simulate(model, model, r, legs, 2500, 3);  // 5 s
  for (int j = 0; j < 9; ++j) {
    CAPTURE(j);
    CHECK(r.est.samples(j) > 500);
    CHECK(r.est.damping()[j] == doctest::Approx(r.D_true[j]).epsilon(0.08));
    CHECK(std::abs(r.est.coulomb()[j] - r.F_true[j]) < 0.06);
  }
  for (int j = 9; j < 12; ++j) {
    CHECK(r.est.samples(j) == 0);
    CHECK(r.est.damping()[j] == D0[j]);
    CHECK(r.est.coulomb()[j] == F0[j]);
  }
  // Garbage in: no update, no NaN.
  const M4::JointVector before = r.est.damping();
  Data<M4> d;
  M4::TangentVector v = M4::TangentVector::Constant(1.0);
  computeAllTerms(model, d, neutralConfiguration(model), v);
  v[8] = std::numeric_limits<double>::quiet_NaN();
  r.est.update(c, d.M, d.h, v, M4::JointVector::Zero(), legs, kDt);
  CHECK(r.est.damping() == before);
  CHECK(r.est.damping().allFinite());
}

TEST_CASE("joint friction estimator: a wrong rotor inertia in the model is identified, not absorbed as friction") {
  // The model carries 0.01 kg m^2 of armature (what quadctl_sim sets for the
  // A1); the plant has none, or twice as much.
  M4 model = makeRandomLeggedModel<4, 3>(5);
  model.armature.setConstant(0.01);
  const std::array<bool, 4> legs{true, true, true, true};
  const M4::JointVector D0 = M4::JointVector::Constant(0.01), F0 = M4::JointVector::Constant(0.2);
#ifdef NDEBUG
  const std::array<double, 2> plant_armatures{0.0, 0.02};
#else
  const std::array<double, 1> plant_armatures{0.0};  // the sanitizer build: each run is ~20 s there
#endif
  for (const double plant_armature : plant_armatures) {
    CAPTURE(plant_armature);
    M4 plant = model;
    plant.armature.setConstant(plant_armature);
    double err3 = 0.0, err2 = 0.0;
    for (const bool identify : {true, false}) {
      estimation::JointFrictionEstimatorConfig c;
      c.identify_armature = identify;
      Run r;
      for (int j = 0; j < 12; ++j) {
        r.D_true[j] = 0.5 + 0.15 * j;
        r.F_true[j] = 0.1 + 0.02 * (j % 5);
      }
      r.est.reset(c, D0, F0, model.armature);
      simulate(plant, model, r, legs, 2500, 4, c, 1.0);
      double e = 0.0;
      for (int j = 0; j < 12; ++j) e = std::max(e, std::abs(r.est.coulomb()[j] - r.F_true[j]));
      (identify ? err3 : err2) = e;
      if (!identify) {
        CHECK(r.est.armatureError().isZero());
        continue;
      }
      for (int j = 0; j < 12; ++j) {
        CAPTURE(j);
        CHECK(r.est.damping()[j] == doctest::Approx(r.D_true[j]).epsilon(0.08));
        CHECK(std::abs(r.est.coulomb()[j] - r.F_true[j]) < 0.06);
        CHECK(std::abs(r.est.armatureError()[j] - (plant_armature - 0.01)) < 0.003);
        CHECK(r.est.armatureError()[j] >= -0.01);  // never a negative plant inertia
      }
    }
    // The 2-term fit on the same data misses the Coulomb tolerance the
    // 3-term fit meets: what dI is for.
    CHECK(err3 < 0.06);
    CHECK(err2 > 0.06);
  }
}
