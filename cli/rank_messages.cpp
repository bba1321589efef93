#include "cli/rank_messages.h"

#include <stdexcept>

#include "cli/byte_codec.h"

namespace dribble {

namespace {

// Every field of PeriodMetrics, in declaration order (a field added there
// must be added here and below, or ranks > 1 would report it as default).
void Write(ByteWriter& w, const PeriodMetrics& m) {
  w.Int(m.index);
  w.Double(m.t_start);
  w.Double(m.t_end);
  w.Doubles(m.state_start);
  w.Bool(m.mode_start.floor);
  w.Bool(m.mode_start.finger);
  for (double v : {m.ball_height_start, m.ball_velocity_start, m.contact_time_hand,
                   m.contact_time_floor}) {
    w.Double(v);
  }
  w.Int(m.hand_contacts);
  w.Int(m.floor_contacts);
  for (double v : {m.peak_power, m.min_power, m.energy_per_cycle, m.peak_finger_energy,
                   m.peak_hand_force, m.peak_floor_force, m.apex_height, m.peak_deflection,
                   m.deflection_ratio, m.max_stress, m.stress_safety_factor,
                   m.floor_damping_loss, m.finger_damping_loss, m.friction_work}) {
    w.Double(v);
  }
  w.Bool(m.linear_theory_exceeded);
}

PeriodMetrics ReadMetrics(ByteReader& r) {
  PeriodMetrics m;
  m.index = static_cast<int>(r.Int());
  m.t_start = r.Double();
  m.t_end = r.Double();
  m.state_start = r.Doubles();
  m.mode_start.floor = r.Bool();
  m.mode_start.finger = r.Bool();
  for (double* v : {&m.ball_height_start, &m.ball_velocity_start, &m.contact_time_hand,
                    &m.contact_time_floor}) {
    *v = r.Double();
  }
  m.hand_contacts = static_cast<int>(r.Int());
  m.floor_contacts = static_cast<int>(r.Int());
  for (double* v : {&m.peak_power, &m.min_power, &m.energy_per_cycle, &m.peak_finger_energy,
                    &m.peak_hand_force, &m.peak_floor_force, &m.apex_height, &m.peak_deflection,
                    &m.deflection_ratio, &m.max_stress, &m.stress_safety_factor,
                    &m.floor_damping_loss, &m.finger_damping_loss, &m.friction_work}) {
    *v = r.Double();
  }
  m.linear_theory_exceeded = r.Bool();
  return m;
}

void Write(ByteWriter& w, const SweepPoint& p) {
  w.Double(p.first);
  w.Double(p.second);
  w.Int(p.first_index);
  w.Int(p.second_index);
  w.Int(static_cast<int>(p.status));
  w.String(p.message);
  w.Doubles(p.fixed_point);
  w.Int(static_cast<std::int64_t>(p.multipliers.size()));
  for (const auto& m : p.multipliers) w.Complex(m);
  w.Int(p.neutral_count);
  w.Double(p.spectral_radius);
  w.Bool(p.stable);
  w.Int(p.newton_iterations);
  Write(w, p.metrics);
}

SweepPoint ReadPoint(ByteReader& r) {
  SweepPoint p;
  p.first = r.Double();
  p.second = r.Double();
  p.first_index = static_cast<int>(r.Int());
  p.second_index = static_cast<int>(r.Int());
  p.status = static_cast<OrbitStatus>(r.Int());
  p.message = r.String();
  const std::vector<double> fixed_point = r.Doubles();
  p.fixed_point = Eigen::Map<const Eigen::VectorXd>(fixed_point.data(),
                                                    static_cast<Eigen::Index>(fixed_point.size()));
  const std::int64_t multipliers = r.Int();
  for (std::int64_t k = 0; k < multipliers; ++k) p.multipliers.push_back(r.Complex());
  p.neutral_count = static_cast<int>(r.Int());
  p.spectral_radius = r.Double();
  p.stable = r.Bool();
  p.newton_iterations = static_cast<int>(r.Int());
  p.metrics = ReadMetrics(r);
  return p;
}

void Write(ByteWriter& w, const DesignEvaluation& e) {
  w.String(e.outcome);
  w.String(e.message);
  w.Int(static_cast<std::int64_t>(e.metrics.size()));
  for (const auto& [name, value] : e.metrics) {
    w.String(name);
    w.Double(value);
  }
}

DesignEvaluation ReadEvaluation(ByteReader& r) {
  DesignEvaluation e;
  e.outcome = r.String();
  e.message = r.String();
  const std::int64_t n = r.Int();
  for (std::int64_t k = 0; k < n; ++k) {
    std::string name = r.String();
    e.metrics.emplace_back(std::move(name), r.Double());
  }
  return e;
}

void Write(ByteWriter& w, const OptimizationResult& o) {
  w.String(o.termination);
  w.String(o.message);
  w.Bool(o.feasible);
  w.Int(static_cast<std::int64_t>(o.names.size()));
  for (const auto& n : o.names) w.String(n);
  w.Doubles(o.design);
  Write(w, o.evaluation);
  w.Double(o.objective);
  w.Int(static_cast<std::int64_t>(o.constraints.size()));
  for (const ConstraintReport& c : o.constraints) {
    w.String(c.label);
    w.String(c.metric);
    w.Double(c.value);
    w.Double(c.bound);
    w.Double(c.g);
    w.Bool(c.active);
    w.Bool(c.satisfied);
  }
  w.Int(o.evaluations);
  w.Int(o.replayed);
  w.Int(o.failed);
  w.Bool(o.interrupted);
  w.Double(o.wall_time_s);
  w.String(o.backend);
}

OptimizationResult ReadOptimization(ByteReader& r) {
  OptimizationResult o;
  o.termination = r.String();
  o.message = r.String();
  o.feasible = r.Bool();
  const std::int64_t names = r.Int();
  for (std::int64_t k = 0; k < names; ++k) o.names.push_back(r.String());
  o.design = r.Doubles();
  o.evaluation = ReadEvaluation(r);
  o.objective = r.Double();
  const std::int64_t constraints = r.Int();
  for (std::int64_t k = 0; k < constraints; ++k) {
    ConstraintReport c;
    c.label = r.String();
    c.metric = r.String();
    c.value = r.Double();
    c.bound = r.Double();
    c.g = r.Double();
    c.active = r.Bool();
    c.satisfied = r.Bool();
    o.constraints.push_back(std::move(c));
  }
  o.evaluations = static_cast<long>(r.Int());
  o.replayed = static_cast<long>(r.Int());
  o.failed = static_cast<long>(r.Int());
  o.interrupted = r.Bool();
  o.wall_time_s = r.Double();
  o.backend = r.String();
  return o;
}

}  // namespace

std::string EncodeSweepShare(const SweepResult& share, const SweepOptions& options) {
  ByteWriter w;
  w.Int(share.points_done);
  w.Bool(share.interrupted);
  std::int64_t owned = 0;
  for (std::size_t i = 0; i < share.points.size(); ++i) owned += SweepPointOwned(options, i);
  w.Int(owned);
  for (std::size_t i = 0; i < share.points.size(); ++i) {
    if (!SweepPointOwned(options, i)) continue;
    w.Int(static_cast<std::int64_t>(i));
    Write(w, share.points[i]);
  }
  return w.bytes();
}

void MergeSweepShare(const std::string& bytes, SweepResult* merged) {
  ByteReader r(bytes);
  merged->points_done += static_cast<int>(r.Int());
  merged->interrupted = r.Bool() || merged->interrupted;
  const std::int64_t n = r.Int();
  for (std::int64_t k = 0; k < n; ++k) {
    const std::int64_t index = r.Int();
    if (index < 0 || static_cast<std::size_t>(index) >= merged->points.size()) {
      throw std::runtime_error("a rank sent sweep point " + std::to_string(index) +
                               " outside the grid");
    }
    merged->points[static_cast<std::size_t>(index)] = ReadPoint(r);
  }
  if (!r.done()) throw std::runtime_error("trailing bytes in a rank's sweep share");
}

std::string EncodeOptimizationRuns(const IndexedRuns& runs) {
  ByteWriter w;
  w.Int(static_cast<std::int64_t>(runs.size()));
  for (const auto& [run, result] : runs) {
    w.Int(run);
    Write(w, result);
  }
  return w.bytes();
}

IndexedRuns DecodeOptimizationRuns(const std::string& bytes) {
  ByteReader r(bytes);
  IndexedRuns runs;
  const std::int64_t n = r.Int();
  for (std::int64_t k = 0; k < n; ++k) {
    const int run = static_cast<int>(r.Int());
    runs.emplace_back(run, ReadOptimization(r));
  }
  if (!r.done()) throw std::runtime_error("trailing bytes in a rank's optimisation runs");
  return runs;
}

}  // namespace dribble
