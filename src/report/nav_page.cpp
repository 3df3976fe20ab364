// The navigation Monte Carlo (`latent nav mc -o mc.json`): per filter model the drift at the end of
// each outage against the filter's σ, the average NEES against its χ² band, and the horizontal
// error RMS over the runs against the filter's ±σ and ±3σ envelopes, the outages shaded.
#include <cmath>
#include <string>
#include <vector>

#include "report/charts.hpp"
#include "report/html_text.hpp"

namespace latent::report {
namespace {

using nlohmann::json;

const char* const palette[] = {"#1f3f66", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf"};

std::string td(const std::string& s, bool text = false) {
  return text ? "<td class=\"text\">" + escape_html(s) + "</td>"
              : "<td>" + escape_html(s) + "</td>";
}

std::string summary_table(const std::vector<Node>& filters, const Node& root) {
  std::string h =
      "<table><thead><tr><th class=\"text\">filter model</th><th>states</th>"
      "<th>ANEES in band, all epochs</th><th>in outages</th>";
  const auto outages = root.array("outage_intervals").items();
  for (const auto& o : outages) {
    const auto ab = o.value();
    if (!ab.is_array() || ab.size() != 2 || !ab[0].is_number() || !ab[1].is_number())
      o.fail("", "expected [start, end] in seconds");
    h += "<th>drift " + number_text(ab[0].get<double>(), 6) + "–" +
         number_text(ab[1].get<double>(), 6) + " s RMS / filter σ [m]</th>";
  }
  h += "</tr></thead><tbody>\n";
  for (const auto& f : filters) {
    h += "<tr>" + td(f.text("name"), true) + td(number_text(f.number("states"), 6)) +
         td(number_text(100 * f.number("fraction_of_epochs_in_band"), 3) + " %") +
         td(number_text(100 * f.number("fraction_of_outage_epochs_in_band"), 3) + " %");
    const auto drifts = f.array("outages").items();
    if (drifts.size() != outages.size())
      f.fail("outages", "has " + std::to_string(drifts.size()) + " entries, expected " +
                            std::to_string(outages.size()) + " (one per outage)");
    for (const auto& d : drifts)
      h += td(number_text(d.number("rms_horizontal_m")) + " / " +
              number_text(d.number("mean_sigma_horizontal_m")));
    h += "</tr>\n";
  }
  return h + "</tbody></table>\n";
}

// Shaded rectangles over the outages, below the lines.
json outage_layer(const Node& root) {
  json rects = json::array();
  for (const auto& o : root.array("outage_intervals").items())
    rects.push_back({{"start", o.value()[0]}, {"end", o.value()[1]}});
  return {{"data", {{"values", rects}}},
          {"mark", {{"type", "rect"}, {"color", "#999"}, {"opacity", 0.18}}},
          {"encoding",
           {{"x", {{"field", "start"}, {"type", "quantitative"}}},
            {"x2", {{"field", "end"}}},
            {"tooltip", json::array({{{"field", "start"}, {"title", "outage from [s]"}},
                                     {{"field", "end"}, {"title", "to [s]"}}})}}}};
}

json time_x() { return {{"field", "t"}, {"type", "quantitative"}, {"title", "time [s]"}}; }

json filter_color(const std::vector<Node>& filters) {
  json domain = json::array(), range = json::array();
  for (std::size_t k = 0; k < filters.size(); ++k) {
    domain.push_back(filters[k].text("name"));
    range.push_back(palette[k % std::size(palette)]);
  }
  return {{"field", "filter"},
          {"type", "nominal"},
          {"title", "filter model"},
          {"scale", {{"domain", domain}, {"range", range}}},
          {"legend", {{"orient", "bottom"}}}};
}

json anees_chart(const std::vector<Node>& filters, const Node& root, const std::vector<double>& t) {
  json rows = json::array();
  for (const auto& f : filters) {
    const auto a = f.object("epochs").numbers("anees", t.size());
    for (std::size_t i = 0; i < t.size(); ++i)
      if (std::isfinite(a[i]) && a[i] > 0)
        rows.push_back({{"t", t[i]}, {"anees", a[i]}, {"filter", f.text("name")}});
  }
  const auto band = root.numbers("anees_band");
  if (band.size() != 2) root.fail("anees_band", "expected [low, high]");
  const json y = {{"field", "anees"},
                  {"type", "quantitative"},
                  {"scale", {{"type", "log"}}},
                  {"title", "average NEES (9 states)"}};
  json layers = json::array();
  layers.push_back(outage_layer(root));
  layers.push_back({{"data", {{"values", json::array({{{"lo", band[0]}, {"hi", band[1]}}})}}},
                    {"mark", {{"type", "rect"}, {"color", "#2ca02c"}, {"opacity", 0.15}}},
                    {"encoding",
                     {{"y", {{"field", "lo"}, {"type", "quantitative"}}},
                      {"y2", {{"field", "hi"}}},
                      {"tooltip", json::array({{{"field", "lo"}, {"title", "band low"}},
                                               {{"field", "hi"}, {"title", "band high"}}})}}}});
  layers.push_back(
      {{"data", {{"values", rows}}},
       {"mark", {{"type", "line"}, {"point", true}}},
       {"encoding",
        {{"x", time_x()},
         {"y", y},
         {"color", filter_color(filters)},
         {"tooltip", json::array({{{"field", "filter"}, {"type", "nominal"}},
                                  {{"field", "t"}, {"title", "t [s]"}},
                                  {{"field", "anees"}, {"title", "ANEES"}, {"format", ".4~g"}}})}}},
       {"params", json::array({zoom_param()})}});
  return {{"width", 620},
          {"height", 300},
          {"title", {{"text", "Average NEES and its 95 % χ² band"}, {"anchor", "start"}}},
          {"layer", layers}};
}

json drift_chart(const Node& f, const Node& root, const std::vector<double>& t,
                 const std::string& color) {
  const Node e = f.object("epochs");
  const auto rn = e.numbers("rms_N", t.size()), re = e.numbers("rms_E", t.size());
  const auto sn = e.numbers("sigma_N", t.size()), se = e.numbers("sigma_E", t.size());
  json rows = json::array(), env = json::array();
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double rms = std::hypot(rn[i], re[i]), s = std::hypot(sn[i], se[i]);
    if (!std::isfinite(rms) || !std::isfinite(s)) continue;
    rows.push_back({{"t", t[i]}, {"value", rms}, {"what", "error RMS over the runs"}});
    rows.push_back({{"t", t[i]}, {"value", s}, {"what", "filter σ"}});
    env.push_back({{"t", t[i]}, {"s3", 3 * s}, {"s", s}});
  }
  const json y = {{"field", "value"}, {"type", "quantitative"}, {"title", "horizontal [m]"}};
  json layers = json::array();
  layers.push_back(outage_layer(root));
  layers.push_back(
      {{"data", {{"values", env}}},
       {"mark", {{"type", "area"}, {"color", color}, {"opacity", 0.12}}},
       {"encoding",
        {{"x", time_x()},
         {"y", {{"field", "s3"}, {"type", "quantitative"}, {"title", "horizontal [m]"}}},
         {"tooltip", json::array({{{"field", "t"}, {"title", "t [s]"}},
                                  {{"field", "s3"}, {"title", "3σ [m]"}, {"format", ".4~g"}}})}}}});
  layers.push_back(
      {{"data", {{"values", rows}}},
       {"mark", {{"type", "line"}, {"color", color}}},
       {"encoding",
        {{"x", time_x()},
         {"y", y},
         {"strokeDash",
          {{"field", "what"},
           {"type", "nominal"},
           {"title", nullptr},
           {"scale",
            {{"domain", json::array({"error RMS over the runs", "filter σ"})},
             {"range", json::array({json::array({1, 0}), json::array({6, 4})})}}},
           {"legend", {{"orient", "bottom"}}}}},
         {"tooltip", json::array({{{"field", "what"}, {"type", "nominal"}},
                                  {{"field", "t"}, {"title", "t [s]"}},
                                  {{"field", "value"}, {"title", "[m]"}, {"format", ".4~g"}}})}}},
       {"params", json::array({zoom_param()})}});
  return {{"width", 620},
          {"height", 260},
          {"title",
           {{"text", "Horizontal error: " + f.text("name") + " (shaded: 3σ envelope)"},
            {"anchor", "start"}}},
          {"layer", layers}};
}

}  // namespace

Page nav_mc_page(const nlohmann::json& result) {
  const Node root(result, "");
  Page page;
  page.title = "latent nav mc: " + root.text_or("trajectory", "");
  std::string sub = number_text(root.number("runs"), 8) + " runs";
  if (const auto s = root.number_or_null("span_s")) sub += " of " + number_text(*s, 6) + " s";
  if (const auto g = root.number_or_null("gnss_rate_hz"))
    sub += " · GNSS " + number_text(*g, 6) + " Hz";
  if (const auto g = root.number_or_null("gnss_sigma_m")) sub += ", σ " + number_text(*g, 4) + " m";
  if (const auto seed = root.number_or_null("seed")) sub += " · seed " + number_text(*seed, 20);
  if (!root.text_or("noise_recording", "").empty())
    sub += " · noise from " + root.text("noise_recording");
  page.subtitle = sub;
  const auto filters = root.array("filters").items();
  if (filters.empty()) root.fail("filters", "is empty, expected at least one filter model");
  const auto t = root.object("epochs").numbers("t_s");
  page.sections.push_back(
      {"summary",
       "Filter models on the same realisations",
       {{summary_table(filters, root), nullptr, ""},
        {"", anees_chart(filters, root, t),
         "Average over the runs of the NEES of position, velocity and attitude errors (9 states) "
         "against its two-sided 95 % χ² band (green); outages shaded. Above the band the filter "
         "is overconfident, below it conservative."}}});
  Section drift{"drift", "Horizontal error against the filter's σ", {}};
  for (std::size_t k = 0; k < filters.size(); ++k)
    drift.blocks.push_back(
        {"", drift_chart(filters[k], root, t, palette[k % std::size(palette)]),
         "RMS over the runs of the horizontal position error (solid) against the filter's "
         "predicted σ averaged over the runs (dashed) and its 3σ envelope (shaded)."});
  page.sections.push_back(std::move(drift));
  return page;
}

}  // namespace latent::report
