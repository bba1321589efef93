#include "cli/part_writers.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <vector>

#include "model/core/validation.h"

namespace dribble {

namespace {

/// One number of the part, with its JSON/CSV key and SI unit.
struct PartField {
  const char* key;
  double value;
  const char* unit;
};

std::vector<PartField> NumericFields(const FingerPart& p) {
  return {
      {"youngs_modulus", p.youngs_modulus, "Pa"},
      {"density", p.density, "kg/m^3"},
      {"yield_strength", p.yield_strength, "Pa"},
      {"fatigue_strength", p.fatigue_strength, "Pa"},
      {"width", p.width, "m"},
      {"thickness", p.thickness, "m"},
      {"free_length", p.free_length, "m"},
      {"mount_dx", p.mount_dx, "m"},
      {"mount_dz", p.mount_dz, "m"},
      {"contact_position", p.contact_position, "m"},
      {"clamp_length", p.clamp_length, "m"},
      {"area_moment", p.area_moment, "m^4"},
      {"stiffness_at_contact", p.stiffness_at_contact, "N/m"},
      {"first_natural_frequency", p.first_natural_frequency, "Hz"},
      {"mass", p.mass, "kg"},
      {"peak_force", p.peak_force, "N"},
      {"max_stress", p.max_stress, "Pa"},
      {"stress_safety_factor", p.stress_safety_factor, "1"},
      {"deflection_at_peak_force", p.deflection_at_peak_force, "m"},
  };
}

// `value` with at most `decimals` decimals, trailing zeros dropped ("2.34", "170").
std::string Fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string text = buffer;
  if (text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  if (text == "-0") text = "0";
  return text;
}

// A length [m] as mm text, to the micrometre.
std::string Mm(double metres) { return Fixed(metres * 1e3, 3); }

// `digits` significant digits, "n/a" when not finite.
std::string Sig(double value, int digits) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

// Whether `text` of `height` fits between the arrows of a dimension `span` long
// (about 0.6 height a character in a sans-serif font).
bool FitsBetweenArrows(const std::string& text, double height, double span) {
  return 0.6 * height * static_cast<double>(text.size()) + 8.0 <= span;
}

// The numbers of the title block / DXF notes, as text lines.
struct PartSummary {
  std::vector<std::string> design;   // material, geometry
  std::vector<std::string> derived;  // K, stress, f1, mass
};

PartSummary Summarise(const FingerPart& p, const std::string& times, const std::string& sigma,
                      const std::string& rho) {
  PartSummary s;
  s.design = {
      "material: " + p.material,
      "E = " + Sig(p.youngs_modulus * 1e-9, 4) + " GPa, " + rho + " = " + Sig(p.density, 4) +
          " kg/m^3",
      "b " + times + " h = " + Mm(p.width) + " " + times + " " + Mm(p.thickness) + " mm",
      "L = " + Mm(p.free_length) + " mm, a = " + Mm(p.contact_position) + " mm, clamp " +
          Mm(p.clamp_length) + " mm",
      "mount dx = " + Mm(p.mount_dx) + " mm, dz = " + Mm(p.mount_dz) + " mm",
  };
  s.derived = {
      "K = " + Sig(p.stiffness_at_contact * 1e-3, 4) +
          " kN/m at a, I_y = " + Sig(p.area_moment, 4) + " m^4",
      sigma + "_max = " + Sig(p.max_stress * 1e-6, 4) + " MPa (yield " +
          Sig(p.yield_strength * 1e-6, 4) + " MPa), SF = " + Sig(p.stress_safety_factor, 3),
      "f1 = " + Sig(p.first_natural_frequency, 4) + " Hz, mass = " + Sig(p.mass * 1e3, 4) +
          " g (free length)",
      "F_peak = " + Sig(p.peak_force, 4) +
          " N, deflection at F_peak = " + Mm(p.deflection_at_peak_force) + " mm",
  };
  return s;
}

// One line per study constraint at the part: "ok       deflection_ratio <=
// 0.15 (value 0.1487)", "VIOLATED ..." when it is not met.
std::string ConstraintLine(const PartConstraint& c) {
  return std::string(c.satisfied ? "ok        " : "VIOLATED  ") + c.label + "  (value " +
         Sig(c.value, 5) + ")";
}

// ---------------------------------------------------------------- SVG

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    const char* entity = c == '&'    ? "&amp;"
                         : c == '<'  ? "&lt;"
                         : c == '>'  ? "&gt;"
                         : c == '"'  ? "&quot;"
                         : c == '\'' ? "&apos;"
                                     : nullptr;
    if (entity != nullptr) {
      out += entity;
    } else {
      out += c;
    }
  }
  return out;
}

/// Builds the SVG body in mm user units.
class SvgCanvas {
 public:
  static std::string N(double v) { return Fixed(v, 3); }

  void Line(double x1, double y1, double x2, double y2, double stroke_width,
            const std::string& extra = "", const std::string& color = "black") {
    body_ << "<line x1=\"" << N(x1) << "\" y1=\"" << N(y1) << "\" x2=\"" << N(x2) << "\" y2=\""
          << N(y2) << "\" stroke=\"" << color << "\" stroke-width=\"" << N(stroke_width) << "\""
          << extra << "/>\n";
  }
  void Rect(double x, double y, double w, double h, const std::string& fill, double stroke_width,
            const std::string& id = "") {
    body_ << "<rect";
    if (!id.empty()) body_ << " id=\"" << id << "\"";
    body_ << " x=\"" << N(x) << "\" y=\"" << N(y) << "\" width=\"" << N(w) << "\" height=\"" << N(h)
          << "\" fill=\"" << fill << "\" stroke=\"black\" stroke-width=\"" << N(stroke_width)
          << "\"/>\n";
  }
  void Circle(double cx, double cy, double r, const std::string& id = "") {
    body_ << "<circle";
    if (!id.empty()) body_ << " id=\"" << id << "\"";
    body_ << " cx=\"" << N(cx) << "\" cy=\"" << N(cy) << "\" r=\"" << N(r)
          << "\" fill=\"none\" stroke=\"red\" stroke-width=\"0.35\"/>\n";
  }
  void Text(double x, double y, const std::string& text, double size,
            const std::string& anchor = "start", const std::string& extra = "") {
    body_ << "<text x=\"" << N(x) << "\" y=\"" << N(y) << "\" font-family=\"sans-serif\" "
          << "font-size=\"" << N(size) << "\" text-anchor=\"" << anchor << "\"" << extra << ">"
          << XmlEscape(text) << "</text>\n";
  }
  /// Horizontal dimension from xa to xb drawn at height y, extension lines from
  /// y_object, the text centred above the line.
  void HorizontalDimension(double xa, double xb, double y, double y_object,
                           const std::string& text) {
    const double dir = y > y_object ? 1.0 : -1.0;
    Line(xa, y_object + dir * kGap, xa, y + dir * kOvershoot, kThin);
    Line(xb, y_object + dir * kGap, xb, y + dir * kOvershoot, kThin);
    Line(xa, y, xb, y, kThin, kArrows);
    if (FitsBetweenArrows(text, kTextSize, xb - xa)) {
      Text(0.5 * (xa + xb), y - 1.0, text, kTextSize, "middle");
    } else {
      Text(xb + kGap + 1.0, y + 0.35 * kTextSize, text, kTextSize);  // beside, on the right
    }
  }
  /// Vertical dimension from ya to yb at x, extension lines from x_object,
  /// the text to the right of the line.
  void VerticalDimension(double ya, double yb, double x, double x_object, const std::string& text) {
    Line(x_object + kGap, ya, x + kOvershoot, ya, kThin);
    Line(x_object + kGap, yb, x + kOvershoot, yb, kThin);
    Line(x, ya, x, yb, kThin, kArrows);
    Text(x + 2.0, 0.5 * (ya + yb) + 0.35 * kTextSize, text, kTextSize);
  }
  /// A dimension too small for arrows inside: arrows point at ya and yb from
  /// outside, text to the right.
  void SmallVerticalDimension(double ya, double yb, double x, double x_object,
                              const std::string& text) {
    Line(x_object + kGap, ya, x + kOvershoot, ya, kThin);
    Line(x_object + kGap, yb, x + kOvershoot, yb, kThin);
    Line(x, ya - 5.0, x, ya, kThin, " marker-end=\"url(#arrow-end)\"");
    Line(x, yb + 5.0, x, yb, kThin, " marker-end=\"url(#arrow-end)\"");
    Line(x, ya, x, yb, kThin);
    Text(x + 2.0, 0.5 * (ya + yb) + 0.35 * kTextSize, text, kTextSize);
  }

  std::string body() const { return body_.str(); }

  static constexpr double kTextSize = 3.5;   // ISO 3098 text height [mm]
  static constexpr double kThin = 0.25;      // dimension line width [mm]
  static constexpr double kOutline = 0.5;    // visible outline width [mm]
  static constexpr double kGap = 1.0;        // extension line gap from the object [mm]
  static constexpr double kOvershoot = 2.0;  // extension line beyond the dimension line [mm]

 private:
  static constexpr const char* kArrows =
      " marker-start=\"url(#arrow-start)\" marker-end=\"url(#arrow-end)\"";
  std::ostringstream body_;
};

constexpr const char* kSvgDefs =
    "<defs>\n"
    "<marker id=\"arrow-end\" viewBox=\"0 0 10 10\" refX=\"10\" refY=\"5\" markerWidth=\"3\" "
    "markerHeight=\"3\" markerUnits=\"userSpaceOnUse\" orient=\"auto\">"
    "<path d=\"M0,1.5 L10,5 L0,8.5 z\" fill=\"black\"/></marker>\n"
    "<marker id=\"arrow-start\" viewBox=\"0 0 10 10\" refX=\"0\" refY=\"5\" markerWidth=\"3\" "
    "markerHeight=\"3\" markerUnits=\"userSpaceOnUse\" orient=\"auto\">"
    "<path d=\"M10,1.5 L0,5 L10,8.5 z\" fill=\"black\"/></marker>\n"
    "<pattern id=\"hatch\" patternUnits=\"userSpaceOnUse\" width=\"2\" height=\"2\" "
    "patternTransform=\"rotate(45)\">"
    "<rect width=\"2\" height=\"2\" fill=\"#e8e8e8\"/>"
    "<line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"2\" stroke=\"black\" stroke-width=\"0.3\"/>"
    "</pattern>\n"
    "</defs>\n";

// Integer factor that draws the thickness at least 4 mm thick.
int ThicknessExaggeration(double thickness_mm) {
  constexpr double kMinimumDrawn = 4.0;  // [mm]
  if (thickness_mm >= kMinimumDrawn) return 1;
  return static_cast<int>(std::ceil(kMinimumDrawn / thickness_mm));
}

// ---------------------------------------------------------------- DXF

/// One DXF group: the code right-aligned in three columns, then the value.
std::string DxfPair(int code, const std::string& value) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%3d\n", code);
  return buffer + value + "\n";
}

/// Collects DXF entities and the drawing's extents.
class DxfEntities {
 public:
  void Line(const char* layer, double x1, double y1, double x2, double y2) {
    Pair(0, "LINE");
    Pair(8, layer);
    Point(10, x1, y1);
    Point(11, x2, y2);
    Extend(x1, y1);
    Extend(x2, y2);
  }
  void Circle(const char* layer, double cx, double cy, double r) {
    Pair(0, "CIRCLE");
    Pair(8, layer);
    Point(10, cx, cy);
    Pair(40, Num(r));
    Extend(cx - r, cy - r);
    Extend(cx + r, cy + r);
  }
  /// Left-justified text with its baseline starting at (x, y).
  void Text(double x, double y, double height, const std::string& text,
            const char* layer = "TEXT") {
    Pair(0, "TEXT");
    Pair(8, layer);
    Point(10, x, y);
    Pair(40, Num(height));
    Pair(1, text);
    Extend(x, y);
    Extend(x + 0.7 * height * static_cast<double>(text.size()), y + height);
  }
  /// Arrowhead (two short lines) with its tip at (x, y), pointing along (ux, uy).
  void Arrowhead(double x, double y, double ux, double uy) {
    constexpr double kLength = 2.5, kHalfWidth = 0.7;           // [mm]
    const double bx = x - kLength * ux, by = y - kLength * uy;  // base centre
    Line("DIMENSIONS", x, y, bx - kHalfWidth * uy, by + kHalfWidth * ux);
    Line("DIMENSIONS", x, y, bx + kHalfWidth * uy, by - kHalfWidth * ux);
  }
  /// Horizontal dimension from xa to xb at height y (extension lines from
  /// y_object), the text centred above it.
  void HorizontalDimension(double xa, double xb, double y, double y_object,
                           const std::string& text) {
    const double dir = y > y_object ? 1.0 : -1.0;
    Line("DIMENSIONS", xa, y_object + dir * 1.0, xa, y + dir * 2.0);
    Line("DIMENSIONS", xb, y_object + dir * 1.0, xb, y + dir * 2.0);
    Line("DIMENSIONS", xa, y, xb, y);
    Arrowhead(xa, y, -1.0, 0.0);
    Arrowhead(xb, y, 1.0, 0.0);
    if (FitsBetweenArrows(text, kTextHeight, xb - xa)) {
      CenteredText(0.5 * (xa + xb), y + 1.0, kTextHeight, text);
    } else {
      Text(xb + 2.0, y + 1.0, kTextHeight, text);  // beside, right of the dimension
    }
  }
  /// Vertical dimension from ya to yb at x (extension lines from x_object),
  /// the text to the right.
  void VerticalDimension(double ya, double yb, double x, double x_object, const std::string& text) {
    Line("DIMENSIONS", x_object + 1.0, ya, x + 2.0, ya);
    Line("DIMENSIONS", x_object + 1.0, yb, x + 2.0, yb);
    Line("DIMENSIONS", x, ya, x, yb);
    Arrowhead(x, ya, 0.0, -1.0);
    Arrowhead(x, yb, 0.0, 1.0);
    Text(x + 2.0, 0.5 * (ya + yb) - 0.5 * kTextHeight, kTextHeight, text);
  }
  void CenteredText(double x, double y, double height, const std::string& text) {
    Text(x - 0.35 * height * static_cast<double>(text.size()), y, height, text);
  }

  static std::string Num(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.10g", v == 0.0 ? 0.0 : v);
    return buffer;
  }

  std::string text() const { return out_.str(); }
  double min_x() const { return min_x_; }
  double min_y() const { return min_y_; }
  double max_x() const { return max_x_; }
  double max_y() const { return max_y_; }

  static constexpr double kTextHeight = 2.5;  // [mm]

 private:
  void Pair(int code, const std::string& value) { out_ << DxfPair(code, value); }
  void Point(int code, double x, double y) {
    Pair(code, Num(x));
    Pair(code + 10, Num(y));
    Pair(code + 20, "0");
  }
  void Extend(double x, double y) {
    min_x_ = std::min(min_x_, x);
    min_y_ = std::min(min_y_, y);
    max_x_ = std::max(max_x_, x);
    max_y_ = std::max(max_y_, y);
  }
  std::ostringstream out_;
  double min_x_ = std::numeric_limits<double>::infinity();
  double min_y_ = std::numeric_limits<double>::infinity();
  double max_x_ = -std::numeric_limits<double>::infinity();
  double max_y_ = -std::numeric_limits<double>::infinity();
};

}  // namespace

// ---------------------------------------------------------------- JSON, CSV

nlohmann::json PartConstraintsToJson(const std::vector<PartConstraint>& constraints) {
  nlohmann::json list = nlohmann::json::array();
  for (const PartConstraint& c : constraints) {
    list.push_back({{"constraint", c.label},
                    {"metric", c.metric},
                    {"value", std::isfinite(c.value) ? nlohmann::json(c.value) : nlohmann::json()},
                    {"bound", c.bound},
                    {"satisfied", c.satisfied}});
  }
  return list;
}

nlohmann::json PartToJsonValue(const FingerPart& part) {
  nlohmann::json json = nlohmann::json::object();
  nlohmann::json units = nlohmann::json::object();
  json["material"] = part.material;
  for (const PartField& f : NumericFields(part)) {
    json[f.key] = std::isfinite(f.value) ? nlohmann::json(f.value) : nlohmann::json(nullptr);
    units[f.key] = f.unit;
  }
  json["units"] = units;
  if (!part.constraints.empty()) json["constraints"] = PartConstraintsToJson(part.constraints);
  return json;
}

std::string PartToJson(const FingerPart& part) { return PartToJsonValue(part).dump(2) + "\n"; }

std::string PartToCsv(const FingerPart& part) {
  std::string material = part.material;
  if (material.find_first_of(",\"\n\r") != std::string::npos) {
    std::string quoted = "\"";
    for (char c : material) quoted += (c == '"') ? std::string("\"\"") : std::string(1, c);
    material = quoted + "\"";
  }
  std::string csv = "key,value,unit\nmaterial," + material + ",\n";
  for (const PartField& f : NumericFields(part)) {
    csv += std::string(f.key) + "," + FormatNumber(f.value) + "," + f.unit + "\n";
  }
  return csv;
}

// ---------------------------------------------------------------- SVG

namespace {

/// The part's lengths in drawing millimetres and where they fall on the sheet.
struct SvgLayout {
  explicit SvgLayout(const FingerPart& part)
      : clamp(part.clamp_length * 1e3),
        total(clamp + part.free_length * 1e3),
        width(part.width * 1e3),
        exaggeration(ThicknessExaggeration(part.thickness * 1e3)),
        drawn_thickness(part.thickness * 1e3 * exaggeration),
        x0(kMargin),
        x_clamp(x0 + clamp),
        x_tip(x0 + total),
        x_contact(x_clamp + part.contact_position * 1e3) {}

  static constexpr double kMargin = 15.0, kJaw = 6.0, kT = SvgCanvas::kTextSize;
  static constexpr double kRow = 4.5, kSmall = 3.0, kColumn = 95.0;  // title block [mm]
  double clamp, total, width;  // clamp and strip lengths, width [mm]
  int exaggeration;            // thickness drawn this many times thicker
  double drawn_thickness;      // [mm]
  double x0, x_clamp, x_tip, x_contact;
  double block_width() const { return std::max(x_tip + 40.0 - x0, 2.0 * kColumn); }
};

// The side view (thickness exaggerated) from height y; returns the y of its
// lowest dimension line.
double DrawSideView(SvgCanvas& c, const FingerPart& part, const SvgLayout& l, double y) {
  constexpr double kT = SvgLayout::kT, kJaw = SvgLayout::kJaw;
  const double hd = l.drawn_thickness;
  y += kT;
  c.Text(l.x0, y, "SIDE VIEW (thickness drawn \u00d7" + std::to_string(l.exaggeration) + ")", kT,
         "start", " font-weight=\"bold\"");
  y += 4.0 + kT;
  c.Text(l.x0 + 0.5 * l.clamp, y, "CLAMP", kT, "middle");
  y += 2.0;
  const double ys = y + kJaw;  // top face of the strip
  c.Rect(l.x0, y, l.clamp, kJaw, "url(#hatch)", SvgCanvas::kThin, "side-clamp-upper");
  c.Rect(l.x0, ys + hd, l.clamp, kJaw, "url(#hatch)", SvgCanvas::kThin, "side-clamp-lower");
  c.Rect(l.x0, ys, l.total, hd, "#cfd8e3", SvgCanvas::kOutline, "side-outline");
  c.Circle(l.x_contact, ys + hd, 1.5, "side-contact");
  c.SmallVerticalDimension(ys, ys + hd, l.x_tip + 8.0, l.x_tip,
                           "h = " + Mm(part.thickness) + " mm");
  double y_dims = ys + hd + kJaw + 4.0 + kT + 1.0;
  c.HorizontalDimension(l.x_clamp, l.x_tip, y_dims, ys + hd, "L = " + Mm(part.free_length) + " mm");
  y_dims += kT + 6.0;
  c.HorizontalDimension(l.x0, l.x_clamp, y_dims, ys + hd + kJaw,
                        "clamp " + Mm(part.clamp_length) + " mm");
  return y_dims;
}

// The contact point's label above the top view, left of the point when it
// would run far past the tip.
void DrawContactLabel(SvgCanvas& c, const FingerPart& part, const SvgLayout& l, double y) {
  const std::string label = "contact a = " + Mm(part.contact_position) + " mm";
  const double label_length = 0.6 * SvgLayout::kT * static_cast<double>(label.size());
  const bool left = l.x_contact + label_length > l.x_tip + 30.0;
  c.Text(l.x_contact + (left ? -1.0 : 1.0), y, label, SvgLayout::kT, left ? "end" : "start",
         " fill=\"red\"");
}

// The top view (to scale) from height y; returns the y of its lowest dimension line.
double DrawTopView(SvgCanvas& c, const FingerPart& part, const SvgLayout& l, double y) {
  constexpr double kT = SvgLayout::kT;
  const double b = l.width, xc = l.x_contact;
  c.Text(l.x0, y, "TOP VIEW (to scale)", kT, "start", " font-weight=\"bold\"");
  y += 4.0 + kT;
  c.Text(l.x0 + 0.5 * l.clamp, y, "CLAMP", kT, "middle");
  DrawContactLabel(c, part, l, y);
  const double yt = y + 5.0;  // top edge of the strip
  c.Rect(l.x0, yt, l.total, b, "#cfd8e3", SvgCanvas::kOutline, "top-outline");
  c.Rect(l.x0, yt, l.clamp, b, "url(#hatch)", SvgCanvas::kThin, "top-clamp");
  const double yc = yt + 0.5 * b, r = std::min(2.0, 0.25 * b);
  c.Line(xc, y + 1.0, xc, yc - r, SvgCanvas::kThin, " stroke-dasharray=\"1,1\"");
  c.Circle(xc, yc, r, "top-contact");
  c.Line(xc - 1.5 * r, yc, xc + 1.5 * r, yc, 0.35, "", "red");
  c.Line(xc, yc - 1.5 * r, xc, yc + 1.5 * r, 0.35, "", "red");
  c.VerticalDimension(yt, yt + b, l.x_tip + 8.0, l.x_tip, "b = " + Mm(part.width) + " mm");
  double y_dims = yt + b + 4.0 + kT + 1.0;
  c.HorizontalDimension(l.x_clamp, xc, y_dims, yt + b, "a = " + Mm(part.contact_position) + " mm");
  y_dims += kT + 6.0;
  c.HorizontalDimension(l.x0, l.x_tip, y_dims, yt + b,
                        "total " + Mm(part.clamp_length + part.free_length) + " mm");
  return y_dims;
}

// The title block (two columns of numbers) from its top; returns its bottom.
double DrawTitleBlock(SvgCanvas& c, const FingerPart& part, const SvgLayout& l,
                      const std::string& title, double top) {
  constexpr double kRow = SvgLayout::kRow;
  const PartSummary s = Summarise(part, "\u00d7", "\u03c3", "\u03c1");
  const double width = l.block_width();
  const size_t rows = std::max(s.design.size(), s.derived.size());
  const double height = 3.0 + 5.0 + kRow * static_cast<double>(rows) + 2.0;
  c.Rect(l.x0, top, width, height, "none", SvgCanvas::kOutline, "title-block");
  c.Text(l.x0 + 2.0, top + 3.0 + 3.5, title, 4.0, "start", " font-weight=\"bold\"");
  const double rows_top = top + 3.0 + 5.0 + kRow;
  for (size_t i = 0; i < s.design.size(); ++i) {
    c.Text(l.x0 + 2.0, rows_top + kRow * static_cast<double>(i), s.design[i], SvgLayout::kSmall);
  }
  for (size_t i = 0; i < s.derived.size(); ++i) {
    c.Text(l.x0 + 2.0 + 0.5 * width, rows_top + kRow * static_cast<double>(i), s.derived[i],
           SvgLayout::kSmall);
  }
  return top + height;
}

// The study's constraints at this part, a violated one in red, below `bottom`;
// returns the new bottom (unchanged when the part has none).
double DrawConstraintsBlock(SvgCanvas& c, const FingerPart& part, const SvgLayout& l,
                            double bottom) {
  if (part.constraints.empty()) return bottom;
  constexpr double kRow = SvgLayout::kRow;
  const double top = bottom + 4.0;
  const double block = 3.0 + 5.0 + kRow * static_cast<double>(part.constraints.size()) + 2.0;
  c.Rect(l.x0, top, l.block_width(), block, "none", SvgCanvas::kOutline, "constraints-block");
  c.Text(l.x0 + 2.0, top + 3.0 + 3.5, "constraints of the study at this part (its own orbit)", 4.0,
         "start", " font-weight=\"bold\"");
  for (std::size_t i = 0; i < part.constraints.size(); ++i) {
    const PartConstraint& pc = part.constraints[i];
    c.Text(l.x0 + 2.0, top + 3.0 + 5.0 + kRow * static_cast<double>(i + 1), ConstraintLine(pc),
           SvgLayout::kSmall, "start",
           pc.satisfied ? " class=\"constraint-ok\""
                        : " class=\"constraint-violated\" fill=\"red\" font-weight=\"bold\"");
  }
  return top + block;
}

// The SVG document around a drawn body of `width` x `height` mm.
std::string SvgDocument(const SvgCanvas& c, double width, double height, const std::string& title) {
  std::ostringstream svg;
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << SvgCanvas::N(width)
      << "mm\" height=\"" << SvgCanvas::N(height) << "mm\" viewBox=\"0 0 " << SvgCanvas::N(width)
      << " " << SvgCanvas::N(height) << "\">\n"
      << "<title>" << XmlEscape(title) << "</title>\n"
      << "<desc>dribble finger part drawing; all dimensions in mm</desc>\n"
      << kSvgDefs << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << c.body() << "</svg>\n";
  return svg.str();
}

}  // namespace

std::string PartToSvg(const FingerPart& part, const std::string& title) {
  const SvgLayout layout(part);
  SvgCanvas c;
  const double side_bottom = DrawSideView(c, part, layout, SvgLayout::kMargin);
  const double top_bottom = DrawTopView(c, part, layout, side_bottom + 10.0 + SvgLayout::kT);
  double bottom = DrawTitleBlock(c, part, layout, title, top_bottom + 10.0);
  bottom = DrawConstraintsBlock(c, part, layout, bottom);
  return SvgDocument(c, layout.x0 + layout.block_width() + SvgLayout::kMargin,
                     bottom + SvgLayout::kMargin, title);
}

// ---------------------------------------------------------------- DXF

namespace {

// The strip's cutting outline and its clamp region, hatched at 45 degrees
// (R12 has no HATCH entity); lengths in mm.
void DrawDxfStrip(DxfEntities& e, double clamp, double total, double width) {
  const double lc = clamp, lt = total, b = width;
  e.Line("OUTLINE", 0, 0, lt, 0);
  e.Line("OUTLINE", lt, 0, lt, b);
  e.Line("OUTLINE", lt, b, 0, b);
  e.Line("OUTLINE", 0, b, 0, 0);
  e.Line("CLAMP", 0, 0, lc, 0);
  e.Line("CLAMP", lc, 0, lc, b);
  e.Line("CLAMP", lc, b, 0, b);
  e.Line("CLAMP", 0, b, 0, 0);
  constexpr double kHatch = 3.0;  // [mm]
  for (double s = kHatch; s < lc + b; s += kHatch) {
    // The line x + y = s, clipped to [0, lc] x [0, b].
    const double x_start = std::max(0.0, s - b), x_end = std::min(lc, s);
    if (x_end - x_start > 1e-9) e.Line("CLAMP", x_start, s - x_start, x_end, s - x_end);
  }
  e.CenteredText(0.5 * lc, b + 3.0, DxfEntities::kTextHeight, "CLAMP");
}

// The top view of the part: strip, contact point and dimensions.
void DrawDxfTopView(DxfEntities& e, const FingerPart& part) {
  const double lc = part.clamp_length * 1e3, lf = part.free_length * 1e3;
  const double lt = lc + lf, b = part.width * 1e3;
  DrawDxfStrip(e, lc, lt, b);
  const double xc = lc + part.contact_position * 1e3, yc = 0.5 * b, r = std::min(2.0, 0.25 * b);
  e.Circle("CONTACT", xc, yc, r);
  e.Line("CONTACT", xc - 1.5 * r, yc, xc + 1.5 * r, yc);
  e.Line("CONTACT", xc, yc - 1.5 * r, xc, yc + 1.5 * r);
  e.Text(xc, b + 3.0, DxfEntities::kTextHeight, "contact a = " + Mm(part.contact_position) + " mm");
  e.HorizontalDimension(lc, lt, -8.0, 0.0, "L = " + Mm(part.free_length) + " mm");
  e.HorizontalDimension(0, lc, -16.0, 0.0, "clamp " + Mm(part.clamp_length) + " mm");
  e.HorizontalDimension(lc, xc, -24.0, 0.0, "a = " + Mm(part.contact_position) + " mm");
  e.HorizontalDimension(0, lt, -32.0, 0.0,
                        "total " + Mm(part.clamp_length + part.free_length) + " mm");
  e.VerticalDimension(0, b, lt + 8.0, lt, "b = " + Mm(part.width) + " mm");
}

// The notes below the view: the title-block numbers and the constraints.
void DrawDxfNotes(DxfEntities& e, const FingerPart& part) {
  const double kH = DxfEntities::kTextHeight;
  const PartSummary s = Summarise(part, "x", "sigma", "rho");
  double y = -42.0;
  e.Text(0, y, kH, "TOP VIEW, units mm; thickness h = " + Mm(part.thickness) + " mm (strip gauge)");
  for (const auto* lines : {&s.design, &s.derived}) {
    for (const std::string& line : *lines) {
      y -= 1.6 * kH;
      e.Text(0, y, kH, line);
    }
  }
  for (const PartConstraint& pc : part.constraints) {
    y -= 1.6 * kH;
    e.Text(0, y, kH, ConstraintLine(pc), pc.satisfied ? "TEXT" : "VIOLATION");
  }
}

// The R12 HEADER section: version, millimetre units and the extents.
std::string DxfHeader(const DxfEntities& e) {
  std::string dxf = DxfPair(0, "SECTION") + DxfPair(2, "HEADER");
  dxf += DxfPair(9, "$ACADVER") + DxfPair(1, "AC1009");
  dxf += DxfPair(9, "$INSUNITS") + DxfPair(70, "4");
  dxf += DxfPair(9, "$EXTMIN") + DxfPair(10, DxfEntities::Num(e.min_x())) +
         DxfPair(20, DxfEntities::Num(e.min_y())) + DxfPair(30, "0");
  dxf += DxfPair(9, "$EXTMAX") + DxfPair(10, DxfEntities::Num(e.max_x())) +
         DxfPair(20, DxfEntities::Num(e.max_y())) + DxfPair(30, "0");
  return dxf + DxfPair(0, "ENDSEC");
}

// The TABLES section: one line type and the drawing's layers.
std::string DxfTables() {
  std::string dxf = DxfPair(0, "SECTION") + DxfPair(2, "TABLES");
  dxf += DxfPair(0, "TABLE") + DxfPair(2, "LTYPE") + DxfPair(70, "1");
  dxf += DxfPair(0, "LTYPE") + DxfPair(2, "CONTINUOUS") + DxfPair(70, "0") +
         DxfPair(3, "Solid line") + DxfPair(72, "65") + DxfPair(73, "0") + DxfPair(40, "0.0");
  dxf += DxfPair(0, "ENDTAB");
  // ACI colours: 7 white/black, 8 grey, 1 red, 3 green.
  const std::array<std::pair<const char*, int>, 6> layers = {{{"OUTLINE", 7},
                                                              {"CLAMP", 8},
                                                              {"CONTACT", 1},
                                                              {"DIMENSIONS", 3},
                                                              {"TEXT", 7},
                                                              {"VIOLATION", 1}}};
  dxf += DxfPair(0, "TABLE") + DxfPair(2, "LAYER") + DxfPair(70, std::to_string(layers.size()));
  for (const auto& [name, color] : layers) {
    dxf += DxfPair(0, "LAYER") + DxfPair(2, name) + DxfPair(70, "0") +
           DxfPair(62, std::to_string(color)) + DxfPair(6, "CONTINUOUS");
  }
  return dxf + DxfPair(0, "ENDTAB") + DxfPair(0, "ENDSEC");
}

}  // namespace

std::string PartToDxf(const FingerPart& part) {
  DxfEntities e;
  DrawDxfTopView(e, part);
  DrawDxfNotes(e, part);
  return DxfHeader(e) + DxfTables() + DxfPair(0, "SECTION") + DxfPair(2, "ENTITIES") + e.text() +
         DxfPair(0, "ENDSEC") + DxfPair(0, "EOF");
}

// ---------------------------------------------------------------- STL

std::string PartToStl(const FingerPart& part) {
  const std::array<double, 3> size = {(part.clamp_length + part.free_length) * 1e3,
                                      part.width * 1e3, part.thickness * 1e3};
  using Vec = std::array<double, 3>;
  auto corner = [&](int axis, int side, int u_bit, int v_bit) {
    // The corner on face (axis, side) at (u_bit, v_bit) in the other two axes.
    Vec p{};
    p[axis] = side * size[axis];
    p[(axis + 1) % 3] = u_bit * size[(axis + 1) % 3];
    p[(axis + 2) % 3] = v_bit * size[(axis + 2) % 3];
    return p;
  };
  auto num = [](double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.9e", v + 0.0);
    return std::string(buffer);
  };
  std::string stl = "solid dribble_finger\n";
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      // (u, v, n) is right-handed, so u -> v is counter-clockwise about +n:
      // reverse the loop on the negative side to keep it counter-clockwise
      // seen from outside.
      std::array<Vec, 4> quad = {corner(axis, side, 0, 0), corner(axis, side, 1, 0),
                                 corner(axis, side, 1, 1), corner(axis, side, 0, 1)};
      if (side == 0) std::swap(quad[1], quad[3]);
      Vec normal{0.0, 0.0, 0.0};
      normal[axis] = side == 1 ? 1.0 : -1.0;
      for (const auto& tri : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
        stl += "  facet normal " + num(normal[0]) + " " + num(normal[1]) + " " + num(normal[2]) +
               "\n    outer loop\n";
        for (int i : tri) {
          stl += "      vertex " + num(quad[i][0]) + " " + num(quad[i][1]) + " " + num(quad[i][2]) +
                 "\n";
        }
        stl += "    endloop\n  endfacet\n";
      }
    }
  }
  stl += "endsolid dribble_finger\n";
  return stl;
}

}  // namespace dribble
