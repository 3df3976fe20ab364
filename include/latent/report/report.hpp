#pragma once
// The report: one self-contained HTML page with interactive Vega-Lite charts, made from the JSON
// form of a result (what `latent fit -o x.json`, `latent select -o x.json` and `latent imu` write).
// The page inlines the pinned vega, vega-lite and vega-embed builds (built into the library, see
// docs/report.md), its data and its style; a Content-Security-Policy forbids every network
// request, so it opens offline and can be mailed as one file.
//
// The report reads results only (ARCHITECTURE.md): a JSON value of the wrong shape is bad input,
// an InvalidArgument whose message names the JSON pointer of the missing or ill-typed key
// ("/columns/0/wv/variance: missing, expected an array of numbers").
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace latent::report {

struct ReportOptions {
  // Page title and top heading; empty: from the result ("latent select: a.csv").
  std::string title;
};

// What the result is: `latent fit` (top-level "columns" of fits), `latent select`
// ("command": "select"), the `latent imu` calibration summary ("command": "imu") or the
// navigation Monte Carlo ("command": "nav mc") or a regression ("command": "regress").
enum class ResultKind { fit, select, imu, nav_mc, regress };
// The kind of `result`; InvalidArgument when it is none of them.
ResultKind result_kind(const nlohmann::json& result);

// One chart or one block of HTML of a section.
struct Block {
  std::string html;     // a block of HTML (a table, a note); empty for a chart
  nlohmann::json spec;  // a Vega-Lite spec; null for HTML
  std::string caption;  // under a chart: what it shows (plain text)
  bool is_chart() const { return !spec.is_null(); }
};

// One section of the page (one per column or axis, plus the summary ones).
struct Section {
  std::string id;       // HTML anchor
  std::string heading;  // plain text
  std::vector<Block> blocks;
};

struct Page {
  std::string title;     // plain text
  std::string subtitle;  // plain text: file, model, settings
  std::vector<Section> sections;
  int chart_count() const;
};

// The spec builders, one per kind of result; each checks the shape of what it reads.
Page fit_page(const nlohmann::json& fit_result);
Page select_page(const nlohmann::json& select_result);
Page imu_page(const nlohmann::json& imu_summary);
Page nav_mc_page(const nlohmann::json& nav_mc_result);
Page regress_page(const nlohmann::json& regress_result);

// The page as one HTML file (UTF-8).
std::string render_page(const Page& page);

// result_kind → the builder → render_page, with options.title when it is not empty. E.g. for
// `latent imu`: write_atomically(dir / "report.html", render_html(summary_json, {}));
std::string render_html(const nlohmann::json& result, const ReportOptions& options = {});

}  // namespace latent::report
