#pragma once
// The report's pages: one ordered list of blocks rendered twice, as a self-contained HTML page
// (figures embedded as base64 data URIs, inline CSS, no external reference of any kind, so it
// opens offline and survives being mailed) and as Markdown that links the PNGs in plots/.
#include <string>
#include <vector>

#include "silosense/report/gnuplot.h"
#include "table.h"

namespace silosense::report {

class Document {
 public:
  // Text may carry **bold** spans; everything else is escaped.
  void heading(int level, const std::string& text, const std::string& anchor);
  void paragraph(const std::string& text);
  void bullets(const std::vector<std::string>& items);
  void callout(const std::string& headline, const std::vector<std::string>& items);
  void code(const std::string& text);  // a formula or a command line, monospaced
  // `png_path` is read and embedded in the HTML; the Markdown links plots/<id>.png.
  void figure(const Figure& figure, const std::string& png_path);
  void table(const Table& table);

  std::string html(const std::string& title, const std::string& subtitle) const;
  std::string markdown(const std::string& title, const std::string& subtitle) const;

 private:
  struct Block {
    enum class Kind { kHeading, kParagraph, kBullets, kCallout, kCode, kFigure, kTable } kind;
    int level = 0;
    std::string text;  // heading / paragraph / code / figure caption / callout headline
    std::string anchor;
    std::vector<std::string> items;
    std::string png_base64, png_name;
    Table table;
    int number = 0;  // figure or table number
  };
  std::vector<Block> blocks_;
  int figures_ = 0;
  int tables_ = 0;
};

std::string base64_encode(const std::string& bytes);

}  // namespace silosense::report
