#pragma once
/// A small document model for `dribble report`: headings, paragraphs, lists,
/// tables and figures built once and rendered both as Markdown and as a
/// self-contained HTML page, so the two pages cannot drift apart.
#include <string>
#include <utility>
#include <vector>

namespace dribble {

/// A run of text inside a paragraph, list item or table cell.
struct Inline {
  /// kAlert: a violation or failure, bold and red in HTML, bold in Markdown.
  enum class Kind { kText, kCode, kStrong, kLink, kAlert };
  Kind kind = Kind::kText;
  std::string text;
  std::string href;  ///< kLink only: a relative path or URL
};

using Line = std::vector<Inline>;

inline Inline Text(std::string text) { return {Inline::Kind::kText, std::move(text), ""}; }
inline Inline Code(std::string text) { return {Inline::Kind::kCode, std::move(text), ""}; }
inline Inline Strong(std::string text) { return {Inline::Kind::kStrong, std::move(text), ""}; }
inline Inline Alert(std::string text) { return {Inline::Kind::kAlert, std::move(text), ""}; }
inline Inline Link(std::string text, std::string href) {
  return {Inline::Kind::kLink, std::move(text), std::move(href)};
}

/// Standard base64 (RFC 4648, section 4, with padding).
std::string Base64(const std::string& bytes);

/// The file as a data: URI (RFC 2397), "data:image/png;base64,..." for a
/// .png, "data:image/svg+xml;base64,..." for a .svg,
/// "data:image/gif;base64,..." for a .gif (the animation); empty when the file
/// cannot be read or is of another kind.
std::string DataUri(const std::string& path);

class ReportDocument {
 public:
  /// level 1 (page title) to 3.
  void Heading(int level, const std::string& text);
  void Paragraph(const Line& line);
  void Bullets(const std::vector<Line>& items);
  /// Every row has as many cells as `header`.
  void Table(const std::vector<std::string>& header, const std::vector<std::vector<Line>>& rows);
  /// An image (`src` relative to the page) with its caption below. With
  /// `inline_src` (a data: URI, see DataUri) the HTML page carries the image
  /// itself instead of pointing at `src`, so it stands alone; the Markdown
  /// page still links `src`.
  void Figure(const std::string& src, const Line& caption, const std::string& inline_src = "");

  std::string ToMarkdown() const;
  /// A complete HTML5 page with `title` in <title>.
  std::string ToHtml(const std::string& title) const;
  /// Every link target and image source, in order: what must exist beside
  /// the page.
  std::vector<std::string> References() const;

 private:
  enum class Kind { kHeading, kParagraph, kBullets, kTable, kFigure };
  struct Block {
    Kind kind = Kind::kParagraph;
    int level = 0;
    std::string text;                     // heading text, figure src
    std::string inline_src;               // figure: data: URI for the HTML page, or empty
    std::vector<Line> lines;              // paragraph (1), bullets, figure caption (1)
    std::vector<std::string> header;      // table
    std::vector<std::vector<Line>> rows;  // table
  };
  std::vector<Block> blocks_;
};

}  // namespace dribble
