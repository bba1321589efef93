// ReportDocument: one document, rendered as Markdown and as HTML, with the
// text escaped so names and values cannot turn into markup.
#include "cli/report_document.h"

#include <gtest/gtest.h>

namespace dribble {
namespace {

ReportDocument Sample() {
  ReportDocument doc;
  doc.Heading(1, "report: default_1dof");
  doc.Paragraph({Text("peak_hand_force < 200 & *fine*"), Code("a|b"), Strong("stable")});
  doc.Table({"metric", "value"}, {{{Code("max_stress")}, {Text("661 MPa")}},
                                  {{Text("x | y")}, {Link("plots", "plots/a b.png")}}});
  doc.Bullets({{Link("finger.stl", "finger.stl"), Text(": solid")}});
  doc.Figure("plots/forces.png", {Text("contact forces"), Text(", "), Link("SVG", "plots/f.svg")});
  return doc;
}

TEST(ReportDocument, MarkdownEscapesMarkupAndKeepsTablesIntact) {
  const std::string md = Sample().ToMarkdown();
  EXPECT_NE(md.find("# report: default\\_1dof\n"), std::string::npos) << md;
  EXPECT_NE(md.find("peak\\_hand\\_force \\< 200 & \\*fine\\*`a/b`**stable**"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| metric | value |\n|---|---|\n| `max_stress` | 661 MPa |\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| x \\| y | [plots](plots/a%20b.png) |"), std::string::npos) << md;
  EXPECT_NE(md.find("- [finger.stl](finger.stl): solid\n"), std::string::npos) << md;
  EXPECT_NE(md.find("![contact forces](plots/forces.png)\n"), std::string::npos) << md;
}

TEST(ReportDocument, HtmlIsACompletePageWithEscapedText) {
  const std::string html = Sample().ToHtml("a <title>");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<title>a &lt;title&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("<h1>report: default_1dof</h1>"), std::string::npos);
  EXPECT_NE(html.find("<p>peak_hand_force &lt; 200 &amp; *fine*<code>a|b</code>"
                      "<strong>stable</strong></p>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<td><a href=\"plots/a b.png\">plots</a></td>"), std::string::npos);
  EXPECT_NE(html.find("<img src=\"plots/forces.png\" alt=\"contact forces\">"), std::string::npos)
      << html;
  EXPECT_NE(html.find("</body>\n</html>\n"), std::string::npos);
}

TEST(ReportDocument, Base64IsRfc4648) {
  // RFC 4648, section 10: the test vectors, every padding case.
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\x00\x80", 3)), "/wCA");
}

TEST(ReportDocument, AnInlinedFigureCarriesItsDataUriInHtmlAndItsPathInMarkdown) {
  ReportDocument doc;
  doc.Figure("plots/f.png", {Text("f")}, "data:image/png;base64,AAAA");
  EXPECT_NE(doc.ToHtml("t").find("<img src=\"data:image/png;base64,AAAA\" alt=\"f\">"),
            std::string::npos);
  EXPECT_NE(doc.ToMarkdown().find("![f](plots/f.png)"), std::string::npos);
}

TEST(ReportDocument, ReferencesListEveryLinkAndImage) {
  const std::vector<std::string> refs = Sample().References();
  const std::vector<std::string> expected = {"plots/a b.png", "finger.stl", "plots/forces.png",
                                             "plots/f.svg"};
  EXPECT_EQ(refs, expected);
}

}  // namespace
}  // namespace dribble
