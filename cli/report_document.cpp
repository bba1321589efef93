#include "cli/report_document.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace dribble {

namespace {

// Backslash-escapes the characters Markdown would read as markup, so a
// metric name such as peak_hand_force is not turned into emphasis and a '|'
// does not split a table cell.
std::string MarkdownText(const std::string& text) {
  std::string s;
  for (char c : text) {
    if (c == '\\' || c == '*' || c == '_' || c == '[' || c == ']' || c == '`' || c == '|' ||
        c == '<' || c == '>' || c == '#') {
      s += '\\';
    }
    s += c;
  }
  return s;
}

// Link targets: spaces and parentheses would end a Markdown link early.
std::string MarkdownHref(const std::string& href) {
  std::string s;
  for (char c : href) {
    if (c == ' ')
      s += "%20";
    else if (c == '(')
      s += "%28";
    else if (c == ')')
      s += "%29";
    else
      s += c;
  }
  return s;
}

std::string MarkdownCode(const std::string& text) {
  // A code span cannot hold its own delimiter: widen it when the text has one.
  const std::string fence = text.find('`') == std::string::npos ? "`" : "`` ";
  const std::string close = fence == "`" ? "`" : " ``";
  std::string body = text;
  for (char& c : body) {
    if (c == '|') c = '/';  // a '|' would split a table cell even inside code
  }
  return fence + body + close;
}

std::string MarkdownLine(const Line& line) {
  std::string s;
  for (const Inline& part : line) {
    switch (part.kind) {
      case Inline::Kind::kText:
        s += MarkdownText(part.text);
        break;
      case Inline::Kind::kCode:
        s += MarkdownCode(part.text);
        break;
      case Inline::Kind::kStrong:
      case Inline::Kind::kAlert:
        s += "**" + MarkdownText(part.text) + "**";
        break;
      case Inline::Kind::kLink:
        s += "[" + MarkdownText(part.text) + "](" + MarkdownHref(part.href) + ")";
        break;
    }
  }
  return s;
}

std::string HtmlEscape(const std::string& text) {
  std::string s;
  for (char c : text) {
    switch (c) {
      case '&':
        s += "&amp;";
        break;
      case '<':
        s += "&lt;";
        break;
      case '>':
        s += "&gt;";
        break;
      case '"':
        s += "&quot;";
        break;
      default:
        s += c;
    }
  }
  return s;
}

std::string HtmlLine(const Line& line) {
  std::string s;
  for (const Inline& part : line) {
    switch (part.kind) {
      case Inline::Kind::kText:
        s += HtmlEscape(part.text);
        break;
      case Inline::Kind::kCode:
        s += "<code>" + HtmlEscape(part.text) + "</code>";
        break;
      case Inline::Kind::kStrong:
        s += "<strong>" + HtmlEscape(part.text) + "</strong>";
        break;
      case Inline::Kind::kAlert:
        s += "<strong class=\"alert\">" + HtmlEscape(part.text) + "</strong>";
        break;
      case Inline::Kind::kLink:
        s += "<a href=\"" + HtmlEscape(part.href) + "\">" + HtmlEscape(part.text) + "</a>";
        break;
    }
  }
  return s;
}

// The caption's words up to its first link: a link's text ("SVG") says
// nothing about the image.
std::string AltText(const Line& caption) {
  std::string alt;
  for (const Inline& part : caption) {
    if (part.kind == Inline::Kind::kLink) break;
    alt += part.text;
  }
  while (!alt.empty() && (alt.back() == ' ' || alt.back() == ',')) alt.pop_back();
  return alt;
}

constexpr const char* kStyle =
    "body{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em;line-height:1.4}"
    "table{border-collapse:collapse;margin:0.5em 0}"
    "th,td{border:1px solid #bbb;padding:0.2em 0.6em;text-align:left}"
    "th{background:#eee}code{background:#f4f4f4;padding:0 0.2em}"
    "figure{margin:1em 0}img{max-width:100%;border:1px solid #ddd}"
    "figcaption{font-size:0.9em;color:#444}.alert{color:#c00}";

}  // namespace

void ReportDocument::Heading(int level, const std::string& text) {
  Block b;
  b.kind = Kind::kHeading;
  b.level = level < 1 ? 1 : (level > 3 ? 3 : level);
  b.text = text;
  blocks_.push_back(b);
}

void ReportDocument::Paragraph(const Line& line) {
  Block b;
  b.kind = Kind::kParagraph;
  b.lines = {line};
  blocks_.push_back(b);
}

void ReportDocument::Bullets(const std::vector<Line>& items) {
  if (items.empty()) return;
  Block b;
  b.kind = Kind::kBullets;
  b.lines = items;
  blocks_.push_back(b);
}

void ReportDocument::Table(const std::vector<std::string>& header,
                           const std::vector<std::vector<Line>>& rows) {
  if (rows.empty()) return;
  Block b;
  b.kind = Kind::kTable;
  b.header = header;
  b.rows = rows;
  blocks_.push_back(b);
}

std::string Base64(const std::string& bytes) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    const bool two = i + 1 < bytes.size();
    if (two) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += two ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string DataUri(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  const char* type = ext == ".png"   ? "image/png"
                     : ext == ".svg" ? "image/svg+xml"
                     : ext == ".gif" ? "image/gif"
                                     : nullptr;
  if (type == nullptr) return "";
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in && !in.eof()) return "";
  return std::string("data:") + type + ";base64," + Base64(bytes.str());
}

void ReportDocument::Figure(const std::string& src, const Line& caption,
                            const std::string& inline_src) {
  Block b;
  b.kind = Kind::kFigure;
  b.text = src;
  b.inline_src = inline_src;
  b.lines = {caption};
  blocks_.push_back(b);
}

std::string ReportDocument::ToMarkdown() const {
  std::ostringstream md;
  for (const Block& b : blocks_) {
    switch (b.kind) {
      case Kind::kHeading:
        md << std::string(b.level, '#') << ' ' << MarkdownText(b.text) << "\n\n";
        break;
      case Kind::kParagraph:
        md << MarkdownLine(b.lines[0]) << "\n\n";
        break;
      case Kind::kBullets:
        for (const Line& item : b.lines) md << "- " << MarkdownLine(item) << "\n";
        md << "\n";
        break;
      case Kind::kTable:
        md << '|';
        for (const std::string& h : b.header) md << ' ' << MarkdownText(h) << " |";
        md << "\n|";
        for (std::size_t i = 0; i < b.header.size(); ++i) md << "---|";
        md << '\n';
        for (const auto& row : b.rows) {
          md << '|';
          for (const Line& cell : row) md << ' ' << MarkdownLine(cell) << " |";
          md << '\n';
        }
        md << '\n';
        break;
      case Kind::kFigure: {
        const std::string alt = AltText(b.lines[0]);
        md << "![" << MarkdownText(alt) << "](" << MarkdownHref(b.text) << ")\n\n"
           << '*' << MarkdownLine(b.lines[0]) << "*\n\n";
        break;
      }
    }
  }
  return md.str();
}

std::string ReportDocument::ToHtml(const std::string& title) const {
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
       << HtmlEscape(title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n";
  for (const Block& b : blocks_) {
    switch (b.kind) {
      case Kind::kHeading:
        html << "<h" << b.level << '>' << HtmlEscape(b.text) << "</h" << b.level << ">\n";
        break;
      case Kind::kParagraph:
        html << "<p>" << HtmlLine(b.lines[0]) << "</p>\n";
        break;
      case Kind::kBullets:
        html << "<ul>\n";
        for (const Line& item : b.lines) html << "<li>" << HtmlLine(item) << "</li>\n";
        html << "</ul>\n";
        break;
      case Kind::kTable:
        html << "<table>\n<tr>";
        for (const std::string& h : b.header) html << "<th>" << HtmlEscape(h) << "</th>";
        html << "</tr>\n";
        for (const auto& row : b.rows) {
          html << "<tr>";
          for (const Line& cell : row) html << "<td>" << HtmlLine(cell) << "</td>";
          html << "</tr>\n";
        }
        html << "</table>\n";
        break;
      case Kind::kFigure: {
        const std::string alt = AltText(b.lines[0]);
        html << "<figure><img src=\"" << HtmlEscape(b.inline_src.empty() ? b.text : b.inline_src)
             << "\" alt=\"" << HtmlEscape(alt) << "\"><figcaption>" << HtmlLine(b.lines[0])
             << "</figcaption></figure>\n";
        break;
      }
    }
  }
  html << "</body>\n</html>\n";
  return html.str();
}

std::vector<std::string> ReportDocument::References() const {
  std::vector<std::string> refs;
  auto from_line = [&refs](const Line& line) {
    for (const Inline& part : line) {
      if (part.kind == Inline::Kind::kLink) refs.push_back(part.href);
    }
  };
  for (const Block& b : blocks_) {
    if (b.kind == Kind::kFigure) refs.push_back(b.text);
    for (const Line& line : b.lines) from_line(line);
    for (const auto& row : b.rows) {
      for (const Line& cell : row) from_line(cell);
    }
  }
  return refs;
}

}  // namespace dribble
