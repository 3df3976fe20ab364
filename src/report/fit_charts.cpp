// A fit's blocks: WV with its interval band, fitted total and components; standardised residuals;
// replicates and the pooled fit; the parameter tables.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "report/charts.hpp"
#include "report/html_text.hpp"

namespace latent::report {
namespace {

using nlohmann::json;

// Series colours: the estimate dark, the fitted total red, components from a palette that
// stays apart from both.
constexpr const char* kEstimate = "#1f3f66";
constexpr const char* kBand = "#5b8fd0";
constexpr const char* kFitted = "#d62728";
constexpr const char* kPalette[] = {"#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
                                    "#17becf", "#e377c2", "#bcbd22", "#7f7f7f"};

bool positive(double v) { return std::isfinite(v) && v > 0; }

json quantity(const std::string& field, const std::string& title, const char* format = ".4~e") {
  return {{"field", field}, {"type", "quantitative"}, {"title", title}, {"format", format}};
}

struct Wv {
  std::vector<double> tau, variance, lo, hi, fitted;
  std::vector<std::vector<double>> components;  // [component][level]
  std::vector<std::string> names;
  std::size_t first = 1, last = 0;  // fitted levels, 1-based
};

Wv read_wv(const Node& fit) {
  const Node wv = fit.object("wv");
  Wv w;
  w.tau = wv.numbers("scale_s");
  const std::size_t n = w.tau.size();
  w.variance = wv.numbers("variance", n);
  w.lo = wv.numbers("ci_low", n);
  w.hi = wv.numbers("ci_high", n);
  w.fitted = wv.numbers("fitted", n);
  const Node names = wv.array("components");
  for (const auto& e : names.items()) {
    if (!e.value().is_string()) e.fail("", "is not a string, expected a component name");
    w.names.push_back(e.value().get<std::string>());
  }
  const Node rows = wv.array("fitted_components");
  const auto items = rows.items();
  if (items.size() != n)
    wv.fail("fitted_components",
            "has " + std::to_string(items.size()) + " rows, expected " + std::to_string(n));
  w.components.assign(w.names.size(), std::vector<double>(n));
  for (std::size_t l = 0; l < n; ++l) {
    const auto& row = items[l].value();
    if (!row.is_array() || row.size() != w.names.size())
      items[l].fail("", "expected an array of " + std::to_string(w.names.size()) + " numbers");
    for (std::size_t k = 0; k < w.names.size(); ++k) {
      if (!row[k].is_number() && !row[k].is_null())
        items[l].fail(std::to_string(k), "is not a number");
      w.components[k][l] = row[k].is_number() ? row[k].get<double>() : NAN;
    }
  }
  w.last = n;
  if (fit.has("levels")) {
    const Node lv = fit.object("levels");
    const double f = lv.number("first"), l = lv.number("last");
    if (f >= 1 && l >= f && l <= static_cast<double>(n)) {
      w.first = static_cast<std::size_t>(f);
      w.last = static_cast<std::size_t>(l);
    }
  }
  return w;
}

bool fitted_level(const Wv& w, std::size_t l) { return l + 1 >= w.first && l + 1 <= w.last; }

// The standard deviation of level l's estimate: from the fit's WV covariance (over every level,
// or over the fitted ones), else from the interval (its width on the log scale, ±z).
std::vector<double> level_sd(const Node& fit, const Wv& w) {
  const std::size_t n = w.tau.size();
  std::vector<double> sd(n, NAN);
  if (fit.has("wv_covariance") && fit.at("wv_covariance").value().is_array()) {
    const auto& c = fit.at("wv_covariance").value();
    const std::size_t m = c.size();
    const std::size_t offset = m == n ? 0 : (m == w.last - w.first + 1 ? w.first - 1 : n + 1);
    if (offset <= n) {
      for (std::size_t i = 0; i < m && i + offset < n; ++i) {
        if (c[i].is_array() && c[i].size() == m && c[i][i].is_number()) {
          const double v = c[i][i].get<double>();
          if (v > 0 && std::isfinite(v)) sd[i + offset] = std::sqrt(v);
        }
      }
    }
  }
  const double z = 1.959963984540054;  // the report's intervals are 95 %
  for (std::size_t l = 0; l < n; ++l)
    if (!std::isfinite(sd[l]) && positive(w.lo[l]) && positive(w.hi[l]))
      sd[l] = (w.hi[l] - w.lo[l]) / (2 * z);
  return sd;
}

json wv_chart(const Wv& w, const std::string& unit) {
  const std::string wv_title = "wavelet variance [" + squared_unit(unit) + "]";
  const json xt = decades(w.tau);
  std::vector<double> ys = w.variance;
  ys.insert(ys.end(), w.lo.begin(), w.lo.end());
  ys.insert(ys.end(), w.hi.begin(), w.hi.end());
  ys.insert(ys.end(), w.fitted.begin(), w.fitted.end());
  // The y range is the estimate's (with its band and the fitted total) down to two decades below
  // it: a component far below everything else would squash the chart (it is clipped instead).
  double ylo = INFINITY, yhi = 0;
  for (double v : ys)
    if (positive(v)) {
      ylo = std::min(ylo, v);
      yhi = std::max(yhi, v);
    }
  const json yt = yhi > 0 ? decades({ylo / 100, yhi * 2}) : json::array();
  const json y_domain = yhi > 0 ? json::array({ylo / 100, yhi * 2}) : json();
  const std::string u2 = squared_unit(unit);
  json levels = json::array(), band = json::array(), total = json::array(), parts = json::array();
  for (std::size_t l = 0; l < w.tau.size(); ++l) {
    if (!positive(w.tau[l])) continue;
    if (positive(w.variance[l])) {
      json row = {{"tau", w.tau[l]},
                  {"level", l + 1},
                  {"wv", w.variance[l]},
                  {"fitted_level", fitted_level(w, l) ? "yes" : "no"}};
      if (positive(w.lo[l])) row["ci_low"] = w.lo[l];
      if (positive(w.hi[l])) row["ci_high"] = w.hi[l];
      if (positive(w.fitted[l])) row["fitted"] = w.fitted[l];
      levels.push_back(row);
    }
    if (positive(w.lo[l]) && positive(w.hi[l]))
      band.push_back({{"tau", w.tau[l]}, {"ci_low", w.lo[l]}, {"ci_high", w.hi[l]}});
    if (positive(w.fitted[l]))
      total.push_back({{"tau", w.tau[l]}, {"value", w.fitted[l]}, {"series", "fitted total"}});
    for (std::size_t k = 0; k < w.names.size(); ++k)
      if (positive(w.components[k][l]))
        parts.push_back({{"tau", w.tau[l]},
                         {"value", w.components[k][l]},
                         {"series", w.names[k] + " (component " + std::to_string(k + 1) + ")"}});
  }
  json domain = json::array({"WV (estimated)", "fitted total"});
  json range = json::array({kEstimate, kFitted});
  for (std::size_t k = 0; k < w.names.size(); ++k) {
    domain.push_back(w.names[k] + " (component " + std::to_string(k + 1) + ")");
    range.push_back(kPalette[k % std::size(kPalette)]);
  }
  const json color = {{"field", "series"},
                      {"type", "nominal"},
                      {"scale", {{"domain", domain}, {"range", range}}},
                      {"legend", {{"title", nullptr}, {"orient", "bottom"}, {"columns", 3}}}};
  const json line_tooltip =
      json::array({{{"field", "series"}, {"type", "nominal"}, {"title", "curve"}},
                   quantity("tau", "τ [s]", ".4~g"),
                   quantity("value", "WV [" + u2 + "]")});
  json layers = json::array();
  layers.push_back({{"data", {{"values", band}}},
                    {"mark", {{"type", "area"}, {"color", kBand}, {"opacity", 0.2}}},
                    {"encoding",
                     {{"x", tau_axis(xt)},
                      {"y", log_y("ci_low", wv_title, yt)},
                      {"y2", {{"field", "ci_high"}}},
                      {"tooltip", json::array({quantity("tau", "τ [s]", ".4~g"),
                                               quantity("ci_low", "CI low [" + u2 + "]"),
                                               quantity("ci_high", "CI high [" + u2 + "]")})}}},
                    {"params", json::array({zoom_param()})}});
  layers.push_back({{"data", {{"values", parts}}},
                    {"mark",
                     {{"type", "line"},
                      {"strokeWidth", 1.5},
                      {"strokeDash", json::array({5, 3})},
                      {"clip", true}}},
                    {"encoding",
                     {{"x", tau_axis(xt)},
                      {"y", log_y("value", wv_title, yt)},
                      {"color", color},
                      {"tooltip", line_tooltip}}}});
  layers.push_back({{"data", {{"values", total}}},
                    {"mark", {{"type", "line"}, {"strokeWidth", 2.2}, {"clip", true}}},
                    {"encoding",
                     {{"x", tau_axis(xt)},
                      {"y", log_y("value", wv_title, yt)},
                      {"color", color},
                      {"tooltip", line_tooltip}}}});
  layers.push_back(
      {{"data", {{"values", levels}}},
       {"mark", {{"type", "point"}, {"filled", true}, {"size", 42}, {"clip", true}}},
       {"encoding",
        {{"x", tau_axis(xt)},
         {"y", log_y("wv", wv_title, yt)},
         {"color", {{"datum", "WV (estimated)"}}},
         {"opacity",
          {{"condition", {{"test", "datum.fitted_level === 'yes'"}, {"value", 1}}},
           {"value", 0.35}}},
         {"tooltip",
          json::array(
              {{{"field", "level"}, {"type", "ordinal"}, {"title", "level"}},
               quantity("tau", "τ [s]", ".4~g"),
               quantity("wv", "WV [" + u2 + "]"),
               quantity("ci_low", "CI low [" + u2 + "]"),
               quantity("ci_high", "CI high [" + u2 + "]"),
               quantity("fitted", "fitted [" + u2 + "]"),
               {{"field", "fitted_level"}, {"type", "nominal"}, {"title", "in the fit"}}})}}}});
  if (!y_domain.is_null())
    for (auto& layer : layers) layer["encoding"]["y"]["scale"]["domain"] = y_domain;
  return {{"width", 560},
          {"height", 360},
          {"title", {{"text", "Haar wavelet variance and the fitted model"}, {"anchor", "start"}}},
          {"layer", layers}};
}

json residual_chart(const Wv& w, const std::vector<double>& sd, const std::string& unit) {
  const std::string u2 = squared_unit(unit);
  const json xt = decades(w.tau);
  json rows = json::array();
  for (std::size_t l = 0; l < w.tau.size(); ++l) {
    if (!fitted_level(w, l) || !positive(w.tau[l]) || !std::isfinite(w.variance[l]) ||
        !std::isfinite(w.fitted[l]) || !positive(sd[l]))
      continue;
    rows.push_back({{"tau", w.tau[l]},
                    {"level", l + 1},
                    {"z", (w.variance[l] - w.fitted[l]) / sd[l]},
                    {"wv", w.variance[l]},
                    {"fitted", w.fitted[l]},
                    {"sd", sd[l]}});
  }
  // At least ±3, so that the ±2 lines are inside the frame.
  double zlo = -3, zhi = 3;
  for (const auto& r : rows) {
    zlo = std::min(zlo, r["z"].get<double>() - 0.5);
    zhi = std::max(zhi, r["z"].get<double>() + 0.5);
  }
  const json x = tau_axis(xt);
  const json y = {{"field", "z"},
                  {"type", "quantitative"},
                  {"title", "standardised residual (WV − fitted) / sd"},
                  {"scale", {{"domain", json::array({zlo, zhi})}, {"nice", true}}}};
  const json y_ref = {{"field", "y"}, {"type", "quantitative"}, {"scale", y["scale"]}};
  json layers = json::array();
  layers.push_back({{"data", {{"values", json::array({{{"y", 0}}})}}},
                    {"mark", {{"type", "rule"}, {"color", "#9aa1ad"}}},
                    {"encoding", {{"y", y_ref}}}});
  layers.push_back(
      {{"data", {{"values", json::array({{{"y", 2}}, {{"y", -2}}})}}},
       {"mark", {{"type", "rule"}, {"color", "#9aa1ad"}, {"strokeDash", json::array({4, 4})}}},
       {"encoding", {{"y", y_ref}}}});
  layers.push_back({{"data", {{"values", rows}}},
                    {"mark", {{"type", "rule"}, {"color", kEstimate}, {"strokeWidth", 1.5}}},
                    {"encoding", {{"x", x}, {"y", y}, {"y2", {{"datum", 0}}}}}});
  layers.push_back(
      {{"data", {{"values", rows}}},
       {"mark", {{"type", "point"}, {"filled", true}, {"size", 45}, {"color", kEstimate}}},
       {"encoding",
        {{"x", x},
         {"y", y},
         {"tooltip", json::array({{{"field", "level"}, {"type", "ordinal"}, {"title", "level"}},
                                  quantity("tau", "τ [s]", ".4~g"),
                                  quantity("z", "standardised residual", ".3f"),
                                  quantity("wv", "WV [" + u2 + "]"),
                                  quantity("fitted", "fitted [" + u2 + "]"),
                                  quantity("sd", "sd of the WV [" + u2 + "]")})}}},
       {"params", json::array({zoom_param()})}});
  return {{"width", 560},
          {"height", 200},
          {"title", {{"text", "Residuals per level"}, {"anchor", "start"}}},
          {"layer", layers}};
}

// Each replicate's WV (and interval) with the pooled fit over them.
json pooled_chart(const Node& fit, const Wv& w, const std::string& unit) {
  const std::string wv_title = "wavelet variance [" + squared_unit(unit) + "]";
  std::vector<double> xs = w.tau, ys = w.fitted;
  const std::string u2 = squared_unit(unit);
  json points = json::array(), fitted = json::array();
  json domain = json::array(), range = json::array();
  const auto reps = fit.object("pooled").array("replicates").items();
  for (std::size_t i = 0; i < reps.size(); ++i) {
    const std::string name = std::to_string(i + 1) + ": " + reps[i].text_or("file", "replicate");
    domain.push_back(name);
    range.push_back(kPalette[i % std::size(kPalette)]);
    if (!reps[i].has("wv")) continue;
    const Node rw = reps[i].object("wv");
    const auto tau = rw.numbers("scale_s");
    const auto v = rw.numbers("variance", tau.size());
    for (std::size_t l = 0; l < tau.size(); ++l)
      if (positive(tau[l]) && positive(v[l])) {
        points.push_back({{"tau", tau[l]}, {"wv", v[l]}, {"replicate", name}});
        xs.push_back(tau[l]);
        ys.push_back(v[l]);
      }
  }
  const json xt = decades(xs), yt = decades(ys);
  domain.push_back("pooled fit");
  range.push_back(kFitted);
  for (std::size_t l = 0; l < w.tau.size(); ++l)
    if (positive(w.tau[l]) && positive(w.fitted[l]))
      fitted.push_back({{"tau", w.tau[l]}, {"wv", w.fitted[l]}, {"replicate", "pooled fit"}});
  const json color = {{"field", "replicate"},
                      {"type", "nominal"},
                      {"scale", {{"domain", domain}, {"range", range}}},
                      {"legend", {{"title", nullptr}, {"orient", "bottom"}, {"columns", 2}}}};
  const json tooltip = json::array({{{"field", "replicate"}, {"type", "nominal"}},
                                    quantity("tau", "τ [s]", ".4~g"),
                                    quantity("wv", "WV [" + u2 + "]")});
  json layers = json::array();
  layers.push_back(
      {{"data", {{"values", points}}},
       {"mark", {{"type", "line"}, {"point", true}, {"strokeWidth", 1}, {"opacity", 0.8}}},
       {"encoding",
        {{"x", tau_axis(xt)},
         {"y", log_y("wv", wv_title, yt)},
         {"color", color},
         {"tooltip", tooltip}}},
       {"params", json::array({zoom_param()})}});
  layers.push_back({{"data", {{"values", fitted}}},
                    {"mark", {{"type", "line"}, {"strokeWidth", 2.4}}},
                    {"encoding",
                     {{"x", tau_axis(xt)},
                      {"y", log_y("wv", wv_title, yt)},
                      {"color", color},
                      {"tooltip", tooltip}}}});
  return {{"width", 560},
          {"height", 340},
          {"title", {{"text", "Replicates and the pooled fit"}, {"anchor", "start"}}},
          {"layer", layers}};
}

std::string cell(const std::string& s, bool text = false) {
  return text ? "<td class=\"text\">" + escape_html(s) + "</td>"
              : "<td>" + escape_html(s) + "</td>";
}

std::string parameter_table(const Node& fit) {
  std::string h =
      "<h3>Parameters (per sample)</h3>\n<table><thead><tr><th class=\"text\">parameter</th>"
      "<th>value</th><th>CI low</th><th>CI high</th><th class=\"text\">unit</th>"
      "<th class=\"text\">note</th></tr></thead><tbody>\n";
  for (const auto& p : fit.array("parameters").items()) {
    std::string note;
    if (p.flag_or("at_bound", false)) note = "at a bound";
    if (!p.flag_or("identified", true))
      note += std::string(note.empty() ? "" : "; ") + "not identified";
    const auto lo = p.number_or_null("ci_low"), hi = p.number_or_null("ci_high");
    h += "<tr>" + cell(p.text("name"), true) + cell(number_text(p.number("value"))) +
         cell(lo ? number_text(*lo) : "–") + cell(hi ? number_text(*hi) : "–") +
         cell(p.text_or("unit", ""), true) + cell(note, true) + "</tr>\n";
  }
  h += "</tbody></table>\n";
  return h;
}

std::string engineering_table(const Node& fit) {
  std::string h =
      "<h3>Engineering quantities</h3>\n<table><thead><tr><th class=\"text\">component</th>"
      "<th class=\"text\">quantity</th><th class=\"text\">symbol</th><th>value</th>"
      "<th>CI low</th><th>CI high</th><th class=\"text\">unit</th></tr></thead><tbody>\n";
  for (const auto& e : fit.array("engineering").items()) {
    const auto lo = e.number_or_null("ci_low"), hi = e.number_or_null("ci_high");
    h += "<tr>" + cell(e.text_or("component", ""), true) + cell(e.text("name"), true) +
         cell(e.text_or("symbol", ""), true) + cell(number_text(e.number("value"))) +
         cell(lo ? number_text(*lo) : "–") + cell(hi ? number_text(*hi) : "–") +
         cell(e.text_or("unit", ""), true) + "</tr>\n";
  }
  h += "</tbody></table>\n";
  return h;
}

std::string fit_summary(const Node& fit) {
  std::string s = "<p class=\"meta\">Fitted model <code>" + escape_html(fit.text("model")) +
                  "</code>; method " + escape_html(fit.text_or("method", "gmwm")) + "; status " +
                  escape_html(fit.text("status"));
  if (fit.has("objective") && fit.at("objective").value().is_number())
    s += "; objective " + number_text(fit.number("objective"));
  if (fit.has("j_test")) {
    const Node j = fit.object("j_test");
    if (j.flag_or("computed", false) && j.number_or_null("p_value"))
      s += "; J-test p-value " + number_text(*j.number_or_null("p_value"), 3);
  }
  s += ".</p>\n";
  const std::string message = fit.text_or("message", "");
  if (!message.empty()) s += "<p class=\"note\">" + escape_html(message) + "</p>\n";
  return s;
}

}  // namespace

void add_fit_blocks(Section& section, const Node& fit, const std::string& unit) {
  section.blocks.push_back({fit_summary(fit), nullptr, ""});
  if (fit.has("wv")) {
    const Wv w = read_wv(fit);
    section.blocks.push_back(
        {"", wv_chart(w, unit),
         "Estimated Haar WV per scale (points; faded: levels outside the fit) with its "
         "confidence band, the fitted total (red) and each component (dashed)."});
    const auto sd = level_sd(fit, w);
    section.blocks.push_back(
        {"", residual_chart(w, sd, unit),
         "(WV − fitted) / sd per fitted level, sd from the WV covariance: most within ±2 when "
         "the model fits."});
    if (fit.has("pooled"))
      section.blocks.push_back(
          {"", pooled_chart(fit, w, unit),
           "Each recording's estimated WV with the one model fitted to all of them."});
  }
  section.blocks.push_back({parameter_table(fit), nullptr, ""});
  section.blocks.push_back({engineering_table(fit), nullptr, ""});
}

}  // namespace latent::report
