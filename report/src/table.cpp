#include "table.h"

#include <fmt/format.h>

#include <cmath>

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

std::string html_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += ch;
    }
  }
  return out;
}

std::string json_quote(const std::string& s) {
  std::string out = "\"";
  for (unsigned char ch : s) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += static_cast<char>(ch);
    } else if (ch == '\n') {
      out += "\\n";
    } else if (ch < 0x20) {
      out += fmt::format("\\u{:04x}", static_cast<unsigned>(ch));
    } else {
      out += static_cast<char>(ch);
    }
  }
  return out + "\"";
}

std::string json_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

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
      out += cell.value ? json_number(*cell.value) : csv_field(cell.text == "\u2013" ? "" : cell.text);
    }
    out += "\n";
  }
  return out;
}

std::string Table::to_json() const {
  std::string out = fmt::format("{{\n  \"id\": {},\n  \"title\": {},\n  \"caption\": {},\n  \"columns\": [",
                                json_quote(id), json_quote(title), json_quote(caption));
  for (std::size_t c = 0; c < columns.size(); ++c) {
    out += fmt::format("{}{{\"name\": {}, \"unit\": {}, \"group\": {}}}", c ? ", " : "",
                       json_quote(columns[c].name), json_quote(columns[c].unit), json_quote(columns[c].group));
  }
  out += "],\n  \"rows\": [";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    out += r ? ",\n    [" : "\n    [";
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      const Cell& cell = rows[r][c];
      out += c ? ", " : "";
      if (cell.value) out += json_number(*cell.value);
      else if (cell.text == "\u2013") out += "null";
      else out += json_quote(cell.text);
    }
    out += "]";
  }
  return out + "\n  ]\n}\n";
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
  std::string out = fmt::format("<div class=\"table-wrap\" id=\"tab-{}\"><div class=\"tcap\"><b>{}.</b> {}</div>\n"
                                "<div class=\"scroll\"><table>\n<thead>",
                                html_escape(id), html_escape(title), html_escape(caption));
  auto name_unit = [](const Column& c) {
    return html_escape(c.name) + (c.unit.empty() ? "" : " <span class=\"unit\">[" + html_escape(c.unit) + "]</span>");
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
      while (e < columns.size() && columns[e].group == columns[c].group) bottom += "<th>" + name_unit(columns[e++]) + "</th>";
      top += fmt::format("<th colspan=\"{}\" class=\"group\">{}</th>", e - c, html_escape(columns[c].group));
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
      out += html_escape(row[c].text) + "</td>";
    }
    out += "</tr>\n";
  }
  return out + "</tbody></table></div></div>\n";
}

}  // namespace silosense::report
