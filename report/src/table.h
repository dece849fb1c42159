#pragma once
// A report table as a plain value: written as CSV and JSON (every number at full precision, for
// whoever wants to redo a plot) and rendered into the HTML and Markdown pages (rounded).
#include <optional>
#include <string>
#include <vector>

#include "silosense/io/markup.h"

namespace silosense::report {

struct Cell {
  std::string text;             // what a reader sees
  std::optional<double> value;  // the number behind it, when it is one

  static Cell str(std::string s) { return {std::move(s), std::nullopt}; }
  // `decimals` digits after the point; NaN shows as an en dash and is null in JSON.
  static Cell num(double v, int decimals);
  // A fraction shown in per cent with a sign, e.g. 0.0123 -> "+1.23".
  static Cell signed_percent(double fraction, int decimals = 2);
  static Cell percent(double fraction, int decimals = 2);
  static Cell integer(long long v);
};

struct Column {
  std::string name;
  std::string unit;   // "m", "m^3", "%", ... empty for none
  std::string group;  // columns with the same non-empty group share a spanning header
};

struct Table {
  std::string id;  // file stem: tables/<id>.csv and .json
  std::string title;
  std::string caption;  // one or two sentences: what the rows are and how to read them
  std::vector<Column> columns;
  std::vector<std::vector<Cell>> rows;

  void add_row(std::vector<Cell> row) { rows.push_back(std::move(row)); }
  std::string to_csv() const;
  std::string to_json() const;
  std::string to_markdown() const;
  std::string to_html() const;
};

}  // namespace silosense::report
