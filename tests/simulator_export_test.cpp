// The exported simulator models (docs/simulator_export.md) in the
// simulators' own parsers: MuJoCo loads the MJCF and its chain deflects by
// F a^3 / (3 E I) under a static force at the contact site and rings at the
// Euler-Bernoulli f1; urdfdom parses the URDF with the joints, springs,
// dampers and masses of the chain.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <vector>

#include <Eigen/Dense>

#include "cli/simulator_writers.h"
#include "model/physics/pseudo_rigid_body_chain.h"
#include "result_fixtures.h"
#include "tolerances.h"

namespace dribble {
namespace {

// The tolerances (18, item 5). The chain itself is exact in static
// stiffness (to round-off) and within 0.07 % of f1 at the default 10 links
// (docs/simulator_export.md), so they bound what the simulator adds:
// geometric nonlinearity, its integrator and the period measurement.
constexpr double kStaticTolerance = 0.02;
constexpr double kFrequencyTolerance = 0.05;
constexpr int kDefaultLinks = 10;
// 1 N bends the default strip by 0.13 mm at a = 0.15 m (d/a ~ 1e-3): the
// chain's joint angles are <= 1e-3 rad, so the small-angle theory it is held
// to holds to ~1e-6.
constexpr double kForce = 1.0;

FingerPart PartOf(const FingerParams& finger) {
  PeriodMetrics metrics;
  metrics.peak_hand_force = 161.0;  // the default study's orbit (README)
  return MakeFingerPart(finger, metrics);
}

FingerParams DampedFinger() {
  FingerParams finger;
  finger.damping = 200.0;  // [N s/m^2], a foam-covered strip
  return finger;
}

// Loads `xml` in MuJoCo, through a file as a user would.
mjModel* LoadMjcf(const std::string& xml) {
  const std::string path = testing::FreshDir("simulator_export") + "/finger.xml";
  std::ofstream(path) << xml;
  char error[1000] = "";
  mjModel* model = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  EXPECT_NE(model, nullptr) << error;
  return model;
}

// qfrc_passive + J_contact^T F at the current qpos: zero at equilibrium.
Eigen::VectorXd Residual(const mjModel* m, mjData* d, int site, double force) {
  mj_forward(m, d);
  std::vector<mjtNum> jacp(3 * static_cast<std::size_t>(m->nv));
  mj_jacSite(m, d, jacp.data(), nullptr, site);
  Eigen::VectorXd r(m->nv);
  for (int i = 0; i < m->nv; ++i) r(i) = d->qfrc_passive[i] + jacp[2 * m->nv + i] * force;
  return r;
}

// The static equilibrium under `force` along +z at the contact site, by
// Newton on MuJoCo's own passive forces and Jacobian (finite differences).
void SolveStatic(const mjModel* m, mjData* d, int site, double force) {
  for (int iteration = 0; iteration < 20; ++iteration) {
    const Eigen::VectorXd r = Residual(m, d, site, force);
    if (r.norm() < 1e-10 * force) return;
    Eigen::MatrixXd jac(m->nv, m->nv);
    for (int j = 0; j < m->nv; ++j) {
      const double step = 1e-7;
      d->qpos[j] += step;
      jac.col(j) = (Residual(m, d, site, force) - r) / step;
      d->qpos[j] -= step;
    }
    const Eigen::VectorXd dq = jac.partialPivLu().solve(-r);
    for (int j = 0; j < m->nv; ++j) d->qpos[j] += dq(j);
  }
  ADD_FAILURE() << "no static equilibrium in 20 Newton steps";
}

// The mean period of the contact site's z between upward zero crossings
// about `rest`, linearly interpolated, over six `expected` periods.
double RingingPeriod(const mjModel* m, mjData* d, int site, double rest, double expected) {
  std::vector<double> crossings;
  double previous = d->site_xpos[3 * site + 2] - rest;
  while (d->time < 6.0 * expected) {
    mj_step(m, d);
    const double z = d->site_xpos[3 * site + 2] - rest;
    if (previous < 0.0 && z >= 0.0) {
      crossings.push_back(d->time - m->opt.timestep * z / (z - previous));
    }
    previous = z;
  }
  if (crossings.size() < 2) return NAN;
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

struct Loaded {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  int contact = -1;
  ~Loaded() {
    if (d != nullptr) mj_deleteData(d);
    if (m != nullptr) mj_deleteModel(m);
  }
};

void Load(const FingerParams& finger, Loaded* sim, PseudoRigidBodyChain* chain) {
  const FingerPart part = PartOf(finger);
  *chain = MakePseudoRigidBodyChain(finger, kDefaultLinks, part.deflection_at_peak_force);
  sim->m = LoadMjcf(PartToMjcf(part, *chain));
  ASSERT_NE(sim->m, nullptr);
  sim->m->opt.gravity[2] = 0.0;
  sim->m->opt.disableflags |= mjDSBL_CONTACT;
  sim->d = mj_makeData(sim->m);
  sim->contact = mj_name2id(sim->m, mjOBJ_SITE, "contact");
  ASSERT_GE(sim->contact, 0);
  ASSERT_GE(mj_name2id(sim->m, mjOBJ_SITE, "mount"), 0);
  ASSERT_EQ(sim->m->nv, kDefaultLinks);
  mj_forward(sim->m, sim->d);
}

TEST(SimulatorExport, MujocoDeflectsByFACubedOverThreeEIAtTheContactSite) {
  Loaded sim;
  PseudoRigidBodyChain chain;
  ASSERT_NO_FATAL_FAILURE(Load(FingerParams{}, &sim, &chain));
  const double rest = sim.d->site_xpos[3 * sim.contact + 2];
  EXPECT_NEAR(sim.d->site_xpos[3 * sim.contact], chain.contact_position, testing::kRoundOff);
  SolveStatic(sim.m, sim.d, sim.contact, kForce);
  const double deflection = sim.d->site_xpos[3 * sim.contact + 2] - rest;
  const double a = chain.contact_position;
  const double expected = kForce * a * a * a / (3.0 * chain.flexural_rigidity);
  std::cout << "MuJoCo static deflection " << deflection << " m, Euler-Bernoulli " << expected
            << " m, error " << 100.0 * (deflection / expected - 1.0) << " %\n";
  EXPECT_NEAR(deflection / expected, 1.0, kStaticTolerance);
}

TEST(SimulatorExport, MujocoRingsAtTheEulerBernoulliFirstFrequency) {
  Loaded sim;
  PseudoRigidBodyChain chain;
  ASSERT_NO_FATAL_FAILURE(Load(FingerParams{}, &sim, &chain));
  const double rest = sim.d->site_xpos[3 * sim.contact + 2];
  // Released from the static shape under a contact force, the chain rings
  // mostly in its first mode; undamped, integrated by RK4 at a tenth of the
  // highest period (the file's own step).
  SolveStatic(sim.m, sim.d, sim.contact, kForce);
  for (int i = 0; i < sim.m->nv; ++i) sim.m->dof_damping[i] = 0.0;
  sim.m->opt.integrator = mjINT_RK4;
  FingerParams f;
  const double f1 = FirstNaturalFrequency(f);
  const double measured = 1.0 / RingingPeriod(sim.m, sim.d, sim.contact, rest, 1.0 / f1);
  std::cout << "MuJoCo first frequency " << measured << " Hz, chain " << chain.first_frequency
            << " Hz, Euler-Bernoulli " << f1 << " Hz, error " << 100.0 * (measured / f1 - 1.0)
            << " %\n";
  EXPECT_NEAR(measured / f1, 1.0, kFrequencyTolerance);
}

// <gazebo reference="joint_i"><springStiffness>k</springStiffness>: the
// springs, which urdfdom does not read (URDF has no spring element).
std::vector<double> GazeboSprings(const std::string& urdf) {
  const std::regex spring(
      "<gazebo reference=\"joint_[0-9]+\">\\s*<springStiffness>([^<]+)</springStiffness>");
  std::vector<double> k;
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), spring);
       it != std::sregex_iterator(); ++it) {
    k.push_back(std::stod((*it)[1].str()));
  }
  return k;
}

TEST(SimulatorExport, UrdfdomParsesTheChainsJointsDampersAndMasses) {
  const FingerParams finger = DampedFinger();
  const FingerPart part = PartOf(finger);
  const PseudoRigidBodyChain chain =
      MakePseudoRigidBodyChain(finger, kDefaultLinks, part.deflection_at_peak_force);
  const std::string text = PartToUrdf(part, chain);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  ASSERT_TRUE(model) << text;
  EXPECT_EQ(model->getRoot()->name, "mount");
  ASSERT_NE(model->getLink("contact"), nullptr);
  int revolute = 0, fixed = 0;
  for (const auto& [name, joint] : model->joints_) {
    if (joint->type == urdf::Joint::FIXED) ++fixed;
    if (joint->type != urdf::Joint::REVOLUTE) continue;
    ++revolute;
    const ChainJoint& j = chain.joints[std::stoul(name.substr(6)) - 1];
    ASSERT_TRUE(joint->dynamics);
    EXPECT_EQ(joint->dynamics->damping, j.damping) << name;
    EXPECT_GT(j.damping, 0.0);
    EXPECT_EQ(joint->limits->upper, j.angle_limit) << name;
    EXPECT_EQ(joint->limits->effort, chain.effort_limit) << name;
  }
  EXPECT_EQ(revolute, kDefaultLinks);
  EXPECT_EQ(fixed, 2);  // mount -> link_0 and the contact frame
  double mass = 0.0;
  for (const auto& [name, link] : model->links_) {
    if (link->inertial) mass += link->inertial->mass;
  }
  // The links partition the strip; kRoundOff is a few round-offs of the sum.
  EXPECT_NEAR(mass / (finger.material.density * finger.width * finger.thickness * finger.length),
              1.0, testing::kRoundOff);
  const std::vector<double> springs = GazeboSprings(text);
  ASSERT_EQ(springs.size(), chain.joints.size());
  for (std::size_t i = 0; i < springs.size(); ++i) {
    EXPECT_EQ(springs[i], chain.joints[i].stiffness) << i;
  }
}

}  // namespace
}  // namespace dribble
