// The page: one HTML file with the style, the page script, the three Vega builds and the chart
// specs inlined, under a Content-Security-Policy that forbids every network request.
#include <cctype>
#include <string>
#include <string_view>

#include "latent/core/error.hpp"
#include "latent/report/report.hpp"
#include "report/assets.hpp"
#include "report/html_text.hpp"

namespace latent::report {
namespace {

// No request of any kind: scripts and styles only inline, images only as data: URLs (the export
// buttons), no fetch/XHR, no form target, no <base>.
constexpr std::string_view kCsp =
    "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:; "
    "connect-src 'none'; form-action 'none'; base-uri 'none'";

// A script's text ends at the first "</script" whatever the JavaScript around it: in a string or
// a regular expression "<\/" means the same, so that is what is written instead.
std::string inline_script(std::string_view js) {
  std::string out;
  out.reserve(js.size() + 64);
  for (std::size_t i = 0; i < js.size(); ++i) {
    if (js[i] == '<' && i + 7 < js.size() && js[i + 1] == '/') {
      std::string next(js.substr(i + 2, 6));
      for (auto& c : next) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (next == "script") {
        out += "<\\/";
        ++i;
        continue;
      }
    }
    out += js[i];
  }
  return out;
}

// JSON inside <script type="application/json">: '<', '>' and '&' only occur inside strings,
// where their \u escapes mean the same to JSON.parse, so the text can never close the element.
std::string inline_json(const nlohmann::json& j) {
  const std::string s = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(s.size() + s.size() / 16);
  for (char c : s) {
    if (c == '<')
      out += "\\u003c";
    else if (c == '>')
      out += "\\u003e";
    else if (c == '&')
      out += "\\u0026";
    else
      out += c;
  }
  return out;
}

}  // namespace

int Page::chart_count() const {
  int n = 0;
  for (const auto& s : sections)
    for (const auto& b : s.blocks) n += b.is_chart();
  return n;
}

std::string render_page(const Page& page) {
  std::string body;
  nlohmann::json charts = nlohmann::json::array();
  body += "<h1>" + escape_html(page.title) + "</h1>\n";
  if (!page.subtitle.empty()) body += "<p class=\"meta\">" + escape_html(page.subtitle) + "</p>\n";
  if (page.sections.size() > 1) {
    body += "<nav class=\"toc\">";
    for (const auto& s : page.sections)
      body += "<a href=\"#" + escape_html(s.id) + "\">" + escape_html(s.heading) + "</a>";
    body += "</nav>\n";
  }
  for (const auto& s : page.sections) {
    body += "<section id=\"" + escape_html(s.id) + "\">\n<h2>" + escape_html(s.heading) + "</h2>\n";
    bool in_charts = false;
    for (const auto& b : s.blocks) {
      if (b.is_chart() != in_charts) {
        body += in_charts ? "</div>\n" : "<div class=\"charts\">\n";
        in_charts = b.is_chart();
      }
      if (!b.is_chart()) {
        body += b.html + "\n";
        continue;
      }
      const std::string id = "chart-" + std::to_string(charts.size() + 1);
      charts.push_back({{"id", id}, {"spec", b.spec}});
      body += "<figure><div class=\"chart\" id=\"" + id + "\"></div>";
      if (!b.caption.empty()) body += "<figcaption>" + escape_html(b.caption) + "</figcaption>";
      body += "</figure>\n";
    }
    if (in_charts) body += "</div>\n";
    body += "</section>\n";
  }
  body += "<p class=\"note\">Made by latent " LATENT_REPORT_LATENT_VERSION
          " with Vega " LATENT_REPORT_VEGA_VERSION ", Vega-Lite " LATENT_REPORT_VEGA_LITE_VERSION
          " and vega-embed " LATENT_REPORT_VEGA_EMBED_VERSION
          " (inlined: this file needs no network). Charts: drag to pan, scroll to zoom, "
          "double-click to reset, hover for values.</p>\n";

  std::string html;
  html.reserve(assets::vega_js().size() + assets::vega_lite_js().size() +
               assets::vega_embed_js().size() + body.size() + 4096);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta http-equiv=\"Content-Security-Policy\" content=\"" + std::string(kCsp) + "\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<meta name=\"generator\" content=\"latent " LATENT_REPORT_LATENT_VERSION "\">\n";
  html += "<title>" + escape_html(page.title) + "</title>\n";
  html += "<style>\n" + std::string(assets::page_css()) + "</style>\n";
  // The page script first: it records errors from the moment the libraries load.
  html += "<script>\n" + inline_script(assets::page_js()) + "</script>\n";
  html += "<script>\n" + inline_script(assets::vega_js()) + "\n</script>\n";
  html += "<script>\n" + inline_script(assets::vega_lite_js()) + "\n</script>\n";
  html += "<script>\n" + inline_script(assets::vega_embed_js()) + "\n</script>\n";
  html += "</head>\n<body>\n" + body;
  html += "<script type=\"application/json\" id=\"latent-charts\">" + inline_json(charts) +
          "</script>\n</body>\n</html>\n";
  return html;
}

std::string render_html(const nlohmann::json& result, const ReportOptions& options) {
  Page page;
  switch (result_kind(result)) {
    case ResultKind::fit:
      page = fit_page(result);
      break;
    case ResultKind::select:
      page = select_page(result);
      break;
    case ResultKind::nav_mc:
      page = nav_mc_page(result);
      break;
    case ResultKind::regress:
      page = regress_page(result);
      break;
    case ResultKind::imu:
      page = imu_page(result);
      break;
  }
  if (!options.title.empty()) page.title = options.title;
  return render_page(page);
}

}  // namespace latent::report
