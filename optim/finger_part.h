#pragma once
/// The finger as a part to make: its material, strip geometry and mount, and
/// the numbers a designer checks before cutting spring steel (I_y, K at the
/// contact point, stress and safety factor, f1, mass, deflection at the peak
/// force); the physical bounds of its dimensions and the stock gauges near a
/// designed thickness (the gauges themselves belong to the material,
/// model/physics/material.h).
#include <string>
#include <vector>

#include "model/core/validation.h"
#include "model/physics/finger.h"
#include "model/simulation/period_metrics.h"

namespace dribble {

/// One constraint of the study, evaluated on the part's own periodic orbit.
struct PartConstraint {
  std::string label;  ///< as the optimiser prints it, "deflection_ratio <= 0.15"
  std::string metric;
  double value = 0.0;  ///< the metric at the part; NaN when its orbit has none
  double bound = 0.0;
  bool satisfied = false;
};

/// A finger as a part to make, with the numbers a designer checks. SI units.
struct FingerPart {
  std::string material;           ///< catalogue name, or the study's own name
  double youngs_modulus = 0.0;    ///< E [Pa]
  double density = 0.0;           ///< rho [kg/m^3]
  double yield_strength = 0.0;    ///< allowable static stress [Pa]
  double fatigue_strength = 0.0;  ///< [Pa], 0 where unknown
  double width = 0.0;             ///< b [m]
  double thickness = 0.0;         ///< h [m]
  double free_length = 0.0;       ///< L [m], from the clamp edge to the tip
  double mount_dx = 0.0;          ///< clamp offset along x_H [m]
  double mount_dz = 0.0;          ///< clamp offset along z_H [m]
  double contact_position = 0.0;  ///< a [m], arc length from the clamp edge
  double clamp_length = 0.03;     ///< strip length held in the clamp [m] (drawing, STL)
  // Derived.
  double area_moment = 0.0;               ///< I_y = b h^3 / 12 [m^4]
  double stiffness_at_contact = 0.0;      ///< K = 3 E I_y / a^3 [N/m] (strip alone)
  double first_natural_frequency = 0.0;   ///< f1 of the free length [Hz]
  double mass = 0.0;                      ///< mass of the free length [kg]
  double peak_force = 0.0;                ///< peak finger normal force [N] (metrics)
  double max_stress = 0.0;                ///< max clamp bending stress [Pa] (metrics)
  double stress_safety_factor = 0.0;      ///< yield / max_stress [-] (metrics; inf when unloaded)
  double deflection_at_peak_force = 0.0;  ///< peak_force / stiffness_at_contact [m]
  /// The study's constraints at this part (filled by the caller, e.g.
  /// StockConstraints, optim/stock_part.h); empty when not checked.
  std::vector<PartConstraint> constraints;
};

/// The part of `finger` with the metrics of its periodic orbit: peak_force,
/// max_stress and stress_safety_factor are copied from `metrics`
/// (peak_hand_force, max_stress, stress_safety_factor); I_y, K, f1 and mass come
/// from the model's own formulas (model/finger.h) at the nominal contact
/// position; deflection_at_peak_force = peak_force / K (the strip's deflection
/// at the contact point, without the ball's compliance). The caller re-runs
/// the orbit when it changes the finger (e.g. rounds the thickness) and passes
/// the new metrics. Throws std::invalid_argument when `finger` fails
/// Validate() or clamp_length is outside PartDimensionLimits().
FingerPart MakeFingerPart(const FingerParams& finger, const PeriodMetrics& metrics,
                          double clamp_length = 0.03);

/// Physical bounds of every dimension of an exported part [m]. They lie far
/// beyond any hand-held finger (validate warns from 20 mm thickness and
/// 0.5 m width, model/system/plausibility.h), so they reject only unit
/// slips and hostile input, and they bound the drawing files (the DXF's
/// clamp hatching has one line per 3 mm of clamp length plus width).
struct PartDimensionLimit {
  const char* field;  ///< FingerPart field, as in the JSON / CSV keys
  double lower;       ///< exclusive for lengths that must be > 0, inclusive otherwise
  double upper;       ///< inclusive
  bool positive;      ///< the value must be > lower (else >= lower)
};
const std::vector<PartDimensionLimit>& PartDimensionLimits();

/// Every dimension of `finger` and the clamp length against
/// PartDimensionLimits(), and the contact inside the free length; problems
/// name the part field (free_length for the finger's length), the value and
/// the limit.
ValidationReport CheckPartDimensions(const FingerParams& finger, double clamp_length);
/// The limit of one field (width, thickness, free_length, clamp_length,
/// ...): "clamp_length: must be >= 0 and <= 1 m, got 1e+308", empty when
/// `value` is within it. Throws std::invalid_argument for an unknown field.
std::string CheckPartDimension(const std::string& field, double value);

/// The stock gauges around `thickness` [m]: up to `per_side` gauges below
/// it and `per_side` at or above it (a gauge within 1e-9 of the largest
/// gauge counts as equal), ascending. The list need not be sorted. Throws
/// std::invalid_argument for an empty list, a gauge that is not finite and
/// > 0, or a thickness that is not finite.
std::vector<double> NearbyGauges(double thickness, const std::vector<double>& gauges,
                                 int per_side = 2);

}  // namespace dribble
