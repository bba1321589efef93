#pragma once
/// Finger materials and the stock thicknesses each is sold in (docs/export.md,
/// "Stock gauges"). Values are nominal; a study may give its own
/// { youngs_modulus, density, yield_strength }.
#include <string>
#include <vector>

namespace dribble {

struct Material {
  std::string name;
  double youngs_modulus = 0.0;  ///< E [Pa]
  double density = 0.0;         ///< rho [kg/m^3]
  double yield_strength =
      0.0;  ///< allowable static stress [Pa] (yield, or strength for composites)
  double fatigue_strength = 0.0;  ///< [Pa] endurance limit where known, 0 if unknown
  std::string source;             ///< where the numbers come from
};

/// The thicknesses a product form (strip, sheet, laminate) is stocked in,
/// with the catalogue or standard the list comes from.
struct StockGauges {
  std::string product;              ///< e.g. "spring-steel strip"
  std::vector<double> thicknesses;  ///< [m], ascending, each > 0
  std::string source;               ///< the list's source (standard, tolerance table, supplier)
};

/// The built-in catalogue, in a fixed order.
const std::vector<Material>& MaterialCatalogue();

/// Catalogue entry by name (case-sensitive), nullptr when unknown.
const Material* FindMaterial(const std::string& name);

/// The stock gauges of catalogue material `name` (case-sensitive); nullptr
/// for a name outside the catalogue (a study's own material) and for a
/// catalogue material without a cited list (CFRP_UD, POM).
const StockGauges* FindStockGauges(const std::string& material_name);

/// "C75S, 51CrV4, ..." for error messages.
std::string MaterialNames();

}  // namespace dribble
