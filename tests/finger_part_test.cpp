// The finger as a part: derived numbers against hand calculations
// (cantilever formulas, the paper-like finger), stock gauges and part limits, and the export
// formats: each parses (JSON, CSV, SVG as XML, DXF group structure, STL as a closed solid) and
// carries the design's dimensions.
#include "optim/finger_part.h"

#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/part_writers.h"
#include "model/physics/material.h"
#include "tolerances.h"

namespace dribble {
namespace {

using testing::kRoundOff;
using testing::kSvgThreeDecimals_mm;
using testing::UnitInLastDigit;

// ------------------------------------------------------------ fixtures

// The paper-like finger: C75S, 40 x 2.34 mm, L = 0.17 m, a = 0.15 m; 200 N peak force.
FingerPart PaperPart() {
  FingerParams f;  // the defaults are the §8 finger
  f.material = *FindMaterial("C75S");
  f.width = 0.040;
  f.thickness = 2.34e-3;
  f.length = 0.17;
  f.contact_position = 0.15;
  f.mount_dx = 0.01;
  f.mount_dz = -0.02;
  PeriodMetrics m;
  m.peak_hand_force = 200.0;
  m.max_stress = ClampStress(200.0, 0.15, f.thickness, StripAreaMoment(f.width, f.thickness));
  m.stress_safety_factor = f.material.yield_strength / m.max_stress;
  return MakeFingerPart(f, m, 0.03);
}

// A thin stainless strip with other numbers everywhere, so no dimension is
// right by accident.
FingerPart ThinPart() {
  FingerParams f;
  f.material = *FindMaterial("301_full_hard");
  f.width = 0.025;
  f.thickness = 0.5e-3;
  f.length = 0.12;
  f.contact_position = 0.095;
  PeriodMetrics m;
  m.peak_hand_force = 12.5;
  m.max_stress = 400e6;
  m.stress_safety_factor = 965e6 / 400e6;
  return MakeFingerPart(f, m, 0.02);
}

// ------------------------------------------------------------ derived values

TEST(FingerPart, DerivedValuesMatchHandCalculations) {
  const FingerPart p = PaperPart();
  EXPECT_EQ(p.material, "C75S");
  EXPECT_DOUBLE_EQ(p.youngs_modulus, 210e9);
  EXPECT_DOUBLE_EQ(p.width, 0.040);
  EXPECT_DOUBLE_EQ(p.thickness, 2.34e-3);
  EXPECT_DOUBLE_EQ(p.free_length, 0.17);
  EXPECT_DOUBLE_EQ(p.contact_position, 0.15);
  EXPECT_DOUBLE_EQ(p.mount_dx, 0.01);
  EXPECT_DOUBLE_EQ(p.mount_dz, -0.02);
  EXPECT_DOUBLE_EQ(p.clamp_length, 0.03);
  // I = b h^3 / 12 = 0.04 * 2.34e-3^3 / 12 = 4.27097e-11 m^4 (§8: 4.27e-11).
  EXPECT_NEAR(p.area_moment, 4.27097e-11, UnitInLastDigit(4.27097e-11, 6));
  // K = 3 E I / a^3 = 3 * 210e9 * 4.27097e-11 / 0.15^3 = 7972.5 N/m (§8: 7.97 kN/m).
  EXPECT_NEAR(p.stiffness_at_contact, 7972.47, UnitInLastDigit(7972.47, 6));
  // f1 = 1.8751^2 / (2 pi) sqrt(E I / (rho b h L^4)) = 67.65 Hz (§8: 68 Hz).
  EXPECT_NEAR(p.first_natural_frequency, 67.65, UnitInLastDigit(67.65, 4));
  EXPECT_NEAR(p.first_natural_frequency, 68.0, 0.5 * UnitInLastDigit(68.0, 2));
  // m = rho b h L = 7850 * 0.04 * 2.34e-3 * 0.17 = 0.124909 kg.
  EXPECT_NEAR(p.mass, 0.124909, UnitInLastDigit(0.124909, 6));
  // From the metrics: 200 N, sigma = 6 F a / (b h^2) = 821.8 MPa, SF = 1100 / 821.8.
  EXPECT_DOUBLE_EQ(p.peak_force, 200.0);
  // The closed form in another order: kept at 1 Pa of 822 MPa (1.2e-9 relative;
  // round-off would meet kRelativeRoundOff).
  constexpr double kStress_Pa = 1.0;
  EXPECT_NEAR(p.max_stress, 6 * 200.0 * 0.15 / (0.04 * 2.34e-3 * 2.34e-3), kStress_Pa);
  EXPECT_NEAR(p.stress_safety_factor, 1100e6 / p.max_stress, kRoundOff);
  // K quoted to 6 digits moves d by < 1e-10 m; 0.1 um kept (not derived).
  constexpr double kDeflectionFromQuotedK_m = 1e-7;
  // d = F / K = 200 / 7972.47 = 25.09 mm.
  EXPECT_NEAR(p.deflection_at_peak_force, 200.0 / 7972.47, kDeflectionFromQuotedK_m);
}

TEST(FingerPart, RejectsAnInvalidFingerAndClamp) {
  FingerParams f;
  PeriodMetrics m;
  EXPECT_NO_THROW(MakeFingerPart(f, m));
  EXPECT_THROW(MakeFingerPart(f, m, -0.01), std::invalid_argument);
  EXPECT_THROW(MakeFingerPart(f, m, NAN), std::invalid_argument);
  f.thickness = -1e-3;
  EXPECT_THROW(MakeFingerPart(f, m), std::invalid_argument);
}

// ------------------------------------------------------------ gauges

TEST(FingerPart, EveryCatalogueGaugeListIsAscendingPositiveAndSourced) {
  int with_gauges = 0;
  for (const Material& m : MaterialCatalogue()) {
    const StockGauges* g = FindStockGauges(m.name);
    if (g == nullptr) continue;
    ++with_gauges;
    EXPECT_FALSE(g->source.empty()) << m.name;
    EXPECT_FALSE(g->product.empty()) << m.name;
    ASSERT_FALSE(g->thicknesses.empty()) << m.name;
    EXPECT_GT(g->thicknesses.front(), 0.0) << m.name;
    for (size_t i = 1; i < g->thicknesses.size(); ++i) {
      EXPECT_LT(g->thicknesses[i - 1], g->thicknesses[i]) << m.name;
    }
  }
  // Spring steel, stainless strip, titanium, aluminium and GFRP (issue 13).
  EXPECT_EQ(with_gauges, 7);
}

TEST(FingerPart, GaugeListsStayInsideTheRangesOfTheirStandards) {
  // EN 10132-4 property tables: 0.3-3 mm; EN 10151: up to 3 mm; EN 485-4
  // Table 1 (cold-rolled): 0.2-50 mm; ASTM B265 sheet: below 4.76 mm.
  const std::pair<const char*, std::pair<double, double>> ranges[] = {
      {"C75S", {0.30e-3, 3.00e-3}},
      {"51CrV4", {0.30e-3, 3.00e-3}},
      {"301_full_hard", {0.0, 3.00e-3}},
      {"Al7075_T6", {0.2e-3, 50e-3}},
      {"Ti6Al4V", {0.0, 4.76e-3}}};
  for (const auto& [name, range] : ranges) {
    const StockGauges* g = FindStockGauges(name);
    ASSERT_NE(g, nullptr) << name;
    EXPECT_GE(g->thicknesses.front(), range.first) << name;
    EXPECT_LE(g->thicknesses.back(), range.second) << name;
  }
  EXPECT_NE(FindStockGauges("GFRP_UD"), nullptr);
  EXPECT_NE(FindStockGauges("GFRP_UD")->source.find("60893"), std::string::npos);
  // The product forms follow the material: stainless strip is not spring steel.
  EXPECT_NE(FindStockGauges("C75S"), FindStockGauges("301_full_hard"));
  EXPECT_EQ(FindStockGauges("C75S"), FindStockGauges("AISI1095"));
}

TEST(FingerPart, MaterialsWithoutACitedListHaveNoGauges) {
  EXPECT_EQ(FindStockGauges("CFRP_UD"), nullptr);
  EXPECT_EQ(FindStockGauges("POM"), nullptr);
  EXPECT_EQ(FindStockGauges("custom"), nullptr);
}

TEST(FingerPart, NearbyGaugesAreTwoBelowAndTwoAtOrAbove) {
  const std::vector<double>& g = FindStockGauges("C75S")->thicknesses;
  EXPECT_EQ(NearbyGauges(2.226e-3, g),
            (std::vector<double>{g[16], g[17], g[18], g[19]}));  // 1.80 2.00 | 2.25 2.50
  EXPECT_DOUBLE_EQ(NearbyGauges(2.226e-3, g)[2], 2.25e-3);
  // On a gauge, that gauge counts as at-or-above.
  const std::vector<double> on = NearbyGauges(1.00e-3, g);
  ASSERT_EQ(on.size(), 4u);
  EXPECT_DOUBLE_EQ(on[1], 0.90e-3);
  EXPECT_DOUBLE_EQ(on[2], 1.00e-3);
  // Near the ends fewer, and the list may come in any order.
  EXPECT_EQ(NearbyGauges(0.05e-3, g).size(), 2u);
  EXPECT_EQ(NearbyGauges(5e-3, g), (std::vector<double>{2.75e-3, 3.00e-3}));
  EXPECT_EQ(NearbyGauges(0.8e-3, {1.0e-3, 0.5e-3, 0.75e-3}, 1),
            (std::vector<double>{0.75e-3, 1.0e-3}));
  EXPECT_THROW(NearbyGauges(1e-3, {}), std::invalid_argument);
  EXPECT_THROW(NearbyGauges(1e-3, {1e-3, -1e-3}), std::invalid_argument);
  EXPECT_THROW(NearbyGauges(NAN, {1e-3}), std::invalid_argument);
}

TEST(FingerPart, DimensionsOutsideThePhysicalLimitsAreNamedWithTheLimit) {
  EXPECT_EQ(CheckPartDimension("clamp_length", 0.03), "");
  const std::string huge = CheckPartDimension("clamp_length", 1e308);
  EXPECT_NE(huge.find("clamp_length: must be >= 0 and <= 1 m"), std::string::npos) << huge;
  EXPECT_NE(huge.find("got 1e+308"), std::string::npos) << huge;
  EXPECT_NE(CheckPartDimension("clamp_length", NAN).find("got nan"), std::string::npos);
  EXPECT_NE(CheckPartDimension("thickness", 2.3).find("<= 0.1 m"), std::string::npos);
  EXPECT_THROW(CheckPartDimension("colour", 1.0), std::invalid_argument);
  FingerParams f;
  EXPECT_TRUE(CheckPartDimensions(f, 0.03).ok());
  f.width = 13.0;
  f.length = 1e4;
  const ValidationReport r = CheckPartDimensions(f, 0.03);
  ASSERT_EQ(r.problems().size(), 2u) << r.ToString();
  EXPECT_EQ(r.problems()[0].path, "width");
  EXPECT_EQ(r.problems()[1].path, "free_length");
  EXPECT_THROW(MakeFingerPart(f, PeriodMetrics{}, 1e4), std::invalid_argument);
}

TEST(FingerPart, StockDesignIsReEvaluated) {
  FingerParams f;
  PeriodMetrics m;
  m.peak_hand_force = 150.0;
  const FingerPart design = MakeFingerPart(f, m);
  f.thickness = NearbyGauges(f.thickness, FindStockGauges("C75S")->thicknesses)[1];
  ASSERT_DOUBLE_EQ(f.thickness, 2.25e-3);
  const FingerPart rounded = MakeFingerPart(f, m);
  const double ratio = 2.25 / 2.34;
  EXPECT_NEAR(rounded.area_moment / design.area_moment, std::pow(ratio, 3), kRoundOff);
  EXPECT_NEAR(rounded.stiffness_at_contact / design.stiffness_at_contact, std::pow(ratio, 3),
              kRoundOff);
  EXPECT_NEAR(rounded.first_natural_frequency / design.first_natural_frequency, ratio, kRoundOff);
  EXPECT_NEAR(rounded.mass / design.mass, ratio, kRoundOff);
  EXPECT_NEAR(rounded.deflection_at_peak_force / design.deflection_at_peak_force,
              std::pow(ratio, -3), kRoundOff);
}

// ------------------------------------------------------------ JSON, CSV

TEST(FingerPart, JsonParsesAndCarriesTheDesign) {
  const FingerPart p = PaperPart();
  const nlohmann::json j = nlohmann::json::parse(PartToJson(p));
  EXPECT_EQ(j.at("material"), "C75S");
  EXPECT_DOUBLE_EQ(j.at("width").get<double>(), p.width);
  EXPECT_DOUBLE_EQ(j.at("thickness").get<double>(), p.thickness);
  EXPECT_DOUBLE_EQ(j.at("free_length").get<double>(), p.free_length);
  EXPECT_DOUBLE_EQ(j.at("contact_position").get<double>(), p.contact_position);
  EXPECT_DOUBLE_EQ(j.at("clamp_length").get<double>(), p.clamp_length);
  EXPECT_DOUBLE_EQ(j.at("mount_dz").get<double>(), p.mount_dz);
  EXPECT_DOUBLE_EQ(j.at("stiffness_at_contact").get<double>(), p.stiffness_at_contact);
  EXPECT_DOUBLE_EQ(j.at("deflection_at_peak_force").get<double>(), p.deflection_at_peak_force);
  EXPECT_EQ(j.at("units").at("stiffness_at_contact"), "N/m");
  EXPECT_EQ(j.at("units").at("area_moment"), "m^4");
  // An unloaded finger has an infinite safety factor: null in JSON.
  FingerPart unloaded = p;
  unloaded.stress_safety_factor = INFINITY;
  EXPECT_TRUE(nlohmann::json::parse(PartToJson(unloaded)).at("stress_safety_factor").is_null());
}

TEST(FingerPart, CsvRowsAreKeyValueUnit) {
  const FingerPart p = PaperPart();
  std::istringstream in(PartToCsv(p));
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "key,value,unit");
  std::map<std::string, std::pair<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const size_t c1 = line.find(','), c2 = line.rfind(',');
    ASSERT_NE(c1, std::string::npos) << line;
    ASSERT_NE(c1, c2) << line;
    rows[line.substr(0, c1)] = {line.substr(c1 + 1, c2 - c1 - 1), line.substr(c2 + 1)};
  }
  EXPECT_EQ(rows.size(), 20u);
  EXPECT_EQ(rows.at("material").first, "C75S");
  EXPECT_DOUBLE_EQ(std::stod(rows.at("width").first), p.width);
  EXPECT_EQ(rows.at("width").second, "m");
  EXPECT_DOUBLE_EQ(std::stod(rows.at("thickness").first), p.thickness);
  EXPECT_DOUBLE_EQ(std::stod(rows.at("free_length").first), p.free_length);
  EXPECT_DOUBLE_EQ(std::stod(rows.at("contact_position").first), p.contact_position);
  EXPECT_DOUBLE_EQ(std::stod(rows.at("first_natural_frequency").first), p.first_natural_frequency);
  EXPECT_EQ(rows.at("first_natural_frequency").second, "Hz");
}

// ------------------------------------------------------------ SVG as XML

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::vector<std::unique_ptr<XmlElement>> children;
  std::string text;  // direct character data, entities decoded
};

/// A minimal non-validating XML parser: prolog, comments, elements with
/// quoted attributes, character data and the predefined and numeric entities.
/// Throws std::runtime_error with the offset of the first error.
class XmlParser {
 public:
  explicit XmlParser(const std::string& s) : s_(s) {}

  std::unique_ptr<XmlElement> Document() {
    SkipMisc();
    if (s_.compare(pos_, 5, "<?xml") == 0) {
      const size_t end = s_.find("?>", pos_);
      if (end == std::string::npos) Fail("unterminated XML declaration");
      pos_ = end + 2;
    }
    SkipMisc();
    auto root = Element();
    SkipMisc();
    if (pos_ != s_.size()) Fail("content after the root element");
    return root;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw std::runtime_error("XML error at " + std::to_string(pos_) + ": " + what);
  }
  bool AtEnd() const { return pos_ >= s_.size(); }
  void SkipSpace() {
    while (!AtEnd() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool SkipComment() {
    if (s_.compare(pos_, 4, "<!--") != 0) return false;
    const size_t end = s_.find("-->", pos_ + 4);
    if (end == std::string::npos) Fail("unterminated comment");
    pos_ = end + 3;
    return true;
  }
  void SkipMisc() {
    do SkipSpace();
    while (SkipComment());
  }
  static bool NameChar(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
           c == ':';
  }
  std::string Name() {
    const size_t start = pos_;
    if (AtEnd() || !(std::isalpha(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_')) {
      Fail("expected a name");
    }
    while (!AtEnd() && NameChar(s_[pos_])) ++pos_;
    return s_.substr(start, pos_ - start);
  }
  // Character data up to (not including) `stop`, with entities decoded.
  std::string CharData(char stop) {
    std::string out;
    while (!AtEnd() && s_[pos_] != stop) {
      const char c = s_[pos_];
      if (c == '<') Fail("'<' in character data");
      if (c == '&') {
        const size_t end = s_.find(';', pos_);
        if (end == std::string::npos) Fail("unterminated entity");
        const std::string entity = s_.substr(pos_ + 1, end - pos_ - 1);
        static const std::map<std::string, std::string> kNamed = {
            {"amp", "&"}, {"lt", "<"}, {"gt", ">"}, {"quot", "\""}, {"apos", "'"}};
        if (kNamed.count(entity)) {
          out += kNamed.at(entity);
        } else if (entity.size() > 1 && entity[0] == '#') {
          out += '?';  // numeric reference: valid, value not needed here
        } else {
          Fail("unknown entity &" + entity + ";");
        }
        pos_ = end + 1;
      } else {
        out += c;
        ++pos_;
      }
    }
    return out;
  }
  std::unique_ptr<XmlElement> Element() {
    if (AtEnd() || s_[pos_] != '<') Fail("expected '<'");
    ++pos_;
    auto element = std::make_unique<XmlElement>();
    element->name = Name();
    for (;;) {
      const size_t before = pos_;
      SkipSpace();
      if (AtEnd()) Fail("unterminated start tag");
      if (s_.compare(pos_, 2, "/>") == 0) {
        pos_ += 2;
        return element;
      }
      if (s_[pos_] == '>') {
        ++pos_;
        break;
      }
      if (pos_ == before) Fail("attributes must be separated by space");
      const std::string attribute = Name();
      SkipSpace();
      if (AtEnd() || s_[pos_] != '=') Fail("expected '=' after attribute " + attribute);
      ++pos_;
      SkipSpace();
      if (AtEnd() || (s_[pos_] != '"' && s_[pos_] != '\'')) {
        Fail("attribute " + attribute + " value is not quoted");
      }
      const char quote = s_[pos_++];
      std::string value = CharData(quote);
      if (AtEnd()) Fail("unterminated attribute value");
      ++pos_;
      if (!element->attributes.emplace(attribute, value).second) {
        Fail("duplicate attribute " + attribute);
      }
    }
    // Content.
    for (;;) {
      if (AtEnd()) Fail("element <" + element->name + "> is not closed");
      if (s_.compare(pos_, 2, "</") == 0) {
        pos_ += 2;
        const std::string closing = Name();
        if (closing != element->name) {
          Fail("</" + closing + "> closes <" + element->name + ">");
        }
        SkipSpace();
        if (AtEnd() || s_[pos_] != '>') Fail("expected '>'");
        ++pos_;
        return element;
      }
      if (SkipComment()) continue;
      if (s_[pos_] == '<') {
        element->children.push_back(Element());
      } else {
        element->text += CharData('<');
      }
    }
  }

  const std::string& s_;
  size_t pos_ = 0;
};

void CollectElements(const XmlElement& e, std::vector<const XmlElement*>* out) {
  out->push_back(&e);
  for (const auto& child : e.children) CollectElements(*child, out);
}

double Attribute(const XmlElement& e, const std::string& name) {
  return std::stod(e.attributes.at(name));
}

struct SvgDocument {
  std::unique_ptr<XmlElement> root;
  std::vector<const XmlElement*> elements;
  std::map<std::string, const XmlElement*> by_id;
  std::string all_text;  // every <text>, one a line
};

SvgDocument ParseSvg(const std::string& svg) {
  SvgDocument doc;
  doc.root = XmlParser(svg).Document();
  CollectElements(*doc.root, &doc.elements);
  for (const XmlElement* e : doc.elements) {
    if (e->attributes.count("id")) doc.by_id[e->attributes.at("id")] = e;
    if (e->name == "text") doc.all_text += e->text + "\n";
  }
  return doc;
}

TEST(FingerPart, XmlCheckerRejectsMalformedDocuments) {
  EXPECT_NO_THROW(XmlParser("<a x=\"1\"><b/>t &amp; u<!-- c --></a>").Document());
  EXPECT_THROW(XmlParser("<a><b></a>").Document(), std::runtime_error);
  EXPECT_THROW(XmlParser("<a x=1/>").Document(), std::runtime_error);
  EXPECT_THROW(XmlParser("<a x=\"1\" x=\"2\"/>").Document(), std::runtime_error);
  EXPECT_THROW(XmlParser("<a>&nbsp;</a>").Document(), std::runtime_error);
  EXPECT_THROW(XmlParser("<a>x < y</a>").Document(), std::runtime_error);
  EXPECT_THROW(XmlParser("<a/><b/>").Document(), std::runtime_error);
  EXPECT_THROW(XmlParser("<a>").Document(), std::runtime_error);
}

void ExpectSvgCarriesDesign(const FingerPart& p, const std::string& expected_mm_texts) {
  const std::string title = "Finger <A & B>";
  SvgDocument doc;
  ASSERT_NO_THROW(doc = ParseSvg(PartToSvg(p, title)));
  const XmlElement& svg = *doc.root;
  ASSERT_EQ(svg.name, "svg");
  ASSERT_TRUE(svg.attributes.count("width"));
  ASSERT_TRUE(svg.attributes.count("height"));
  ASSERT_TRUE(svg.attributes.count("viewBox"));
  EXPECT_EQ(svg.attributes.at("xmlns"), "http://www.w3.org/2000/svg");
  // Both sides are the same SvgCanvas::N text of the same value: equal;
  // 1e-9 mm only absorbs the parse.
  constexpr double kSameText_mm = 1e-9;
  // 1 user unit = 1 mm: width/height in mm equal the viewBox size.
  std::istringstream view_box(svg.attributes.at("viewBox"));
  double vx, vy, vw, vh;
  ASSERT_TRUE(view_box >> vx >> vy >> vw >> vh);
  EXPECT_EQ(vx, 0.0);
  EXPECT_EQ(vy, 0.0);
  const std::string& width = svg.attributes.at("width");
  const std::string& height = svg.attributes.at("height");
  EXPECT_EQ(width.substr(width.size() - 2), "mm");
  EXPECT_EQ(height.substr(height.size() - 2), "mm");
  EXPECT_NEAR(std::stod(width), vw, kSameText_mm);
  EXPECT_NEAR(std::stod(height), vh, kSameText_mm);

  // Dimension texts in mm.
  std::istringstream expected(expected_mm_texts);
  std::string wanted;
  while (std::getline(expected, wanted)) {
    EXPECT_NE(doc.all_text.find(wanted), std::string::npos) << wanted << "\nin:\n" << doc.all_text;
  }
  EXPECT_NE(doc.all_text.find(title), std::string::npos);  // escaped, decoded back
  EXPECT_NE(doc.all_text.find("thickness drawn"), std::string::npos);
  EXPECT_NE(doc.all_text.find("CLAMP"), std::string::npos);
  EXPECT_NE(doc.all_text.find("material: " + p.material), std::string::npos);

  // Geometry in mm.
  const double lc = p.clamp_length * 1e3, lt = (p.clamp_length + p.free_length) * 1e3;
  const double b = p.width * 1e3, h = p.thickness * 1e3;
  const XmlElement& top = *doc.by_id.at("top-outline");
  EXPECT_NEAR(Attribute(top, "width"), lt, kSvgThreeDecimals_mm);
  EXPECT_NEAR(Attribute(top, "height"), b, kSvgThreeDecimals_mm);
  const XmlElement& clamp = *doc.by_id.at("top-clamp");
  EXPECT_NEAR(Attribute(clamp, "x"), Attribute(top, "x"), kSameText_mm);
  EXPECT_NEAR(Attribute(clamp, "width"), lc, kSvgThreeDecimals_mm);
  EXPECT_EQ(clamp.attributes.at("fill"), "url(#hatch)");
  const XmlElement& contact = *doc.by_id.at("top-contact");
  EXPECT_NEAR(Attribute(contact, "cx") - Attribute(top, "x"), lc + p.contact_position * 1e3,
              kSvgThreeDecimals_mm);
  EXPECT_NEAR(Attribute(contact, "cy") - Attribute(top, "y"), 0.5 * b, kSvgThreeDecimals_mm);
  const XmlElement& side = *doc.by_id.at("side-outline");
  EXPECT_NEAR(Attribute(side, "width"), lt, kSvgThreeDecimals_mm);
  // The drawn height's 3 decimals over h = 2.34 mm: < 3e-4 of the scale.
  constexpr double kDrawnScale = 1e-3;
  const double exaggeration = Attribute(side, "height") / h;
  EXPECT_GE(exaggeration, 1.0 - 1e-6);
  EXPECT_NEAR(exaggeration, std::round(exaggeration), kDrawnScale);
  EXPECT_NE(doc.all_text.find("thickness drawn \u00d7" +
                              std::to_string(static_cast<int>(std::round(exaggeration)))),
            std::string::npos);
  // Every element lies within the viewBox (spot check of the outlines).
  EXPECT_LE(Attribute(top, "x") + Attribute(top, "width"), vw);
  EXPECT_LE(Attribute(*doc.by_id.at("title-block"), "y") +
                Attribute(*doc.by_id.at("title-block"), "height"),
            vh);
  // Dimension lines carry arrows.
  int arrowed = 0;
  for (const XmlElement* e : doc.elements) {
    if (e->name == "line" && e->attributes.count("marker-end")) ++arrowed;
  }
  EXPECT_GE(arrowed, 5);
}

TEST(FingerPart, SvgIsWellFormedAndDimensioned) {
  ExpectSvgCarriesDesign(PaperPart(),
                         "L = 170 mm\na = 150 mm\nb = 40 mm\nh = 2.34 mm\nclamp 30 mm\n"
                         "contact a = 150 mm\ntotal 200 mm\nb \u00d7 h = 40 \u00d7 2.34 mm");
  ExpectSvgCarriesDesign(ThinPart(),
                         "L = 120 mm\na = 95 mm\nb = 25 mm\nh = 0.5 mm\nclamp 20 mm\n"
                         "contact a = 95 mm\ntotal 140 mm");
}

// ------------------------------------------------------------ DXF

struct DxfPair {
  int code;
  std::string value;
};

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::vector<DxfPair> ParseDxfPairs(const std::string& dxf) {
  std::vector<std::string> lines;
  std::istringstream in(dxf);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  if (lines.size() % 2 != 0) throw std::runtime_error("odd number of lines");
  std::vector<DxfPair> pairs;
  for (size_t i = 0; i < lines.size(); i += 2) {
    const std::string code = Trim(lines[i]);
    char* end = nullptr;
    const long value = std::strtol(code.c_str(), &end, 10);
    if (code.empty() || *end != '\0') {
      throw std::runtime_error("group code is not an integer at line " + std::to_string(i + 1) +
                               ": '" + lines[i] + "'");
    }
    pairs.push_back({static_cast<int>(value), Trim(lines[i + 1])});
  }
  return pairs;
}

struct DxfEntity {
  std::string type;
  std::multimap<int, std::string> groups;
  double Get(int code) const { return std::stod(groups.find(code)->second); }
  std::string Str(int code) const { return groups.find(code)->second; }
};

struct DxfDocument {
  std::vector<std::string> sections;
  std::vector<DxfPair> header;
  std::vector<DxfPair> tables;
  std::vector<DxfEntity> entities;
};

DxfDocument ParseDxf(const std::string& text) {
  const std::vector<DxfPair> pairs = ParseDxfPairs(text);
  DxfDocument doc;
  size_t i = 0;
  while (i < pairs.size()) {
    if (pairs[i].code == 0 && pairs[i].value == "EOF") {
      if (i + 1 != pairs.size()) throw std::runtime_error("content after EOF");
      return doc;
    }
    if (pairs[i].code != 0 || pairs[i].value != "SECTION") {
      throw std::runtime_error("expected 0/SECTION, got " + pairs[i].value);
    }
    if (i + 1 >= pairs.size() || pairs[i + 1].code != 2) {
      throw std::runtime_error("SECTION without a 2/name");
    }
    const std::string name = pairs[i + 1].value;
    doc.sections.push_back(name);
    i += 2;
    std::vector<DxfPair> body;
    while (i < pairs.size() && !(pairs[i].code == 0 && pairs[i].value == "ENDSEC")) {
      if (pairs[i].code == 0 && pairs[i].value == "SECTION") {
        throw std::runtime_error("SECTION inside " + name);
      }
      body.push_back(pairs[i++]);
    }
    if (i == pairs.size()) throw std::runtime_error("section " + name + " without ENDSEC");
    ++i;  // ENDSEC
    if (name == "HEADER") doc.header = body;
    if (name == "TABLES") doc.tables = body;
    if (name == "ENTITIES") {
      for (const DxfPair& p : body) {
        if (p.code == 0) {
          doc.entities.push_back({p.value, {}});
        } else {
          if (doc.entities.empty()) throw std::runtime_error("group before the first entity");
          doc.entities.back().groups.emplace(p.code, p.value);
        }
      }
    }
  }
  throw std::runtime_error("no EOF");
}

void ExpectDxfCarriesDesign(const FingerPart& p) {
  DxfDocument doc;
  ASSERT_NO_THROW(doc = ParseDxf(PartToDxf(p)));
  EXPECT_EQ(doc.sections, (std::vector<std::string>{"HEADER", "TABLES", "ENTITIES"}));

  // $INSUNITS = 4 (mm).
  bool insunits = false;
  for (size_t i = 0; i + 1 < doc.header.size(); ++i) {
    if (doc.header[i].code == 9 && doc.header[i].value == "$INSUNITS") {
      EXPECT_EQ(doc.header[i + 1].code, 70);
      EXPECT_EQ(doc.header[i + 1].value, "4");
      insunits = true;
    }
  }
  EXPECT_TRUE(insunits);

  // The LAYER table has the six layers; TABLE/ENDTAB balance.
  std::set<std::string> layers;
  int open_tables = 0;
  for (size_t i = 0; i < doc.tables.size(); ++i) {
    const DxfPair& t = doc.tables[i];
    if (t.code == 0 && t.value == "TABLE") ++open_tables;
    if (t.code == 0 && t.value == "ENDTAB") --open_tables;
    EXPECT_GE(open_tables, 0);
    if (t.code == 0 && t.value == "LAYER" && i + 1 < doc.tables.size()) {
      EXPECT_EQ(doc.tables[i + 1].code, 2);
      layers.insert(doc.tables[i + 1].value);
    }
  }
  EXPECT_EQ(open_tables, 0);
  EXPECT_EQ(layers, (std::set<std::string>{"OUTLINE", "CLAMP", "CONTACT", "DIMENSIONS", "TEXT",
                                           "VIOLATION"}));

  const double lc = p.clamp_length * 1e3, lt = (p.clamp_length + p.free_length) * 1e3;
  // The paper part's DXF values (30, 180, 20 mm) are short decimals that
  // "%.10g" (cli/part_writers.cpp) writes exactly: only the mm conversion's
  // round-off is left. Not a bound for any part: 10 digits of 180 mm allow
  // 5e-8 mm.
  constexpr double kDxfShortDecimals_mm = 1e-9;
  const double b = p.width * 1e3, a = p.contact_position * 1e3;
  std::vector<const DxfEntity*> outline, clamp, circles;
  std::string texts;
  for (const DxfEntity& e : doc.entities) {
    ASSERT_EQ(e.groups.count(8), 1u) << e.type << " without a layer";
    EXPECT_TRUE(layers.count(e.Str(8))) << e.Str(8);
    if (e.type == "LINE" && e.Str(8) == "OUTLINE") outline.push_back(&e);
    if (e.type == "LINE" && e.Str(8) == "CLAMP") clamp.push_back(&e);
    if (e.type == "CIRCLE") circles.push_back(&e);
    if (e.type == "TEXT") texts += e.Str(1) + "\n";
  }
  // Outline: a closed axis-parallel rectangle 0..lt by 0..b.
  ASSERT_EQ(outline.size(), 4u);
  std::multiset<std::pair<double, double>> starts, ends;
  for (const DxfEntity* e : outline) {
    const double x1 = e->Get(10), y1 = e->Get(20), x2 = e->Get(11), y2 = e->Get(21);
    EXPECT_TRUE(x1 == x2 || y1 == y2) << "not axis-parallel";
    for (double x : {x1, x2}) EXPECT_TRUE(std::fabs(x) < 1e-9 || std::fabs(x - lt) < 1e-9) << x;
    for (double y : {y1, y2}) EXPECT_TRUE(std::fabs(y) < 1e-9 || std::fabs(y - b) < 1e-9) << y;
    const double length = std::hypot(x2 - x1, y2 - y1);
    EXPECT_TRUE(std::fabs(length - lt) < 1e-9 || std::fabs(length - b) < 1e-9) << length;
    starts.insert({x1, y1});
    ends.insert({x2, y2});
  }
  EXPECT_EQ(starts, ends);  // closed
  EXPECT_EQ(starts.size(), 4u);
  // Clamp region: its rectangle reaches x = clamp_length, hatching stays inside.
  double clamp_max_x = 0.0;
  for (const DxfEntity* e : clamp) {
    for (int code : {10, 11}) {
      EXPECT_GE(e->Get(code), -1e-9);
      EXPECT_LE(e->Get(code), lc + 1e-9);
      clamp_max_x = std::max(clamp_max_x, e->Get(code));
    }
    for (int code : {20, 21}) {
      EXPECT_GE(e->Get(code), -1e-9);
      EXPECT_LE(e->Get(code), b + 1e-9);
    }
  }
  EXPECT_GT(clamp.size(), 4u);
  EXPECT_NEAR(clamp_max_x, lc, kDxfShortDecimals_mm);
  // Contact point.
  ASSERT_EQ(circles.size(), 1u);
  EXPECT_EQ(circles[0]->Str(8), "CONTACT");
  EXPECT_NEAR(circles[0]->Get(10), lc + a, kDxfShortDecimals_mm);
  EXPECT_NEAR(circles[0]->Get(20), 0.5 * b, kDxfShortDecimals_mm);
  EXPECT_GT(circles[0]->Get(40), 0.0);
  // Dimension values as text, in mm.
  for (const std::string& wanted :
       {"L = " + std::to_string(static_cast<int>(std::round(p.free_length * 1e3))) + " mm",
        "b = " + std::to_string(static_cast<int>(std::round(b))) + " mm",
        "clamp " + std::to_string(static_cast<int>(std::round(lc))) + " mm"}) {
    EXPECT_NE(texts.find(wanted), std::string::npos) << wanted << "\nin:\n" << texts;
  }
  EXPECT_NE(texts.find("material: " + p.material), std::string::npos);
}

TEST(FingerPart, DxfHasSectionStructureAndDesignDimensions) {
  ExpectDxfCarriesDesign(PaperPart());
  ExpectDxfCarriesDesign(ThinPart());
  const std::string paper = PartToDxf(PaperPart());
  EXPECT_NE(paper.find("a = 150 mm"), std::string::npos);
  EXPECT_NE(paper.find("h = 2.34 mm"), std::string::npos);
  const std::string thin = PartToDxf(ThinPart());
  EXPECT_NE(thin.find("a = 95 mm"), std::string::npos);
  EXPECT_NE(thin.find("h = 0.5 mm"), std::string::npos);
}

TEST(FingerPart, DxfCheckerRejectsBrokenStructure) {
  EXPECT_NO_THROW(ParseDxf("0\nSECTION\n2\nENTITIES\n0\nENDSEC\n0\nEOF\n"));
  EXPECT_THROW(ParseDxf("0\nSECTION\n2\nENTITIES\n0\nEOF\n"), std::runtime_error);
  EXPECT_THROW(ParseDxf("0\nSECTION\n2\nENTITIES\n0\nENDSEC\n"), std::runtime_error);
  EXPECT_THROW(ParseDxf("x\nSECTION\n0\nEOF\n"), std::runtime_error);
  EXPECT_THROW(ParseDxf("0\nSECTION\n2\n"), std::runtime_error);
}

// ------------------------------------------------------------ STL

using Vec3 = std::array<double, 3>;

struct StlFacet {
  Vec3 normal;
  std::array<Vec3, 3> vertices;
};

std::vector<StlFacet> ParseAsciiStl(const std::string& stl) {
  std::istringstream in(stl);
  std::string word, name;
  auto expect = [&](const std::string& wanted) {
    if (!(in >> word) || word != wanted) {
      throw std::runtime_error("expected '" + wanted + "', got '" + word + "'");
    }
  };
  auto vec = [&]() {
    Vec3 v;
    for (double& c : v) {
      if (!(in >> c)) throw std::runtime_error("expected a number");
    }
    return v;
  };
  expect("solid");
  std::getline(in, name);
  std::vector<StlFacet> facets;
  while (in >> word) {
    if (word == "endsolid") {
      std::string end_name;
      std::getline(in, end_name);
      if (Trim(end_name) != Trim(name)) throw std::runtime_error("endsolid name differs");
      if (in >> word) throw std::runtime_error("content after endsolid");
      return facets;
    }
    if (word != "facet") throw std::runtime_error("expected 'facet', got '" + word + "'");
    expect("normal");
    StlFacet f;
    f.normal = vec();
    expect("outer");
    expect("loop");
    for (Vec3& v : f.vertices) {
      expect("vertex");
      v = vec();
    }
    expect("endloop");
    expect("endfacet");
    facets.push_back(f);
  }
  throw std::runtime_error("no endsolid");
}

Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

void ExpectStlIsTheStrip(const FingerPart& p) {
  std::vector<StlFacet> facets;
  // STL numbers have 10 significant digits ("%.9e", cli/part_writers.cpp):
  // 5e-10 relative. Unit normals and areas are held to 1e-9, the bounding
  // box to 1e-6 of its size (kept, not derived).
  constexpr double kStlDigits = 1e-9, kStlBoundingBox = 1e-6;
  ASSERT_NO_THROW(facets = ParseAsciiStl(PartToStl(p)));
  ASSERT_EQ(facets.size(), 12u);
  const Vec3 size = {(p.clamp_length + p.free_length) * 1e3, p.width * 1e3, p.thickness * 1e3};
  // Bounding box = (clamp + free length) x width x thickness [mm].
  Vec3 lo = {INFINITY, INFINITY, INFINITY}, hi = {-INFINITY, -INFINITY, -INFINITY};
  for (const StlFacet& f : facets) {
    for (const Vec3& v : f.vertices) {
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], v[i]);
        hi[i] = std::max(hi[i], v[i]);
      }
    }
  }
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(hi[i] - lo[i], size[i], kStlBoundingBox * size[i]) << i;
  const Vec3 centre = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};

  std::map<std::array<double, 6>, int> directed_edges;
  double area = 0.0;
  for (const StlFacet& f : facets) {
    EXPECT_NEAR(std::sqrt(Dot(f.normal, f.normal)), 1.0, kStlDigits);
    Vec3 centroid{};
    for (const Vec3& v : f.vertices) {
      for (int i = 0; i < 3; ++i) centroid[i] += v[i] / 3.0;
    }
    EXPECT_GT(Dot(f.normal, Sub(centroid, centre)), 0.0) << "normal points inward";
    // Counter-clockwise seen from outside: the winding's normal is the stated one.
    const Vec3 n = Cross(Sub(f.vertices[1], f.vertices[0]), Sub(f.vertices[2], f.vertices[0]));
    const double twice_area = std::sqrt(Dot(n, n));
    ASSERT_GT(twice_area, 0.0) << "degenerate facet";
    EXPECT_NEAR(Dot(n, f.normal) / twice_area, 1.0, kStlDigits) << "winding disagrees with normal";
    area += 0.5 * twice_area;
    for (int i = 0; i < 3; ++i) {
      const Vec3& a = f.vertices[i];
      const Vec3& b = f.vertices[(i + 1) % 3];
      ++directed_edges[{a[0], a[1], a[2], b[0], b[1], b[2]}];
    }
  }
  // Closed and consistently oriented: every edge is used once in each direction.
  EXPECT_EQ(directed_edges.size(), 36u);
  for (const auto& [edge, count] : directed_edges) {
    EXPECT_EQ(count, 1);
    const std::array<double, 6> reverse = {edge[3], edge[4], edge[5], edge[0], edge[1], edge[2]};
    EXPECT_EQ(directed_edges.count(reverse), 1u) << "edge without its opposite";
  }
  EXPECT_NEAR(area, 2.0 * (size[0] * size[1] + size[1] * size[2] + size[0] * size[2]),
              kStlDigits * size[0] * size[1]);
}

TEST(FingerPart, ConstraintsAreShownAndAViolationIsRed) {
  FingerPart p = PaperPart();
  p.constraints = {{"stress_safety_factor >= 1.5", "stress_safety_factor", 1.66, 1.5, true},
                   {"deflection_ratio <= 0.15", "deflection_ratio", 0.152, 0.15, false}};
  const nlohmann::json j = PartToJsonValue(p);
  ASSERT_EQ(j["constraints"].size(), 2u);
  EXPECT_EQ(j["constraints"][1]["constraint"], "deflection_ratio <= 0.15");
  EXPECT_EQ(j["constraints"][1]["satisfied"], false);
  EXPECT_DOUBLE_EQ(j["constraints"][1]["value"].get<double>(), 0.152);
  const std::string svg = PartToSvg(p, "t");
  const auto violated = svg.find("class=\"constraint-violated\" fill=\"red\"");
  ASSERT_NE(violated, std::string::npos);
  EXPECT_NE(svg.find("VIOLATED  deflection_ratio &lt;= 0.15  (value 0.152)", violated),
            std::string::npos);
  EXPECT_NE(svg.find("class=\"constraint-ok\""), std::string::npos);
  EXPECT_EQ(svg.find("class=\"constraint-ok\" fill=\"red\""), std::string::npos);
  // DXF: the violated one on the red layer (ACI 1), the other as plain text.
  const DxfDocument doc = ParseDxf(PartToDxf(p));
  std::string red, plain;
  for (const DxfEntity& e : doc.entities) {
    if (e.type != "TEXT") continue;
    (e.Str(8) == "VIOLATION" ? red : plain) += e.Str(1) + "\n";
  }
  EXPECT_NE(red.find("VIOLATED  deflection_ratio <= 0.15"), std::string::npos) << red;
  EXPECT_NE(plain.find("ok        stress_safety_factor >= 1.5"), std::string::npos);
  EXPECT_EQ(plain.find("deflection_ratio <= 0.15"), std::string::npos);
  // Without constraints nothing of the kind is drawn.
  EXPECT_EQ(PartToSvg(PaperPart(), "t").find("constraints-block"), std::string::npos);
}

TEST(FingerPart, StlIsAClosedBoxOfTheStrip) {
  ExpectStlIsTheStrip(PaperPart());
  ExpectStlIsTheStrip(ThinPart());
}

}  // namespace
}  // namespace dribble
