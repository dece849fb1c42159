#include "table.h"

#include <fmt/format.h>

#include <cmath>

#include "silosense/io/json_reader.h"

namespace silosense::report {
namespace {

std::string header_text(const Column& c) {
  std::string h = c.group.empty() ? c.name : c.group + ": " + c.name;
  if (!c.unit.empty()) h += " [" + c.unit + "]";
  return h;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

std::string md_cell(const std::string& s) {
  std::string out;
  for (char ch : s) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return out;
}

// Shortest text that reads back as the same double.
std::string csv_number(double v) { return fmt::format("{}", v); }

bool has_groups(const std::vector<Column>& columns) {
  for (const auto& c : columns)
    if (!c.group.empty()) return true;
  return false;
}

}  // namespace

Cell Cell::num(double v, int decimals) {
  if (!std::isfinite(v)) return {"\u2013", std::nullopt};
  return {fmt::format("{:.{}f}", v, decimals), v};
}

Cell Cell::signed_percent(double fraction, int decimals) {
  if (!std::isfinite(fraction)) return {"\u2013", std::nullopt};
  return {fmt::format("{:+.{}f}", 100.0 * fraction, decimals), 100.0 * fraction};
}

Cell Cell::percent(double fraction, int decimals) {
  if (!std::isfinite(fraction)) return {"\u2013", std::nullopt};
  return {fmt::format("{:.{}f}", 100.0 * fraction, decimals), 100.0 * fraction};
}

Cell Cell::integer(long long v) { return {fmt::format("{}", v), static_cast<double>(v)}; }

std::string Table::to_csv() const {
  std::string out;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (c) out += ',';
    out += csv_field(header_text(columns[c]));
  }
  out += "\n";
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      const Cell& cell = row[c];
      if (c) out += ',';
      out +=
          cell.value ? csv_number(*cell.value) : csv_field(cell.text == "\u2013" ? "" : cell.text);
    }
    out += "\n";
  }
  return out;
}

std::string Table::to_json() const {
  using Json = nlohmann::ordered_json;
  Json cols = Json::array();
  for (const Column& c : columns)
    cols.push_back({{"name", c.name}, {"unit", c.unit}, {"group", c.group}});
  Json body = Json::array();
  for (const auto& row : rows) {
    Json r = Json::array();
    for (const Cell& cell : row) {
      if (cell.value)
        r.push_back(*cell.value);
      else if (cell.text == "\u2013")
        r.push_back(nullptr);
      else
        r.push_back(cell.text);
    }
    body.push_back(std::move(r));
  }
  return io::json_text(Json{{"id", id},
                            {"title", title},
                            {"caption", caption},
                            {"columns", std::move(cols)},
                            {"rows", std::move(body)}});
}

std::string Table::to_markdown() const {
  std::string out = "| ";
  for (const auto& c : columns) out += md_cell(header_text(c)) + " | ";
  out += "\n|";
  for (std::size_t c = 0; c < columns.size(); ++c) out += c == 0 ? "---|" : "---:|";
  out += "\n";
  for (const auto& row : rows) {
    out += "| ";
    for (const auto& cell : row) out += md_cell(cell.text) + " | ";
    out += "\n";
  }
  return out;
}

std::string Table::to_html() const {
  // The caption sits outside the scrolling box, so a wide table scrolls without hiding it.
  std::string out = fmt::format(
      "<div class=\"table-wrap\" id=\"tab-{}\"><div class=\"tcap\"><b>{}.</b> {}</div>\n"
      "<div class=\"scroll\"><table>\n<thead>",
      io::markup_escape(id), io::markup_escape(title), io::markup_escape(caption));
  auto name_unit = [](const Column& c) {
    return io::markup_escape(c.name) +
           (c.unit.empty() ? ""
                           : " <span class=\"unit\">[" + io::markup_escape(c.unit) + "]</span>");
  };
  if (has_groups(columns)) {
    // Two header rows: the group spans its columns, ungrouped columns span both rows.
    std::string top = "<tr>", bottom = "<tr>";
    for (std::size_t c = 0; c < columns.size();) {
      if (columns[c].group.empty()) {
        top += "<th rowspan=\"2\">" + name_unit(columns[c]) + "</th>";
        ++c;
        continue;
      }
      std::size_t e = c;
      while (e < columns.size() && columns[e].group == columns[c].group)
        bottom += "<th>" + name_unit(columns[e++]) + "</th>";
      top += fmt::format("<th colspan=\"{}\" class=\"group\">{}</th>", e - c,
                         io::markup_escape(columns[c].group));
      c = e;
    }
    out += top + "</tr>\n" + bottom + "</tr>";
  } else {
    out += "<tr>";
    for (const auto& c : columns) out += "<th>" + name_unit(c) + "</th>";
    out += "</tr>";
  }
  out += "</thead>\n<tbody>\n";
  for (const auto& row : rows) {
    out += "<tr>";
    for (std::size_t c = 0; c < row.size(); ++c) {
      out += row[c].value ? "<td class=\"num\">" : "<td>";
      out += io::markup_escape(row[c].text) + "</td>";
    }
    out += "</tr>\n";
  }
  return out + "</tbody></table></div></div>\n";
}

}  // namespace silosense::report
