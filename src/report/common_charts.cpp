// Units, axes and the selection ranking shared by the pages.
#include <algorithm>
#include <cmath>
#include <string>

#include "report/charts.hpp"
#include "report/html_text.hpp"

namespace latent::report {

using nlohmann::json;

std::string unit_or_default(const std::string& unit) { return unit.empty() ? "unit" : unit; }

std::string squared_unit(const std::string& unit) {
  if (unit.empty()) return "unit²";
  if (unit.find_first_of("/·* ^") != std::string::npos) return "(" + unit + ")²";
  return unit + "²";
}

std::string with_unit(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + " [" + unit + "]";
}

json decades(const std::vector<double>& values) {
  double lo = INFINITY, hi = 0;
  for (double v : values)
    if (std::isfinite(v) && v > 0) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  json out = json::array();
  if (!(hi >= lo)) return out;
  const int a = static_cast<int>(std::floor(std::log10(lo))) - 1;
  const int b = static_cast<int>(std::ceil(std::log10(hi))) + 1;
  for (int k = std::max(a, -300); k <= std::min(b, 300); ++k) out.push_back(std::pow(10.0, k));
  return out;
}

json tau_axis(const json& ticks, const std::string& field) {
  json axis = {{"format", "~g"}, {"grid", true}};
  if (!ticks.empty()) axis["values"] = ticks;
  return {{"field", field},
          {"type", "quantitative"},
          {"title", "scale τ [s]"},
          {"scale", {{"type", "log"}}},
          {"axis", axis}};
}

json log_y(const std::string& field, const std::string& title, const json& ticks) {
  json axis = {{"format", ".0e"}, {"grid", true}};
  if (!ticks.empty()) axis["values"] = ticks;
  return {{"field", field},
          {"type", "quantitative"},
          {"title", title},
          {"scale", {{"type", "log"}}},
          {"axis", axis}};
}

json zoom_param() {
  return {{"name", "zoom"}, {"select", {{"type", "interval"}}}, {"bind", "scales"}};
}

std::string section_id(const std::string& prefix, std::size_t index) {
  return prefix + "-" + std::to_string(index + 1);
}

void add_ranking_block(Section& section, const Node& selection) {
  const auto candidates = selection.array("candidates").items();
  json rows = json::array();
  bool all_positive = true;
  std::size_t without = 0;
  for (const auto& c : candidates) {
    const auto criterion = c.number_or_null("criterion");
    if (!criterion || !std::isfinite(*criterion)) {
      ++without;
      continue;
    }
    all_positive = all_positive && *criterion > 0;
    const bool selected = c.flag("selected"), degenerate = c.flag_or("degenerate", false);
    const bool equivalent = c.flag_or("equivalent", false);
    const char* kind = selected     ? "selected"
                       : degenerate ? "degenerate"
                       : equivalent ? "equivalent"
                                    : "other";
    json row = {{"rank", c.number("rank")},          {"model", c.text("model")},
                {"criterion", *criterion},           {"parameters", c.number("parameters")},
                {"status", c.text_or("status", "")}, {"kind", kind}};
    if (const auto o = c.number_or_null("objective")) row["objective"] = *o;
    if (const auto o = c.number_or_null("optimism")) row["optimism"] = *o;
    if (c.has("j_test")) {
      if (const auto p = c.object("j_test").number_or_null("p_value")) row["j_p_value"] = *p;
    }
    rows.push_back(row);
  }
  const std::string criterion_name =
      selection.text_or("criterion_kind", "wvic") == "cv-wvic" ? "CV-WVIC" : "WVIC";
  std::vector<double> values;
  for (const auto& r : rows) values.push_back(r["criterion"].get<double>());
  json x = {{"field", "criterion"},
            {"type", "quantitative"},
            {"title", criterion_name + " (smaller is better)"},
            {"scale", all_positive ? json{{"type", "log"}} : json{{"zero", false}}},
            {"axis", {{"grid", true}}}};
  if (all_positive) x["axis"] = {{"grid", true}, {"format", "~g"}, {"values", decades(values)}};
  auto q = [](const char* f, const char* t, const char* fmt) {
    return json{{"field", f}, {"type", "quantitative"}, {"title", t}, {"format", fmt}};
  };
  json spec = {
      {"width", 520},
      {"height", {{"step", 16}}},
      {"title",
       {{"text", "Model selection: " + criterion_name + " per candidate"}, {"anchor", "start"}}},
      {"data", {{"values", rows}}},
      {"mark", {{"type", "point"}, {"filled", true}, {"size", 80}}},
      {"params",
       json::array({{{"name", "zoom"},
                     {"select", {{"type", "interval"}, {"encodings", json::array({"x"})}}},
                     {"bind", "scales"}}})},
      {"encoding",
       {{"y",
         {{"field", "model"},
          {"type", "nominal"},
          {"title", "candidate (by rank)"},
          {"sort", {{"field", "rank"}, {"op", "min"}, {"order", "ascending"}}}}},
        {"x", x},
        {"color",
         {{"field", "kind"},
          {"type", "nominal"},
          {"title", nullptr},
          {"scale",
           {{"domain", json::array({"selected", "equivalent", "other", "degenerate"})},
            {"range", json::array({"#2ca02c", "#1f77b4", "#5f6b7a", "#c9ccd1"})}}},
          {"legend", {{"orient", "top"}}}}},
        {"shape",
         {{"field", "kind"},
          {"type", "nominal"},
          {"scale",
           {{"domain", json::array({"selected", "equivalent", "other", "degenerate"})},
            {"range", json::array({"diamond", "circle", "circle", "square"})}}},
          {"title", nullptr},
          {"legend", {{"orient", "top"}}}}},
        {"tooltip", json::array({{{"field", "rank"}, {"type", "quantitative"}},
                                 {{"field", "model"}, {"type", "nominal"}},
                                 {{"field", "kind"}, {"type", "nominal"}, {"title", "mark"}},
                                 q("criterion", "criterion", ".6~g"),
                                 q("objective", "objective", ".5~g"),
                                 q("optimism", "optimism", ".5~g"),
                                 {{"field", "parameters"}, {"type", "quantitative"}},
                                 q("j_p_value", "J-test p-value", ".3~g"),
                                 {{"field", "status"}, {"type", "nominal"}}})}}}};
  std::string caption = std::to_string(rows.size()) + " candidates by " + criterion_name +
                        "; selected " + selection.text("selected") +
                        " (green diamond); equivalent ones blue; degenerate ones (a component at "
                        "a bound) grey.";
  if (without) caption += " " + std::to_string(without) + " without a finite criterion not shown.";
  section.blocks.push_back({"", spec, caption});
}

}  // namespace latent::report
