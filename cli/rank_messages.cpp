#include "cli/rank_messages.h"

#include <complex>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "cli/byte_codec.h"

namespace dribble {

namespace {

// Each message type lists its fields once, in Fields(codec, value); the
// Encoder writes and the Decoder reads that one list, so the two sides of a
// message cannot drift apart. A field added to a struct and to its list is
// sent and received; one left out is the struct's default on rank 0.

template <class Codec>
void Fields(Codec& c, PeriodMetrics& m) {  // every field, in declaration order
  c(m.index), c(m.t_start), c(m.t_end), c(m.state_start);
  c(m.mode_start.floor), c(m.mode_start.finger);
  c(m.ball_height_start), c(m.ball_velocity_start), c(m.contact_time_hand);
  c(m.contact_time_floor), c(m.hand_contacts), c(m.floor_contacts);
  c(m.peak_power), c(m.min_power), c(m.energy_per_cycle), c(m.peak_finger_energy);
  c(m.peak_hand_force), c(m.peak_floor_force), c(m.apex_height), c(m.peak_deflection);
  c(m.deflection_ratio), c(m.max_stress), c(m.stress_safety_factor);
  c(m.floor_damping_loss), c(m.finger_damping_loss), c(m.friction_work);
  c(m.linear_theory_exceeded);
}

template <class Codec>
void Fields(Codec& c, SweepPoint& p) {
  c(p.first), c(p.second), c(p.first_index), c(p.second_index);
  c(p.status), c(p.failure), c(p.message), c(p.fixed_point);
  c(p.on_orbit.time), c(p.on_orbit.state), c(p.source), c(p.branch_changed);
  c(p.multipliers), c(p.neutral_count), c(p.spectral_radius), c(p.stable);
  c(p.newton_iterations), c(p.metrics);
}

// The fixed point is not sent: like the store, the message keeps what an
// evaluation reports; the fixed point only seeds a sensitivity gradient in
// the process that solved the orbit.
template <class Codec>
void Fields(Codec& c, DesignEvaluation& e) {
  c(e.outcome), c(e.message), c(e.metrics);
}

template <class Codec>
void Fields(Codec& c, std::pair<std::string, double>& named_value) {
  c(named_value.first), c(named_value.second);
}

template <class Codec>
void Fields(Codec& c, ProblemEvaluation& e) {  // every field, in declaration order
  c(e.sequence), c(e.design), c(e.evaluation), c(e.objective), c(e.constraints);
  c(e.max_violation), c(e.feasible), c(e.replayed), c(e.wall_time_s);
}

template <class Codec>
void Fields(Codec& c, FailedEvaluation& f) {
  c(f.reason), c(f.design);
}

template <class Codec>
void Fields(Codec& c, StartOutcome& o) {  // every field, in declaration order
  c(o.start), c(o.has_best), c(o.best), c(o.evaluations), c(o.replayed), c(o.failed);
  c(o.interrupted), c(o.ok), c(o.status), c(o.wall_time_s), c(o.failures);
}

template <class T>
using IfInteger = std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int>;
template <class T>
using IfEnum = std::enable_if_t<std::is_enum_v<T>, int>;

// Integers and enumerators as 8 bytes; an evaluation outcome by its name
// (checked on arrival); lists with their length; structs by their Fields.
class Encoder {
 public:
  explicit Encoder(ByteWriter* w) : w_(*w) {}
  void operator()(double v) { w_.Double(v); }
  void operator()(bool v) { w_.Bool(v); }
  void operator()(const std::string& v) { w_.String(v); }
  void operator()(std::complex<double> v) { w_.Complex(v); }
  void operator()(std::vector<double>& v) {
    w_.Doubles(v);
  }  // non-const: preferred to the list template
  void operator()(const Eigen::VectorXd& v) { w_.Doubles(v); }
  void operator()(EvaluationOutcome v) { w_.String(ToString(v)); }
  template <class T, IfInteger<T> = 0>
  void operator()(T v) {
    w_.Int(static_cast<std::int64_t>(v));
  }
  template <class T, IfEnum<T> = 0>
  void operator()(T v) {
    w_.Int(static_cast<std::int64_t>(v));
  }
  template <class T>
  void operator()(std::vector<T>& items) {
    w_.Int(static_cast<std::int64_t>(items.size()));
    for (T& item : items) (*this)(item);
  }
  template <class T>
  auto operator()(T& value) -> decltype(Fields(std::declval<Encoder&>(), value)) {
    Fields(*this, value);
  }

 private:
  ByteWriter& w_;
};

class Decoder {
 public:
  explicit Decoder(ByteReader* r) : r_(*r) {}
  void operator()(double& v) { v = r_.Double(); }
  void operator()(bool& v) { v = r_.Bool(); }
  void operator()(std::string& v) { v = r_.String(); }
  void operator()(std::complex<double>& v) { v = r_.Complex(); }
  void operator()(std::vector<double>& v) { v = r_.Doubles(); }
  void operator()(Eigen::VectorXd& v) {
    const std::vector<double> values = r_.Doubles();
    v = Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  }
  void operator()(EvaluationOutcome& v) {
    const std::string name = r_.String();
    const std::optional<EvaluationOutcome> named = EvaluationOutcomeNamed(name);
    if (!named)
      throw std::runtime_error("a rank sent the unknown evaluation outcome '" + name + "'");
    v = *named;
  }
  template <class T, IfInteger<T> = 0>
  void operator()(T& v) {
    v = static_cast<T>(r_.Int());
  }
  template <class T, IfEnum<T> = 0>
  void operator()(T& v) {
    v = static_cast<T>(r_.Int());
  }
  template <class T>
  void operator()(std::vector<T>& items) {
    // Element by element: a corrupt count ends at the first missing byte,
    // never in one huge allocation.
    const std::int64_t n = r_.Int();
    items.clear();
    for (std::int64_t k = 0; k < n; ++k) (*this)(items.emplace_back());
  }
  template <class T>
  auto operator()(T& value) -> decltype(Fields(std::declval<Decoder&>(), value)) {
    Fields(*this, value);
  }

 private:
  ByteReader& r_;
};

template <class T>
void Write(ByteWriter& w, const T& value) {
  Encoder encode(&w);
  encode(const_cast<T&>(value));  // the encoder only reads the fields
}

template <class T>
T Read(ByteReader& r) {
  T value{};
  Decoder decode(&r);
  decode(value);
  return value;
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
std::vector<std::pair<int, T>> DecodeIndexed(const std::string& bytes, const char* what) {
  ByteReader r(bytes);
  std::vector<std::pair<int, T>> entries;
  const std::int64_t n = r.Int();
  for (std::int64_t k = 0; k < n; ++k) {
    const int index = static_cast<int>(r.Int());
    entries.emplace_back(index, Read<T>(r));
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
    merged->points[static_cast<std::size_t>(index)] = Read<SweepPoint>(r);
  }
  if (!r.done()) throw std::runtime_error("trailing bytes in a rank's sweep share");
}

std::string EncodeStartOutcomes(const IndexedStarts& starts) { return EncodeIndexed(starts); }

IndexedStarts DecodeStartOutcomes(const std::string& bytes) {
  return DecodeIndexed<StartOutcome>(bytes, "multistart starts");
}

std::string EncodeSamples(const IndexedSamples& samples) { return EncodeIndexed(samples); }

IndexedSamples DecodeSamples(const std::string& bytes) {
  return DecodeIndexed<DesignEvaluation>(bytes, "robustness samples");
}

}  // namespace dribble
