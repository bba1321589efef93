#include "cli/rank_messages.h"

#include <optional>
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
  w.Int(static_cast<int>(p.failure));
  w.String(p.message);
  w.Doubles(p.fixed_point);
  w.Double(p.on_orbit.time);
  w.Doubles(p.on_orbit.state);
  w.Int(static_cast<int>(p.source));
  w.Bool(p.branch_changed);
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
  p.failure = static_cast<SimulationOutcome>(r.Int());
  p.message = r.String();
  const std::vector<double> fixed_point = r.Doubles();
  p.fixed_point = Eigen::Map<const Eigen::VectorXd>(fixed_point.data(),
                                                    static_cast<Eigen::Index>(fixed_point.size()));
  p.on_orbit.time = r.Double();
  p.on_orbit.state = r.Doubles();
  p.source = static_cast<OrbitSource>(r.Int());
  p.branch_changed = r.Bool();
  const std::int64_t multipliers = r.Int();
  for (std::int64_t k = 0; k < multipliers; ++k) p.multipliers.push_back(r.Complex());
  p.neutral_count = static_cast<int>(r.Int());
  p.spectral_radius = r.Double();
  p.stable = r.Bool();
  p.newton_iterations = static_cast<int>(r.Int());
  p.metrics = ReadMetrics(r);
  return p;
}

// The fixed point is not sent: like the store, the message keeps what an
// evaluation reports; the fixed point only seeds a sensitivity gradient in
// the process that solved the orbit.
void Write(ByteWriter& w, const DesignEvaluation& e) {
  w.String(ToString(e.outcome));
  w.String(e.message);
  w.Int(static_cast<std::int64_t>(e.metrics.size()));
  for (const auto& [name, value] : e.metrics) {
    w.String(name);
    w.Double(value);
  }
}

DesignEvaluation ReadEvaluation(ByteReader& r) {
  DesignEvaluation e;
  const std::string outcome = r.String();
  const std::optional<EvaluationOutcome> named = EvaluationOutcomeNamed(outcome);
  if (!named) {
    throw std::runtime_error("a rank sent the unknown evaluation outcome '" + outcome + "'");
  }
  e.outcome = *named;
  e.message = r.String();
  const std::int64_t n = r.Int();
  for (std::int64_t k = 0; k < n; ++k) {
    std::string name = r.String();
    e.metrics.emplace_back(std::move(name), r.Double());
  }
  return e;
}

// Every field of ProblemEvaluation, in declaration order.
void Write(ByteWriter& w, const ProblemEvaluation& e) {
  w.Int(e.sequence);
  w.Doubles(e.design);
  Write(w, e.evaluation);
  w.Double(e.objective);
  w.Doubles(e.constraints);
  w.Double(e.max_violation);
  w.Bool(e.feasible);
  w.Bool(e.replayed);
  w.Double(e.wall_time_s);
}

ProblemEvaluation ReadProblemEvaluation(ByteReader& r) {
  ProblemEvaluation e;
  e.sequence = static_cast<long>(r.Int());
  e.design = r.Doubles();
  e.evaluation = ReadEvaluation(r);
  e.objective = r.Double();
  e.constraints = r.Doubles();
  e.max_violation = r.Double();
  e.feasible = r.Bool();
  e.replayed = r.Bool();
  e.wall_time_s = r.Double();
  return e;
}

// Every field of StartOutcome, in declaration order.
void Write(ByteWriter& w, const StartOutcome& o) {
  w.Int(o.start);
  w.Bool(o.has_best);
  Write(w, o.best);
  w.Int(o.evaluations);
  w.Int(o.replayed);
  w.Int(o.failed);
  w.Bool(o.interrupted);
  w.Bool(o.ok);
  w.String(o.status);
  w.Double(o.wall_time_s);
  w.Int(static_cast<std::int64_t>(o.failures.size()));
  for (const FailedEvaluation& f : o.failures) {
    w.String(f.reason);
    w.Doubles(f.design);
  }
}

StartOutcome ReadStartOutcome(ByteReader& r) {
  StartOutcome o;
  o.start = static_cast<int>(r.Int());
  o.has_best = r.Bool();
  o.best = ReadProblemEvaluation(r);
  o.evaluations = static_cast<long>(r.Int());
  o.replayed = static_cast<long>(r.Int());
  o.failed = static_cast<long>(r.Int());
  o.interrupted = r.Bool();
  o.ok = r.Bool();
  o.status = r.String();
  o.wall_time_s = r.Double();
  const std::int64_t failures = r.Int();
  for (std::int64_t k = 0; k < failures; ++k) {
    FailedEvaluation f;
    f.reason = r.String();
    f.design = r.Doubles();
    o.failures.push_back(std::move(f));
  }
  return o;
}

// A list of (index, value) pairs: the count, then each index and value.
template <class T>
std::string EncodeIndexed(const std::vector<std::pair<int, T>>& entries) {
  ByteWriter w;
  w.Int(static_cast<std::int64_t>(entries.size()));
  for (const auto& [index, value] : entries) {
    w.Int(index);
    Write(w, value);
  }
  return w.bytes();
}

template <class T>
std::vector<std::pair<int, T>> DecodeIndexed(const std::string& bytes, T (*read)(ByteReader&),
                                             const char* what) {
  ByteReader r(bytes);
  std::vector<std::pair<int, T>> entries;
  const std::int64_t n = r.Int();
  for (std::int64_t k = 0; k < n; ++k) {
    const int index = static_cast<int>(r.Int());
    entries.emplace_back(index, read(r));
  }
  if (!r.done()) throw std::runtime_error(std::string("trailing bytes in a rank's ") + what);
  return entries;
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

std::string EncodeStartOutcomes(const IndexedStarts& starts) { return EncodeIndexed(starts); }

IndexedStarts DecodeStartOutcomes(const std::string& bytes) {
  return DecodeIndexed<StartOutcome>(bytes, ReadStartOutcome, "multistart starts");
}

std::string EncodeSamples(const IndexedSamples& samples) { return EncodeIndexed(samples); }

IndexedSamples DecodeSamples(const std::string& bytes) {
  return DecodeIndexed<DesignEvaluation>(bytes, ReadEvaluation, "robustness samples");
}

}  // namespace dribble
