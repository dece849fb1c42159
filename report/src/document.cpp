#include "document.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "silosense/io/errors.h"

namespace silosense::report {
namespace {

// **bold** -> <b>bold</b>, the rest escaped.
std::string inline_html(const std::string& text) {
  std::string out;
  bool open = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text.compare(i, 2, "**") == 0) {
      out += open ? "</b>" : "<b>";
      open = !open;
      ++i;
    } else if (text[i] == '`') {
      const std::size_t end = text.find('`', i + 1);
      if (end == std::string::npos) {
        out += '`';
        continue;
      }
      out += "<code>" + io::markup_escape(text.substr(i + 1, end - i - 1)) + "</code>";
      i = end;
    } else {
      out += io::markup_escape(std::string(1, text[i]));
    }
  }
  return open ? out + "</b>" : out;
}

constexpr const char* kCss = R"css(
:root{--ink:#1f2933;--muted:#52606d;--line:#d9e2ec;--accent:#0b6e99;--soft:#f0f4f8}
*{box-sizing:border-box}
body{margin:0;font:15px/1.55 "DejaVu Sans",system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;color:var(--ink);background:#fff}
header{background:linear-gradient(120deg,#0b3954,#0b6e99);color:#fff;padding:28px 48px 22px}
header h1{margin:0 0 4px;font-size:27px;font-weight:600;letter-spacing:.2px}
header p{margin:0;opacity:.85;font-size:13.5px}
nav{position:sticky;top:0;z-index:2;background:#fff;border-bottom:1px solid var(--line);padding:8px 48px;font-size:13.5px}
nav a{color:var(--accent);text-decoration:none;margin-right:18px;white-space:nowrap}
nav a:hover{text-decoration:underline}
main{max-width:1180px;margin:0 auto;padding:12px 48px 60px}
h2{font-size:21px;font-weight:600;margin:38px 0 10px;padding-bottom:6px;border-bottom:2px solid var(--line)}
h3{font-size:17px;font-weight:600;margin:28px 0 8px;color:#243b53}
p,li{max-width:980px}
code,pre{font-family:"DejaVu Sans Mono",Menlo,Consolas,monospace;font-size:13px}
pre{background:var(--soft);border:1px solid var(--line);border-radius:6px;padding:10px 14px;overflow-x:auto}
.callout{background:#eef8f2;border:1px solid #a8dcc0;border-left:6px solid #1f9d63;border-radius:8px;padding:16px 22px;margin:18px 0}
.callout .headline{font-size:17.5px;font-weight:600;margin:0 0 8px;line-height:1.45}
.callout ul{margin:6px 0 0;padding-left:20px}
figure{margin:22px 0;padding:14px;border:1px solid var(--line);border-radius:8px;background:#fff}
figure img{display:block;max-width:100%;height:auto;margin:0 auto}
figcaption{font-size:13.5px;color:var(--muted);margin-top:10px}
.table-wrap{margin:18px 0;border:1px solid var(--line);border-radius:8px;overflow:hidden}
.table-wrap .scroll{overflow-x:auto}
table{border-collapse:collapse;font-size:12.5px;width:100%}
.tcap{padding:10px 12px;font-size:13.5px;color:var(--muted);background:var(--soft);border-bottom:1px solid var(--line)}
.tcap b{color:var(--ink)}
th{background:#f7f9fb;font-weight:600;text-align:center;padding:6px 8px;border-bottom:1px solid var(--line);border-left:1px solid #eef2f6;white-space:nowrap}
th.group{background:#e8eef4}
td{padding:4px 8px;border-bottom:1px solid #eef2f6;border-left:1px solid #f3f6f9;white-space:nowrap}
td.num{text-align:right;font-variant-numeric:tabular-nums}
tbody tr:nth-child(even){background:#fafcfd}
tbody tr:hover{background:#eef6fb}
.unit{font-weight:400;color:var(--muted)}
.warn{display:none;background:#fdecea;border:1px solid #f5c2c0;color:#8a1c14;padding:10px 16px;border-radius:6px;margin:14px 0}
footer{color:var(--muted);font-size:12.5px;border-top:1px solid var(--line);padding:14px 48px;text-align:center}
)css";

// Marks the page so a reader (and the browser test) sees at once when a figure failed to decode.
constexpr const char* kScript = R"js(
window.addEventListener('load', function () {
  var bad = Array.prototype.filter.call(document.images, function (img) {
    return !img.complete || img.naturalWidth === 0;
  });
  document.documentElement.setAttribute('data-images', bad.length ? 'broken:' + bad.length : 'ok');
  if (bad.length) {
    var w = document.getElementById('image-warning');
    w.textContent = bad.length + ' figure(s) could not be displayed.';
    w.style.display = 'block';
  }
});
)js";

}  // namespace

std::string base64_encode(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63],
            kAlphabet[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v =
        static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63], '='};
  }
  return out;
}

void Document::heading(int level, const std::string& text, const std::string& anchor) {
  blocks_.push_back({Block::Kind::kHeading, level, text, anchor, {}, {}, {}, {}, 0});
}
void Document::paragraph(const std::string& text) {
  blocks_.push_back({Block::Kind::kParagraph, 0, text, {}, {}, {}, {}, {}, 0});
}
void Document::bullets(const std::vector<std::string>& items) {
  blocks_.push_back({Block::Kind::kBullets, 0, {}, {}, items, {}, {}, {}, 0});
}
void Document::callout(const std::string& headline, const std::vector<std::string>& items) {
  blocks_.push_back({Block::Kind::kCallout, 0, headline, {}, items, {}, {}, {}, 0});
}
void Document::code(const std::string& text) {
  blocks_.push_back({Block::Kind::kCode, 0, text, {}, {}, {}, {}, {}, 0});
}

void Document::figure(const Figure& figure, const std::string& png_path) {
  std::ifstream in(png_path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in || ss.str().empty())
    throw io::RuntimeFailure(fmt::format("report: cannot read the figure {}", png_path));
  blocks_.push_back({Block::Kind::kFigure,
                     0,
                     figure.caption,
                     "fig-" + figure.id,
                     {},
                     base64_encode(ss.str()),
                     figure.id + ".png",
                     {},
                     ++figures_});
}

void Document::table(const Table& table) {
  Block b{Block::Kind::kTable, 0, {}, {}, {}, {}, {}, table, ++tables_};
  b.table.title = fmt::format("Table {}. {}", tables_, table.title);
  blocks_.push_back(std::move(b));
}

std::string Document::html(const std::string& title, const std::string& subtitle) const {
  std::string nav, body;
  for (const Block& b : blocks_) {
    switch (b.kind) {
      case Block::Kind::kHeading:
        if (b.level == 2)
          nav += fmt::format("<a href=\"#{}\">{}</a>", b.anchor, io::markup_escape(b.text));
        body +=
            fmt::format("<h{0} id=\"{1}\">{2}</h{0}>\n", b.level, b.anchor, inline_html(b.text));
        break;
      case Block::Kind::kParagraph:
        body += "<p>" + inline_html(b.text) + "</p>\n";
        break;
      case Block::Kind::kBullets:
        body += "<ul>";
        for (const auto& i : b.items) body += "<li>" + inline_html(i) + "</li>";
        body += "</ul>\n";
        break;
      case Block::Kind::kCallout:
        body += "<div class=\"callout\"><p class=\"headline\">" + inline_html(b.text) + "</p><ul>";
        for (const auto& i : b.items) body += "<li>" + inline_html(i) + "</li>";
        body += "</ul></div>\n";
        break;
      case Block::Kind::kCode:
        body += "<pre>" + io::markup_escape(b.text) + "</pre>\n";
        break;
      case Block::Kind::kFigure:
        body += fmt::format(
            "<figure id=\"{}\"><img src=\"data:image/png;base64,{}\" alt=\"Figure {}\">"
            "<figcaption><b>Figure {}.</b> {}</figcaption></figure>\n",
            b.anchor, b.png_base64, b.number, b.number, inline_html(b.text));
        break;
      case Block::Kind::kTable:
        body += b.table.to_html();
        break;
    }
  }
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, "
      "initial-scale=1\">\n<title>{0}</title>\n"
      "<style>{1}</style>\n</head>\n<body>\n<header><h1>{0}</h1><p>{2}</p></header>\n<nav>{3}</"
      "nav>\n"
      "<main>\n<div class=\"warn\" id=\"image-warning\"></div>\n{4}</main>\n"
      "<footer>Generated by silosense report. Every number on this page is computed from the input "
      "files; "
      "tables as CSV and JSON in tables/, figures with their gnuplot scripts in plots/.</footer>\n"
      "<script>{5}</script>\n</body>\n</html>\n",
      io::markup_escape(title), kCss, io::markup_escape(subtitle), nav, body, kScript);
}

std::string Document::markdown(const std::string& title, const std::string& subtitle) const {
  std::string out = fmt::format("# {}\n\n_{}_\n\n", title, subtitle);
  for (const Block& b : blocks_) {
    switch (b.kind) {
      case Block::Kind::kHeading:
        out += std::string(static_cast<std::size_t>(b.level), '#') + " " + b.text + "\n\n";
        break;
      case Block::Kind::kParagraph:
        out += b.text + "\n\n";
        break;
      case Block::Kind::kBullets:
        for (const auto& i : b.items) out += "- " + i + "\n";
        out += "\n";
        break;
      case Block::Kind::kCallout:
        out += "> **" + b.text + "**\n>\n";
        for (const auto& i : b.items) out += "> - " + i + "\n";
        out += "\n";
        break;
      case Block::Kind::kCode:
        out += "```\n" + b.text + "\n```\n\n";
        break;
      case Block::Kind::kFigure:
        out += fmt::format("![Figure {}](plots/{})\n\n**Figure {}.** {}\n\n", b.number, b.png_name,
                           b.number, b.text);
        break;
      case Block::Kind::kTable:
        out += fmt::format("**{}** {}\n\n{}\n(CSV: `tables/{}.csv`)\n\n", b.table.title,
                           b.table.caption, b.table.to_markdown(), b.table.id);
        break;
    }
  }
  return out;
}

}  // namespace silosense::report
