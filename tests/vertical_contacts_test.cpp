// The vertical fast path of the 1-DoF contacts (dynamics.cpp,
// HasVerticalContacts) against the general 3-D geometry it replaces:
// EvaluateContacts on the unpacked state, field by field, in double and in
// the Dual numbers of the sensitivities and the guards' rates.
#include <gtest/gtest.h>

#include <random>

#include "model/system/dynamics.h"
#include "model/system/guards.h"
#include "test_support.h"

namespace dribble {
namespace {

// The fast path writes the same sums with the zero terms of the nominal
// rotation left out; adding an exact zero changes nothing, so the two
// agree to the last bit but for the order of a few products (K d d / 2).
constexpr double kTol = 1e-14;

void ExpectNear(double a, double b, const char* what) {
  EXPECT_NEAR(a, b, kTol * std::max(1.0, std::abs(b))) << what;
}
template <int N>
void ExpectNear(const Dual<N>& a, const Dual<N>& b, const char* what) {
  ExpectNear(a.v, b.v, what);
  for (int k = 0; k < N; ++k) ExpectNear(a.d[k], b.d[k], what);
}
template <class T, int M>
void ExpectNear(const Eigen::Matrix<T, M, 1>& a, const Eigen::Matrix<T, M, 1>& b,
                const char* what) {
  for (int i = 0; i < M; ++i) ExpectNear(a[i], b[i], what);
}

template <class T>
void ExpectSameContacts(const ContactState<T>& fast, const ContactState<T>& general) {
#define DRIBBLE_EXPECT_FIELD(field) ExpectNear(fast.field, general.field, #field)
  DRIBBLE_EXPECT_FIELD(floor_penetration);
  DRIBBLE_EXPECT_FIELD(floor_penetration_rate);
  DRIBBLE_EXPECT_FIELD(floor_normal_force);
  DRIBBLE_EXPECT_FIELD(floor_tangential_force);
  DRIBBLE_EXPECT_FIELD(floor_bristle_rate);
  DRIBBLE_EXPECT_FIELD(ball_in_hand);
  DRIBBLE_EXPECT_FIELD(arc_length);
  DRIBBLE_EXPECT_FIELD(arc_length_rate);
  DRIBBLE_EXPECT_FIELD(deflection);
  DRIBBLE_EXPECT_FIELD(deflection_rate);
  DRIBBLE_EXPECT_FIELD(finger_stiffness);
  DRIBBLE_EXPECT_FIELD(finger_normal_force);
  DRIBBLE_EXPECT_FIELD(finger_force);
  DRIBBLE_EXPECT_FIELD(finger_normal_world);
  DRIBBLE_EXPECT_FIELD(finger_tangential_force);
  DRIBBLE_EXPECT_FIELD(finger_bristle_rate);
  DRIBBLE_EXPECT_FIELD(hand_power);
  DRIBBLE_EXPECT_FIELD(floor_damping_power);
  DRIBBLE_EXPECT_FIELD(finger_damping_power);
  DRIBBLE_EXPECT_FIELD(floor_friction_power);
  DRIBBLE_EXPECT_FIELD(finger_friction_power);
  DRIBBLE_EXPECT_FIELD(finger_nonconservative_power);
  DRIBBLE_EXPECT_FIELD(finger_elastic_energy);
  DRIBBLE_EXPECT_FIELD(floor_elastic_energy);
#undef DRIBBLE_EXPECT_FIELD
}

// 1-DoF models the fast path serves: the paper's, one with foam damping, a
// Hertzian floor, the slope force and a ball of finite stiffness, and a CSV
// hand that also slides sideways (a(t) varies).
std::vector<ModelParams> VerticalModels() {
  ModelParams damped = testing::PaperModel(1);
  damped.finger.damping = 150.0;
  damped.finger.slope_force = true;
  damped.finger.ball_stiffness = 2.0e4;
  damped.floor.contact.exponent = 1.5;
  return {testing::PaperModel(1), damped, testing::TipExitModel()};
}

TEST(VerticalContacts, ServeOnlyTheOneDofIdealHandOfFixedOrientation) {
  for (const ModelParams& p : VerticalModels()) {
    EXPECT_TRUE(HasVerticalContacts(DribbleModel(p, Eigen::Vector3d(0, 0, 0))));
  }
  ModelParams impedance = testing::PaperModel(1);
  impedance.hand.model = HandModelType::kImpedance;
  EXPECT_FALSE(HasVerticalContacts(DribbleModel(impedance, Eigen::Vector3d(0, 0, 0))));
  EXPECT_FALSE(HasVerticalContacts(DribbleModel(testing::PaperModel(3), Eigen::Vector3d(0, 0, 0))));
}

TEST(VerticalContacts, AgreeWithTheGeneralGeometryInEveryFieldAndDerivative) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> height(0.05, 0.9), speed(-6.0, 6.0), time(0.0, 0.45);
  for (const ModelParams& p : VerticalModels()) {
    const DribbleModel model(p, Eigen::Vector3d(0.0, 0.001, 0.0));
    for (int trial = 0; trial < 50; ++trial) {
      const double t = time(rng);
      const double x[2] = {height(rng), speed(rng)};
      for (const ContactMode mode : {ContactMode{false, false}, ContactMode{true, false},
                                     ContactMode{false, true}, ContactMode{true, true}}) {
        ExpectSameContacts(ContactsAt(model, mode, t, x),
                           EvaluateContacts(model, mode, Unpack(model, t, x)));
        // The sensitivities' directions on the state, and the guards' rate in time.
        using D = SmallAutoDiff;
        const D td(t);
        const D xd[2] = {D(x[0], D::Derivatives(1.0, 0.3, 0.0)),
                         D(x[1], D::Derivatives(-0.2, 1.0, 0.0))};
        ExpectSameContacts(ContactsAt(model, mode, td, xd),
                           EvaluateContacts(model, mode, Unpack(model, td, xd)));
        using R = Dual<1>;
        const R tr(t, R::Derivatives::Constant(1.0));
        const R xr[2] = {R(x[0], R::Derivatives::Constant(x[1])),
                         R(x[1], R::Derivatives::Constant(-9.81))};
        ExpectSameContacts(ContactsAt(model, mode, tr, xr),
                           EvaluateContacts(model, mode, Unpack(model, tr, xr)));
      }
    }
  }
}

TEST(VerticalContacts, GiveTheGeneralRightHandSide) {
  // The fast EvaluateDynamics against the general one's formula: the
  // acceleration from the contacts of the general path.
  const DribbleModel model(VerticalModels()[1], Eigen::Vector3d(0, 0, 0));
  const ModelParams& p = model.params();
  for (const ContactMode mode : {ContactMode{false, false}, ContactMode{true, true}}) {
    const double t = 0.3, x[2] = {0.11, -1.2};
    double xdot[2];
    EvaluateDynamics(model, mode, t, x, xdot);
    const ContactState<double> c = EvaluateContacts(model, mode, Unpack(model, t, x));
    EXPECT_EQ(xdot[0], x[1]);
    ExpectNear(
        xdot[1],
        (c.finger_force.z() + c.floor_tangential_force.z() + c.floor_normal_force) / p.ball.mass -
            p.gravity,
        "vz'");
  }
}

}  // namespace
}  // namespace dribble
