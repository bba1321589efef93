#include "model/physics/material.h"

namespace dribble {

namespace {

// Product forms and their stock thicknesses [mm]. Each list names where it
// comes from; docs/export.md ("Stock gauges") gives the full references.
enum class Form {
  kSpringSteelStrip,
  kStainlessSpringStrip,
  kTitaniumSheet,
  kAluminiumSheet,
  kGlassEpoxyLaminate,
  kNone
};

struct FormRow {
  Form form;
  StockGauges gauges;  // thicknesses in mm here, converted to m once
};

const std::vector<FormRow>& FormTable() {
  static const std::vector<FormRow> table = [] {
    std::vector<FormRow> rows = {
        {Form::kSpringSteelStrip,
         {"hardened and tempered spring-steel strip",
          {0.30, 0.40, 0.50, 0.60, 0.70, 0.80, 0.90, 1.00, 1.10, 1.20, 1.25,
           1.30, 1.40, 1.50, 1.60, 1.75, 1.80, 2.00, 2.25, 2.50, 2.75, 3.00},
          "EN 10132-4:2000 (spring-steel strip, property tables 0.3-3 mm), tolerances "
          "EN 10140:2006; steps of a typical stockholder's list, not fixed by the standard"}},
        {Form::kStainlessSpringStrip,
         {"stainless spring strip (1.4310 / 301)",
          {0.05, 0.08, 0.10, 0.12, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.50, 0.60, 0.70, 0.80, 0.90,
           1.00},
          "EN 10151:2002 (stainless strip for springs, up to 3 mm); 1.4310 spring strip "
          "stocked 0.05-1.00 mm (lumturistainless.eu, EN 1.4310 product page)"}},
        {Form::kTitaniumSheet,
         {"titanium Grade 5 sheet",
          {0.508, 0.635, 0.813, 1.016, 1.270, 1.600, 1.803, 2.032, 2.286, 2.540, 3.175, 4.064},
          "ASTM B265 (sheet below 4.76 mm, thickness tolerance table) / AMS 4911: the decimal-"
          "inch stock gauges 0.020-0.160 in, converted to mm"}},
        {Form::kAluminiumSheet,
         {"cold-rolled aluminium sheet",
          {0.50, 0.60, 0.80, 1.00, 1.20, 1.50, 2.00, 2.50, 3.00, 4.00, 5.00, 6.00},
          "EN 485-4:1994 Table 1 (thickness tolerances of cold-rolled sheet): its band limits, "
          "the usual stock thicknesses"}},
        {Form::kGlassEpoxyLaminate,
         {"glass-epoxy laminate sheet",
          {0.50, 0.80, 1.00, 1.20, 1.50, 2.00, 2.50, 3.00, 4.00, 5.00, 6.00, 8.00, 10.00},
          "IEC 60893-3-2 (= EN 60893-3-2, epoxy glass laminated sheet): nominal thicknesses of "
          "its thickness-tolerance table; UD laminate to order in the same steps"}},
    };
    for (FormRow& row : rows) {
      for (double& t : row.gauges.thicknesses) t *= 1e-3;
    }
    return rows;
  }();
  return table;
}

struct CatalogueRow {
  Material material;
  Form form;
};

const std::vector<CatalogueRow>& CatalogueTable() {
  // Spring steels: the allowable stress is a conservative yield estimate
  // below the quenched-and-tempered tensile strength.
  static const std::vector<CatalogueRow> table = {
      {{"C75S", 210e9, 7850, 1100e6, 0.0,
        "EN 10132-4 +QT, UTS 1200-1900 MPa (gdcgoodsteels.com, C75S); yield EST"},
       Form::kSpringSteelStrip},
      {{"51CrV4", 210e9, 7850, 900e6, 0.0, "1.8159 QT, Re >= 900 MPa (akrostal.pl, 51CrV4)"},
       Form::kSpringSteelStrip},
      {{"AISI1095", 210e9, 7850, 1300e6, 0.0,
        "spring temper 48-51 HRC, UTS 1640 MPa (suppliersonline.com, 1095); yield EST"},
       Form::kSpringSteelStrip},
      {{"301_full_hard", 193e9, 8030, 965e6, 552e6,
        "1.4310 full hard, YS 965 MPa, fatigue 552 MPa (azom.com article 6807; upmet.com)"},
       Form::kStainlessSpringStrip},
      {{"Ti6Al4V", 114e9, 4430, 830e6, 510e6,
        "annealed, YS 830 MPa, fatigue 510 MPa (ASM/MatWeb MTP644)"},
       Form::kTitaniumSheet},
      {{"CFRP_UD", 181e9, 1600, 1500e6, 0.0,
        "70 % carbon/epoxy UD, lengthwise tensile strength (substech.com)"},
       Form::kNone},
      {{"GFRP_UD", 36.9e9, 1950, 820e6, 0.0, "UD lamina E11, X_T; density EST"},
       Form::kGlassEpoxyLaminate},
      {{"POM", 3.0e9, 1410, 72e6, 0.0,
        "homopolymer tensile strength (Engineering Plastics "
        "Handbook, Table 5.5)"},
       Form::kNone},
      {{"Al7075_T6", 71.7e9, 2810, 503e6, 159e6, "YS 503 MPa, fatigue 159 MPa (substech.com)"},
       Form::kAluminiumSheet},
  };
  return table;
}

const CatalogueRow* FindRow(const std::string& name) {
  for (const CatalogueRow& row : CatalogueTable()) {
    if (row.material.name == name) return &row;
  }
  return nullptr;
}

}  // namespace

const std::vector<Material>& MaterialCatalogue() {
  static const std::vector<Material> catalogue = [] {
    std::vector<Material> materials;
    for (const CatalogueRow& row : CatalogueTable()) materials.push_back(row.material);
    return materials;
  }();
  return catalogue;
}

const Material* FindMaterial(const std::string& name) {
  for (const auto& m : MaterialCatalogue()) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

const StockGauges* FindStockGauges(const std::string& material_name) {
  const CatalogueRow* row = FindRow(material_name);
  if (row == nullptr) return nullptr;
  for (const FormRow& form : FormTable()) {
    if (form.form == row->form) return &form.gauges;
  }
  return nullptr;
}

std::string MaterialNames() {
  std::string names;
  for (const auto& m : MaterialCatalogue()) names += (names.empty() ? "" : ", ") + m.name;
  return names;
}

}  // namespace dribble
