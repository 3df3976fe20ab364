// The regression page (`latent regress FILE -o r.json --report r.html`): the series with its fitted
// trajectory and steps, the residuals' WV with the fitted expected WV and its components, and the
// tables of coefficients and noise parameters; for several stations, one table of their trends.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "report/charts.hpp"
#include "report/html_text.hpp"

namespace latent::report {
namespace {

using nlohmann::json;

std::string estimates_table(const Node& arr, const std::string& caption) {
  std::string h = "<table><caption>" + escape_html(caption) +
                  "</caption><thead><tr><th class=\"text\">name</th><th>value</th><th>se</th>"
                  "<th>low</th><th>high</th><th class=\"text\">unit</th></tr></thead><tbody>\n";
  for (const auto& e : arr.items()) {
    auto num = [&](const char* k) {
      const auto v = e.number_or_null(k);
      return v && std::isfinite(*v) ? number_text(*v, 6) : std::string("—");
    };
    h += "<tr><td class=\"text\">" + escape_html(e.text("name")) + "</td><td>" + num("value") +
         "</td><td>" + num("se") + "</td><td>" + num("lo") + "</td><td>" + num("hi") +
         "</td><td class=\"text\">" + escape_html(e.text_or("unit", "")) + "</td></tr>\n";
  }
  return h + "</tbody></table>\n";
}

double coefficient(const Node& station, const std::string& name) {
  for (const auto& c : station.array("coefficients").items())
    if (c.text("name") == name) return c.number("value");
  station.fail("coefficients", "has no '" + name + "' entry");
}

// Positions relative to the intercept, in mm when the unit is metres.
json series_chart(const Node& st) {
  const Node s = st.object("series");
  const auto mjd = s.numbers("mjd");
  const auto fitted = s.numbers("fitted", mjd.size());
  const auto value = s.numbers("value", mjd.size());  // null (NaN) on missing days
  const std::string unit = st.text_or("unit", "");
  const bool metres = unit == "m";
  const double k = metres ? 1e3 : 1.0, ref = coefficient(st, "intercept");
  const std::string shown = metres ? "mm" : unit_or_default(unit);
  json obs = json::array(), fit = json::array();
  for (std::size_t i = 0; i < mjd.size(); ++i) {
    if (std::isfinite(value[i])) obs.push_back({{"mjd", mjd[i]}, {"y", k * (value[i] - ref)}});
    fit.push_back({{"mjd", mjd[i]}, {"y", k * (fitted[i] - ref)}});
  }
  json steps = json::array();
  for (const auto& e : st.array("steps_mjd").items()) {
    if (!e.value().is_number()) e.fail("", "expected a number (MJD)");
    steps.push_back({{"mjd", e.value()}});
  }
  const json x = {{"field", "mjd"},
                  {"type", "quantitative"},
                  {"title", "MJD [day]"},
                  {"scale", {{"zero", false}}}};
  const json y = {{"field", "y"},
                  {"type", "quantitative"},
                  {"title", "position − intercept [" + shown + "]"},
                  {"scale", {{"zero", false}}}};
  json layers =
      json::array({{{"data", {{"values", obs}}},
                    {"mark", {{"type", "point"}, {"filled", true}, {"size", 4}, {"color", "#777"}}},
                    {"encoding", {{"x", x}, {"y", y}}},
                    {"params", json::array({zoom_param()})}},
                   {{"data", {{"values", fit}}},
                    {"mark", {{"type", "line"}, {"color", "#d62728"}, {"strokeWidth", 1.3}}},
                    {"encoding", {{"x", x}, {"y", y}}}}});
  if (!steps.empty())
    layers.push_back({{"data", {{"values", steps}}},
                      {"mark", {{"type", "rule"}, {"color", "#1f77b4"}, {"strokeDash", {4, 3}}}},
                      {"encoding",
                       {{"x", {{"field", "mjd"}, {"type", "quantitative"}}},
                        {"tooltip", json::array({{{"field", "mjd"}, {"title", "step [MJD]"}}})}}}});
  return {{"width", "container"}, {"height", 280}, {"layer", layers}};
}

json wv_chart(const Node& st) {
  const Node w = st.object("residual_wv");
  const auto tau = w.numbers("scale_days");
  const auto v = w.numbers("variance", tau.size());
  const auto lo = w.numbers("ci_low", tau.size());
  const auto hi = w.numbers("ci_high", tau.size());
  const auto fit = w.numbers("fitted", tau.size());
  const std::string unit2 = squared_unit(st.text_or("unit", ""));
  json pts = json::array(), lines = json::array();
  std::vector<double> all;
  for (std::size_t i = 0; i < tau.size(); ++i) {
    pts.push_back({{"tau", tau[i]}, {"wv", v[i]}, {"lo", lo[i]}, {"hi", hi[i]}});
    lines.push_back({{"tau", tau[i]}, {"wv", fit[i]}, {"curve", "fitted (total)"}});
    all.insert(all.end(), {v[i], lo[i], hi[i], fit[i]});
  }
  if (w.has("components")) {
    for (const auto& c : w.array("components").items()) {
      const auto f = c.numbers("fitted", tau.size());
      for (std::size_t i = 0; i < tau.size(); ++i)
        lines.push_back({{"tau", tau[i]}, {"wv", f[i]}, {"curve", c.text("process")}});
    }
  }
  const json ticks_y = decades(all);
  json x = tau_axis(decades(tau));
  x["title"] = "scale τ [day]";
  const json y = log_y("wv", "Haar WV [" + unit2 + "]", ticks_y);
  json band_y = y;
  band_y["field"] = "lo";
  return {
      {"width", "container"},
      {"height", 280},
      {"layer",
       json::array({{{"data", {{"values", pts}}},
                     {"mark", {{"type", "area"}, {"color", "#bbb"}, {"opacity", 0.45}}},
                     {"encoding", {{"x", x}, {"y", band_y}, {"y2", {{"field", "hi"}}}}},
                     {"params", json::array({zoom_param()})}},
                    {{"data", {{"values", pts}}},
                     {"mark", {{"type", "point"}, {"filled", true}, {"color", "#222"}}},
                     {"encoding",
                      {{"x", x},
                       {"y", y},
                       {"tooltip", json::array({{{"field", "tau"}, {"title", "τ [day]"}},
                                                {{"field", "wv"}, {"title", "residual WV"}}})}}}},
                    {{"data", {{"values", lines}}},
                     {"mark", {{"type", "line"}}},
                     {"encoding",
                      {{"x", x},
                       {"y", y},
                       {"color",
                        {{"field", "curve"},
                         {"type", "nominal"},
                         {"title", "expected WV"},
                         {"legend", {{"orient", "bottom"}}}}}}}}})}};
}

void add_station(Page& page, const Node& st, std::size_t index) {
  const std::string who =
      st.text_or("station", "") +
      (st.text_or("component", "").empty() ? std::string() : " (" + st.text("component") + ")");
  Section s{section_id("station", index), who.empty() ? st.text("file") : who, {}};
  s.blocks.push_back(
      {"<p>" +
           escape_html(st.text("file") + ": " + number_text(st.number("n_observed"), 8) + " of " +
                       number_text(st.number("n_grid"), 8) + " days observed (" +
                       number_text(100 * st.number("missing_fraction"), 3) +
                       " % missing), status " + st.text("status") +
                       (st.has("message") ? ": " + st.text("message") : "")) +
           "</p>\n",
       nullptr, ""});
  if (st.has("series"))
    s.blocks.push_back({"", series_chart(st),
                        "Daily positions (gaps are missing days), the fitted trajectory and the "
                        "steps (dashed)."});
  if (st.has("residual_wv"))
    s.blocks.push_back({"", wv_chart(st),
                        "Haar WV of the residuals (zero on missing days) with its 95 % interval, "
                        "and the expected WV of those residuals under the fitted noise."});
  s.blocks.push_back({estimates_table(st.array("coefficients"), "Trajectory"), nullptr, ""});
  if (st.has("derived") && !st.array("derived").items().empty())
    s.blocks.push_back({estimates_table(st.array("derived"), "Seasonal terms"), nullptr, ""});
  if (st.has("noise") && !st.array("noise").items().empty())
    s.blocks.push_back({estimates_table(st.array("noise"), "Noise (per grid step)"), nullptr, ""});
  page.sections.push_back(std::move(s));
}

}  // namespace

Page regress_page(const nlohmann::json& result) {
  const Node root(result, "");
  Page page;
  page.title = "latent regress: " + root.text_or("file", "several stations");
  page.subtitle = "noise " + root.text_or("model", "?") + " · method " +
                  root.text_or("method", "gmwmx") + " · trend per " +
                  root.text_or("trend_per", "year");
  if (root.has("stations")) {
    const auto stations = root.array("stations").items();
    if (stations.empty()) root.fail("stations", "is empty, expected at least one station");
    std::string h =
        "<table><caption>Trends</caption><thead><tr><th class=\"text\">station</th>"
        "<th class=\"text\">component</th><th>trend</th><th>se</th><th>se (white noise)</th>"
        "<th class=\"text\">unit</th><th class=\"text\">status</th></tr></thead><tbody>\n";
    for (const auto& st : stations) {
      if (!st.has("coefficients")) {
        h += "<tr><td class=\"text\">" + escape_html(st.text("file")) +
             "</td><td></td><td>—</td><td>—</td><td>—</td><td></td><td class=\"text\">" +
             escape_html(st.text("status") + ": " + st.text_or("message", "")) + "</td></tr>\n";
        continue;
      }
      for (const auto& c : st.array("coefficients").items()) {
        if (c.text("name") != "trend") continue;
        h += "<tr><td class=\"text\">" + escape_html(st.text_or("station", "")) +
             "</td><td class=\"text\">" + escape_html(st.text_or("component", "")) + "</td><td>" +
             number_text(c.number("value"), 6) + "</td><td>" + number_text(c.number("se"), 4) +
             "</td><td>" + number_text(c.number("se_white_noise"), 4) + "</td><td class=\"text\">" +
             escape_html(c.text_or("unit", "")) + "</td><td class=\"text\">" +
             escape_html(st.text("status")) + "</td></tr>\n";
      }
    }
    page.sections.push_back({"s-trends", "Stations", {{h + "</tbody></table>\n", nullptr, ""}}});
    for (std::size_t i = 0; i < stations.size(); ++i)
      if (stations[i].has("coefficients")) add_station(page, stations[i], i);
  } else {
    add_station(page, root, 0);
  }
  return page;
}

}  // namespace latent::report
