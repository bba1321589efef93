#pragma once
/// The model in one contact mode as an OdeSystem for the integrator
/// back-ends: right-hand side, exact Jacobian and sensitivity directional
/// derivatives by forward AutoDiff, the energy quadratures and the
/// quaternion projection. The guards are the simulation loop's
/// (guard_watch.h), evaluated on the plant state.
#include <array>
#include <vector>

#include "model/simulation/integrator.h"
#include "model/simulation/servo_track.h"
#include "model/system/contact_mode.h"
#include "model/system/dribble_model.h"
#include "model/system/parameter_family.h"

namespace dribble {

class HybridOde final : public OdeSystem {
 public:
  /// `project_quaternion`: offer CVODES the projection onto |q| = 1 (BDF only).
  HybridOde(const DribbleModel& model, bool energy_quadratures, bool project_quaternion = true);
  HybridOde(DribbleModel&&, bool, bool = true) = delete;  // keeps a reference

  void set_mode(const ContactMode& mode) { mode_ = mode; }
  const ContactMode& mode() const { return mode_; }
  /// Parameter directions of the trailing sensitivity columns (nullable, not owned).
  void set_parameters(const ParameterFamily* parameters) { parameters_ = parameters; }
  /// Closed loop: the servo entries of the plant state follow `track`
  /// (nullable, not owned; model/servo_track.h says why) and CVODES
  /// integrates only the other entries: StateSize() is then smaller than
  /// the layout's, and Compress / Expand convert. Call before the
  /// integrator is created; not with parameter directions.
  void set_servo_track(const ServoTrack* track);
  /// The integrated entries of a plant state (layout size) into `reduced`.
  void Compress(const double* full, double* reduced) const;
  /// The plant state at t from the integrated entries (the servo's from the track).
  void Expand(double t, const double* reduced, double* full) const;

  int StateSize() const override;
  int NumQuadratures() const override;
  int Rhs(double t, const double* x, double* xdot) override;
  int Jacobian(double t, const double* x, double* jacobian) override;
  int RhsWithSensitivities(double t, const double* x, int ns, const double* s, double* xdot,
                           double* sdot) override;
  /// Every entry but the attitude (6-DoF quaternion, 3-DoF angle): the
  /// forces on a homogeneous sphere do not depend on it, so no other row
  /// does, and the return map drops it (30 % of the 6-DoF sensitivity
  /// state). All entries with a servo track.
  std::vector<int> SensitivityRows() const override;
  int RhsWithRowSensitivities(double t, const double* x, int ns, const double* s, double* xdot,
                              double* sdot) override;
  int Quadratures(double t, const double* x, double* qdot) override;
  bool HasProjection() const override;
  void Project(double t, const double* x, double* corr) override;
  int NumParameters() const override;
  int ParameterDerivative(double t, const double* x, int k, double* dfdp) override;

 private:
  const DribbleModel& model_;
  ContactMode mode_;
  /// The plant state at t for an integrator state x (x itself without a track).
  const double* PlantState(double t, const double* x);

  const ParameterFamily* parameters_ = nullptr;
  const ServoTrack* servo_track_ = nullptr;
  std::array<double, kMaxStateSize> plant_scratch_{}, plant_rate_scratch_{};
  std::vector<int> integrated_entries_;  ///< plant entries CVODES integrates (all without a track)
  // f and J s over the sensitivity rows `rows` (nullptr: all n entries).
  int DirectionalSensitivities(double t, const double* x, int ns, const double* s, const int* rows,
                               int m, double* xdot, double* sdot);
  std::vector<int> all_rows_, sensitivity_rows_;
  std::vector<double> full_s_scratch_, full_sdot_scratch_;
  bool energy_quadratures_;
  bool project_quaternion_;
};

/// Normalises the 6-DoF quaternion of x in place (no-op in reduced models).
void NormaliseQuaternion(const DribbleModel& model, double* x);

}  // namespace dribble
