// The IMU calibration summary (`latent imu`, calib/summary.json): the datasheet table, and per
// axis the Allan deviation with its band and read-off lines, then the axis's model selection.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "report/charts.hpp"
#include "report/html_text.hpp"

namespace latent::report {
namespace {

using nlohmann::json;

bool positive(double v) { return std::isfinite(v) && v > 0; }

std::string cell(const std::string& s, bool text = false) {
  return text ? "<td class=\"text\">" + escape_html(s) + "</td>"
              : "<td>" + escape_html(s) + "</td>";
}

std::string datasheet_table(const Node& root) {
  std::string h =
      "<table><thead><tr><th class=\"text\">axis</th><th class=\"text\">quantity</th>"
      "<th class=\"text\">symbol</th><th>GMWM</th><th>CI low</th><th>CI high</th>"
      "<th>Allan</th><th class=\"text\">unit</th></tr></thead><tbody>\n";
  for (const auto& r : root.array("datasheet").items()) {
    std::string g = "–", lo = "–", hi = "–", a = "–";
    if (r.has("gmwm")) {
      const Node m = r.object("gmwm");
      g = number_text(m.number("value"));
      if (const auto v = m.number_or_null("ci_low")) lo = number_text(*v);
      if (const auto v = m.number_or_null("ci_high")) hi = number_text(*v);
    }
    if (const auto v = r.number_or_null("allan")) a = number_text(*v);
    h += "<tr>" + cell(r.text("column"), true) + cell(r.text("quantity"), true) +
         cell(r.text_or("symbol", ""), true) + cell(g) + cell(lo) + cell(hi) + cell(a) +
         cell(r.text_or("unit", ""), true) + "</tr>\n";
  }
  return h + "</tbody></table>\n";
}

json allan_chart(const Node& axis) {
  const std::string unit = axis.text_or("unit", "");
  const Node allan = axis.object("allan");
  const auto tau = allan.numbers("tau_s");
  const auto adev = allan.numbers("adev", tau.size());
  const auto lo = allan.numbers("ci_low", tau.size());
  const auto hi = allan.numbers("ci_high", tau.size());
  const json xt = decades(tau);
  std::vector<double> ys = adev;
  ys.insert(ys.end(), lo.begin(), lo.end());
  ys.insert(ys.end(), hi.begin(), hi.end());
  const json yt = decades(ys);
  const std::string y_title = "Allan deviation [" + unit_or_default(unit) + "]";
  const std::string u = unit_or_default(unit);
  json points = json::array(), band = json::array();
  double tmin = INFINITY, tmax = 0, ymin = INFINITY, ymax = 0;
  for (std::size_t i = 0; i < tau.size(); ++i) {
    if (!positive(tau[i]) || !positive(adev[i])) continue;
    json row = {{"tau", tau[i]}, {"adev", adev[i]}};
    if (positive(lo[i])) row["ci_low"] = lo[i];
    if (positive(hi[i])) row["ci_high"] = hi[i];
    points.push_back(row);
    if (positive(lo[i]) && positive(hi[i]))
      band.push_back({{"tau", tau[i]}, {"ci_low", lo[i]}, {"ci_high", hi[i]}});
    tmin = std::min(tmin, tau[i]);
    tmax = std::max(tmax, tau[i]);
    ymin = std::min(ymin, positive(lo[i]) ? lo[i] : adev[i]);
    ymax = std::max(ymax, positive(hi[i]) ? hi[i] : adev[i]);
  }
  // Each read-off as a line of its log–log slope through (τ, σ), clipped to the data's τ range
  // and to a decade around the data's σ range so that it cannot squash the chart.
  json lines = json::array(), marks = json::array();
  const auto readoffs = axis.has("readoffs") ? axis.array("readoffs").items() : std::vector<Node>{};
  json domain = json::array({"Allan deviation"});
  json range = json::array({"#1f3f66"});
  const char* palette[] = {"#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b"};
  for (std::size_t k = 0; k < readoffs.size(); ++k) {
    const Node& r = readoffs[k];
    const double t0 = r.number("tau_s"), s0 = r.number("adev"), slope = r.number("slope");
    const std::string symbol = r.text_or("symbol", "?");
    const std::string name = symbol + " (" + r.text_or("name", "read-off") + ")";
    domain.push_back(name);
    range.push_back(palette[k % std::size(palette)]);
    const auto value = r.number_or_null("value");
    json mark = {{"tau", t0},
                 {"adev", s0},
                 {"readoff", name},
                 {"slope", slope},
                 {"unit", r.text_or("unit", "")}};
    if (value) mark["value"] = *value;
    if (!positive(t0) || !positive(s0)) continue;
    marks.push_back(mark);
    if (!(tmax > tmin)) continue;
    double a = tmin, b = tmax;
    if (slope != 0 && std::isfinite(slope)) {
      const double ylo = ymin / 10, yhi = ymax * 10;
      double t1 = t0 * std::pow(ylo / s0, 1 / slope), t2 = t0 * std::pow(yhi / s0, 1 / slope);
      if (t1 > t2) std::swap(t1, t2);
      a = std::max(a, t1);
      b = std::min(b, t2);
    }
    if (!(b > a)) continue;
    const int n = 24;
    for (int i = 0; i <= n; ++i) {
      const double t = a * std::pow(b / a, static_cast<double>(i) / n);
      lines.push_back({{"tau", t}, {"adev", s0 * std::pow(t / t0, slope)}, {"readoff", name}});
    }
  }
  const json color_scale = {{"domain", domain}, {"range", range}};
  const json color = {{"field", "readoff"},
                      {"type", "nominal"},
                      {"scale", color_scale},
                      {"legend", {{"title", nullptr}, {"orient", "bottom"}, {"columns", 2}}}};
  auto q = [](const std::string& f, const std::string& t, const char* fmt = ".4~e") {
    return json{{"field", f}, {"type", "quantitative"}, {"title", t}, {"format", fmt}};
  };
  json layers = json::array();
  layers.push_back(
      {{"data", {{"values", band}}},
       {"mark", {{"type", "area"}, {"color", "#5b8fd0"}, {"opacity", 0.2}}},
       {"encoding",
        {{"x", tau_axis(xt)}, {"y", log_y("ci_low", y_title, yt)}, {"y2", {{"field", "ci_high"}}}}},
       {"params", json::array({zoom_param()})}});
  layers.push_back(
      {{"data", {{"values", points}}},
       {"mark", {{"type", "line"}, {"point", true}, {"color", "#1f3f66"}}},
       {"encoding",
        {{"x", tau_axis(xt)},
         {"y", log_y("adev", y_title, yt)},
         {"color", {{"datum", "Allan deviation"}}},
         {"tooltip", json::array({q("tau", "τ [s]", ".4~g"), q("adev", "AD [" + u + "]"),
                                  q("ci_low", "CI low [" + u + "]"),
                                  q("ci_high", "CI high [" + u + "]")})}}}});
  layers.push_back(
      {{"data", {{"values", lines}}},
       {"mark",
        {{"type", "line"},
         {"strokeDash", json::array({6, 4})},
         {"strokeWidth", 1.6},
         {"clip", true}}},
       {"encoding", {{"x", tau_axis(xt)}, {"y", log_y("adev", y_title, yt)}, {"color", color}}}});
  layers.push_back(
      {{"data", {{"values", marks}}},
       {"mark",
        {{"type", "point"}, {"shape", "diamond"}, {"size", 110}, {"filled", true}, {"clip", true}}},
       {"encoding",
        {{"x", tau_axis(xt)},
         {"y", log_y("adev", y_title, yt)},
         {"color", color},
         {"tooltip",
          json::array({{{"field", "readoff"}, {"type", "nominal"}, {"title", "read-off"}},
                       q("value", "value"),
                       {{"field", "unit"}, {"type", "nominal"}, {"title", "unit"}},
                       q("tau", "read at τ [s]", ".4~g"),
                       q("adev", "AD there [" + u + "]"),
                       q("slope", "log–log slope", ".2~f")})}}}});
  return {{"width", 560},
          {"height", 360},
          {"title", {{"text", "Allan deviation and its read-offs"}, {"anchor", "start"}}},
          {"layer", layers}};
}

}  // namespace

Page imu_page(const nlohmann::json& result) {
  const Node root(result, "");
  Page page;
  page.title = "latent imu: " + root.text_or("file", "");
  std::string sub = "model " + root.text_or("model", "?");
  if (const auto r = root.number_or_null("rate_hz")) sub += " · " + number_text(*r, 6) + " Hz";
  if (const auto n = root.number_or_null("n")) sub += " · " + number_text(*n, 10) + " samples";
  page.subtitle = sub;
  page.sections.push_back({"datasheet", "Datasheet", {{datasheet_table(root), nullptr, ""}}});
  const auto axes = root.array("axes").items();
  if (axes.empty()) root.fail("axes", "is empty, expected at least one axis");
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const Node& axis = axes[a];
    const std::string unit = axis.text_or("unit", "");
    std::string heading = "Axis " + with_unit(axis.text("column"), unit);
    if (axis.has("sensor")) heading += " (" + axis.text("sensor") + ")";
    Section s{section_id("axis", a), heading, {}};
    s.blocks.push_back({"", allan_chart(axis),
                        "Overlapping Allan deviation with its confidence band and the IEEE-style "
                        "read-offs: each line has its noise's log–log slope through the point "
                        "read; hover a diamond for the value in datasheet units."});
    const Node selection = axis.object("selection");
    add_ranking_block(s, selection);
    add_fit_blocks(s, selection.object("fit"), unit);
    page.sections.push_back(std::move(s));
  }
  return page;
}

}  // namespace latent::report
