// The report page: its kinds, its shape (one file, CSP, nothing loaded from anywhere), the specs
// it builds from the numbers of the result, and bad JSON named by its pointer.
#include "latent/report/report.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "report/assets.hpp"

namespace latent::report {
namespace {

using nlohmann::json;

json imu_fixture() {
  std::ifstream f(std::string(LATENT_SOURCE_DIR) + "/tests/report/data/imu_summary.json");
  std::stringstream ss;
  ss << f.rdbuf();
  return json::parse(ss.str());
}

// A select result and a fit result made of the fixture's first two axes (what `latent select`
// and `latent fit` write per column).
json select_result() {
  const json imu = imu_fixture();
  json s = {{"command", "select"}, {"file", "a.csv"}, {"model", "WN+RW+DR+GM"}};
  for (int a = 0; a < 2; ++a) s["columns"].push_back(imu["axes"][a]["selection"]);
  return s;
}

json fit_result() {
  const json imu = imu_fixture();
  json f = {{"file", "a.csv"}, {"method", "gmwm"}, {"model", "WN+RW+GM"}, {"pooled", false}};
  for (int a = 0; a < 2; ++a) f["columns"].push_back(imu["axes"][a]["selection"]["fit"]);
  return f;
}

std::string error_of(const json& j) {
  try {
    (void)render_html(j);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(no error)";
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

// The page without the bodies of its <script> elements that hold the three libraries.
std::string without_libraries(const std::string& html) {
  std::string out = html;
  for (auto lib : {assets::vega_js(), assets::vega_lite_js(), assets::vega_embed_js()}) {
    const std::string head(lib.substr(0, 200));
    const std::size_t b = out.find(head);
    EXPECT_NE(b, std::string::npos) << "library not inlined";
    if (b == std::string::npos) continue;
    const std::size_t e = out.find("</script>", b);
    out.erase(b, e - b);
  }
  return out;
}

const json& chart_spec(const Page& p, std::size_t section, std::size_t chart) {
  std::size_t k = 0;
  for (const auto& b : p.sections.at(section).blocks)
    if (b.is_chart() && k++ == chart) return b.spec;
  throw std::out_of_range("no such chart");
}

TEST(Report, KindsOfResult) {
  EXPECT_EQ(result_kind(fit_result()), ResultKind::fit);
  EXPECT_EQ(result_kind(select_result()), ResultKind::select);
  EXPECT_EQ(result_kind(imu_fixture()), ResultKind::imu);
  EXPECT_THROW(result_kind(json::array()), InvalidArgument);
  EXPECT_NE(error_of(json::array({1, 2})).find("report: /: expected a JSON object"),
            std::string::npos);
  EXPECT_NE(error_of({{"command", "wv"}})
                .find("/command: is 'wv', expected 'fit', 'select', 'imu', 'nav mc' or 'regress'"),
            std::string::npos);
  EXPECT_NE(error_of({{"file", "x"}}).find("/columns: missing"), std::string::npos);
}

// A nav mc result with two filters, three epochs and one outage (the shape `latent nav mc -o`
// writes, tested end to end in report_browser_test.cpp).
json nav_mc_result() {
  auto filter = [](const std::string& name, double scale) {
    return json{{"name", name},
                {"states", 9},
                {"fraction_of_epochs_in_band", 0.5},
                {"fraction_of_outage_epochs_in_band", 0.25},
                {"outages", json::array({{{"start_s", 1.0},
                                          {"end_s", 2.0},
                                          {"rms_horizontal_m", 3.0 * scale},
                                          {"mean_sigma_horizontal_m", 2.5}}})},
                {"epochs",
                 {{"anees", {9.0, 8.5 * scale, 9.5}},
                  {"rms_N", {0.1, 3.0 * scale, 0.2}},
                  {"rms_E", {0.1, 4.0 * scale, 0.2}},
                  {"sigma_N", {0.1, 3.0, 0.2}},
                  {"sigma_E", {0.1, 4.0, 0.2}}}}};
  };
  return {{"command", "nav mc"},
          {"trajectory", "t.csv"},
          {"runs", 10},
          {"anees_band", {7.2, 10.9}},
          {"outage_intervals", json::array({json::array({1.0, 2.0})})},
          {"epochs", {{"t_s", {0.0, 1.5, 3.0}}, {"in_outage", {false, true, false}}}},
          {"filters", json::array({filter("gmwm", 1.0), filter("wn", 2.0)})}};
}

TEST(Report, NavMonteCarloPageShowsNeesBandAndEachFiltersEnvelope) {
  const json r = nav_mc_result();
  EXPECT_EQ(result_kind(r), ResultKind::nav_mc);
  const Page p = nav_mc_page(r);
  ASSERT_EQ(p.sections.size(), 2u);
  EXPECT_EQ(p.chart_count(), 3);  // NEES + one drift chart per filter
  // The summary table: a row per filter, the drift against σ of each outage.
  const std::string& table = p.sections[0].blocks[0].html;
  EXPECT_EQ(count(table, "<tr>"), 3u);
  EXPECT_NE(table.find("drift 1–2 s RMS / filter σ [m]"), std::string::npos) << table;
  EXPECT_NE(table.find("6 / 2.5"), std::string::npos) << table;
  // NEES chart: the outage rectangle, the band [7.2, 10.9], the filters' ANEES.
  const json& nees = p.sections[0].blocks[1].spec;
  ASSERT_EQ(nees["layer"].size(), 3u);
  EXPECT_EQ(nees["layer"][0]["data"]["values"][0]["start"], 1.0);
  EXPECT_EQ(nees["layer"][1]["data"]["values"][0]["lo"], 7.2);
  EXPECT_EQ(nees["layer"][1]["data"]["values"][0]["hi"], 10.9);
  EXPECT_EQ(nees["layer"][2]["data"]["values"].size(), 6u);
  EXPECT_EQ(nees["layer"][2]["data"]["values"][4]["anees"], 17.0);  // wn at 1.5 s
  // Drift chart of "wn": RMS √(6² + 8²) = 10 at 1.5 s, σ √(3² + 4²) = 5 and the 3σ envelope 15.
  const json& wn = p.sections[1].blocks[1].spec;
  EXPECT_EQ(wn["layer"][1]["data"]["values"][1]["s3"], 15.0);
  EXPECT_EQ(wn["layer"][2]["data"]["values"][2]["value"], 10.0);
  EXPECT_EQ(wn["layer"][2]["data"]["values"][3]["value"], 5.0);
  // Bad shapes name their pointer.
  json bad = r;
  bad["filters"][1]["epochs"]["anees"] = {1.0};
  EXPECT_NE(error_of(bad).find("/filters/1/epochs/anees"), std::string::npos) << error_of(bad);
  bad = r;
  bad["filters"] = json::array();
  EXPECT_NE(error_of(bad).find("/filters: is empty"), std::string::npos);
}

// A `latent regress --json` result of one station: 4 grid days (one missing), two WV levels.
json regress_result() {
  json e = {{"name", "intercept"}, {"value", 1.5}, {"se", 0.1},
            {"lo", 1.3},           {"hi", 1.7},    {"unit", "m"}};
  json t = {{"name", "trend"},       {"value", 0.003}, {"se", 1e-4},
            {"lo", 0.0028},          {"hi", 0.0032},   {"unit", "m/yr"},
            {"se_white_noise", 1e-5}};
  return {{"command", "regress"},
          {"file", "S.mom"},
          {"model", "WN+FL"},
          {"method", "gmwmx"},
          {"station", "S"},
          {"component", ""},
          {"unit", "m"},
          {"status", "ok"},
          {"n_grid", 4},
          {"n_observed", 3},
          {"missing_fraction", 0.25},
          {"steps_mjd", {55001.5}},
          {"coefficients", {e, t}},
          {"derived", json::array()},
          {"noise",
           {{{"name", "WN.sigma2"},
             {"value", 1e-6},
             {"se", 1e-7},
             {"lo", 8e-7},
             {"hi", 1.2e-6},
             {"unit", "m²"}}}},
          {"residual_wv",
           {{"scale_days", {2, 4}},
            {"variance", {1e-6, 5e-7}},
            {"ci_low", {5e-7, 2e-7}},
            {"ci_high", {2e-6, 1e-6}},
            {"fitted", {9e-7, 6e-7}},
            {"components", {{{"process", "WN"}, {"fitted", {9e-7, 6e-7}}}}}}},
          {"series",
           {{"mjd", {55000.5, 55001.5, 55002.5, 55003.5}},
            {"value", {1.5, nullptr, 1.52, 1.53}},
            {"fitted", {1.5, 1.51, 1.52, 1.53}}}}};
}

TEST(Report, RegressPageShowsSeriesStepsAndResidualWv) {
  const json r = regress_result();
  EXPECT_EQ(result_kind(r), ResultKind::regress);
  const Page p = regress_page(r);
  ASSERT_EQ(p.sections.size(), 1u);
  EXPECT_EQ(p.chart_count(), 2);
  const json& series = chart_spec(p, 0, 0);
  // Observed days only (the missing one is not a point), in mm relative to the intercept.
  EXPECT_EQ(series["layer"][0]["data"]["values"].size(), 3u);
  EXPECT_NEAR(series["layer"][0]["data"]["values"][1]["y"].get<double>(), 20.0, 1e-12);
  EXPECT_EQ(series["layer"][1]["data"]["values"].size(), 4u);  // the fitted curve: every day
  EXPECT_EQ(series["layer"][2]["mark"]["type"], "rule");       // the step
  EXPECT_DOUBLE_EQ(series["layer"][2]["data"]["values"][0]["mjd"].get<double>(), 55001.5);
  const json& wv = chart_spec(p, 0, 1);
  EXPECT_EQ(wv["layer"][2]["data"]["values"].size(), 4u);  // total + one component, 2 levels
  EXPECT_NE(p.sections[0].blocks.back().html.find("WN.sigma2"), std::string::npos);
  // Several stations: a table of trends, then one section per station that has a result.
  json many = {{"command", "regress"}, {"model", "WN+FL"}};
  json st = r;
  st.erase("series");
  many["stations"] = {st, {{"file", "bad.mom"}, {"status", "error"}, {"message", "oops"}}};
  const Page q = regress_page(many);
  ASSERT_EQ(q.sections.size(), 2u);
  EXPECT_NE(q.sections[0].blocks[0].html.find("oops"), std::string::npos);
  EXPECT_EQ(q.chart_count(), 1);  // the WV chart (the series is only in a one-station result)
  json bad = r;
  bad["residual_wv"]["fitted"] = {1.0};
  EXPECT_NE(error_of(bad).find("/residual_wv/fitted"), std::string::npos);
}

TEST(Report, OneSelfContainedFileThatLoadsNothing) {
  for (const json& r :
       {fit_result(), select_result(), imu_fixture(), nav_mc_result(), regress_result()}) {
    const std::string html = render_html(r);
    SCOPED_TRACE(r.value("command", "fit"));
    EXPECT_TRUE(html.starts_with("<!DOCTYPE html>"));
    EXPECT_NE(html.find("<meta http-equiv=\"Content-Security-Policy\" content=\"default-src "
                        "'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; "
                        "img-src data:;"),
              std::string::npos);
    // Five scripts (page, vega, vega-lite, vega-embed, the specs), none with a src; no link.
    const std::string own = without_libraries(html);
    EXPECT_EQ(count(own, "<script"), 5u);
    EXPECT_EQ(count(html, "</script>"), 5u);
    EXPECT_EQ(count(own, "<script>"), 4u);
    const std::regex external(R"((src|href)\s*=\s*["']?\s*(https?:|//))", std::regex::icase);
    EXPECT_FALSE(std::regex_search(html, external));
    EXPECT_EQ(html.find("<link"), std::string::npos);
    EXPECT_EQ(own.find("@import"), std::string::npos);
    EXPECT_EQ(own.find("url("), std::string::npos);
    // Outside the libraries' code no URL at all (no $schema, no font, no CDN).
    EXPECT_EQ(own.find("http://"), std::string::npos);
    EXPECT_EQ(own.find("https://"), std::string::npos);
    EXPECT_NE(own.find("Vega 6."), std::string::npos);
  }
}

TEST(Report, LibrariesAreTheBuildsFromNpm) {
  EXPECT_GT(assets::vega_js().size(), 100000u);
  EXPECT_GT(assets::vega_lite_js().size(), 100000u);
  EXPECT_GT(assets::vega_embed_js().size(), 10000u);
  EXPECT_NE(assets::vega_lite_js().find("vegaLite"), std::string::npos);
  EXPECT_NE(assets::vega_embed_js().find("vegaEmbed"), std::string::npos);
  EXPECT_NE(assets::page_js().find("data-charts-rendered"), std::string::npos);
  EXPECT_NE(assets::page_css().find("font-family"), std::string::npos);
}

TEST(Report, ChartsPerKindAndPerColumn) {
  const Page fit = fit_page(fit_result());
  ASSERT_EQ(fit.sections.size(), 2u);
  EXPECT_EQ(fit.chart_count(), 4);  // WV + residuals per column
  const Page sel = select_page(select_result());
  EXPECT_EQ(sel.chart_count(), 6);  // ranking + WV + residuals per column
  const Page imu = imu_page(imu_fixture());
  ASSERT_EQ(imu.sections.size(), 7u);  // datasheet + 6 axes
  EXPECT_EQ(imu.chart_count(), 24);    // AD, ranking, WV, residuals per axis
  // The datasheet table has a row per entry.
  const std::string& sheet = imu.sections[0].blocks[0].html;
  EXPECT_EQ(count(sheet, "<tr>"), imu_fixture()["datasheet"].size() + 1);
  const std::string html = render_page(imu);
  EXPECT_EQ(count(html, "<div class=\"chart\" id=\"chart-"), 24u);
}

TEST(Report, WvChartHasLogAxesWithUnitsAndTheResultsNumbers) {
  const json r = fit_result();
  const json& col = r["columns"][0];
  const json spec = chart_spec(fit_page(r), 0, 0);
  const json& layers = spec["layer"];
  ASSERT_EQ(layers.size(), 4u);  // band, components, total, estimate
  const json& x = layers[3]["encoding"]["x"];
  EXPECT_EQ(x["scale"]["type"], "log");
  EXPECT_EQ(x["title"], "scale τ [s]");
  EXPECT_EQ(layers[3]["encoding"]["y"]["scale"]["type"], "log");
  EXPECT_EQ(layers[3]["encoding"]["y"]["title"], "wavelet variance [(rad/s)²]");
  EXPECT_EQ(layers[0]["params"][0]["bind"], "scales");  // zoom and pan
  const auto& points = layers[3]["data"]["values"];
  ASSERT_EQ(points.size(), col["wv"]["variance"].size());
  EXPECT_EQ(points[2]["wv"].get<double>(), col["wv"]["variance"][2].get<double>());
  EXPECT_EQ(points[2]["ci_high"].get<double>(), col["wv"]["ci_high"][2].get<double>());
  EXPECT_EQ(layers[0]["data"]["values"].size(), col["wv"]["ci_low"].size());
  // The band is light, below the lines.
  EXPECT_LT(layers[0]["mark"]["opacity"].get<double>(), 0.3);
  // Each component is there: one line per component over the levels.
  std::size_t n_parts = layers[1]["data"]["values"].size();
  EXPECT_EQ(n_parts, col["wv"]["components"].size() * col["wv"]["variance"].size());
  EXPECT_EQ(layers[2]["data"]["values"][0]["value"].get<double>(),
            col["wv"]["fitted"][0].get<double>());
}

TEST(Report, ResidualsAreStandardisedByTheWvCovariance) {
  const json r = fit_result();
  const json& col = r["columns"][1];
  const json spec = chart_spec(fit_page(r), 1, 1);
  const auto& rows = spec["layer"][3]["data"]["values"];
  ASSERT_FALSE(rows.empty());
  // wv_covariance covers every level, or the fitted ones (levels.first … levels.last).
  const int first = col["levels"]["first"];
  const bool all = col["wv_covariance"].size() == col["wv"]["variance"].size();
  for (const auto& row : rows) {
    const int l = row["level"].get<int>() - 1;
    const int i = all ? l : l - (first - 1);
    const double v = col["wv"]["variance"][l], f = col["wv"]["fitted"][l];
    const double c = col["wv_covariance"][i][i];
    EXPECT_NEAR(row["z"].get<double>(), (v - f) / std::sqrt(c),
                1e-9 * std::abs(row["z"].get<double>()) + 1e-12);
  }
}

TEST(Report, RankingMarksSelectedEquivalentAndDegenerate) {
  const json r = select_result();
  const json spec = chart_spec(select_page(r), 0, 0);
  const auto& rows = spec["data"]["values"];
  std::size_t finite = 0, selected = 0, degenerate = 0;
  for (const auto& c : r["columns"][0]["candidates"]) {
    finite += c["criterion"].is_number();
    degenerate +=
        c["criterion"].is_number() && c["degenerate"].get<bool>() && !c["selected"].get<bool>();
  }
  ASSERT_EQ(rows.size(), finite);
  std::size_t marked_degenerate = 0;
  for (const auto& row : rows) {
    if (row["kind"] == "selected") {
      ++selected;
      EXPECT_EQ(row["model"], r["columns"][0]["selected"]);
    }
    marked_degenerate += row["kind"] == "degenerate";
  }
  EXPECT_EQ(selected, 1u);
  EXPECT_EQ(marked_degenerate, degenerate);
  EXPECT_EQ(spec["encoding"]["y"]["sort"]["field"], "rank");
}

TEST(Report, ReadOffLinesHaveTheirSlopeThroughTheirPoint) {
  const json imu = imu_fixture();
  const json spec = chart_spec(imu_page(imu), 1, 0);
  const auto& lines = spec["layer"][2]["data"]["values"];
  ASSERT_FALSE(lines.empty());
  for (const auto& ro : imu["axes"][0]["readoffs"]) {
    const std::string name =
        ro["symbol"].get<std::string>() + " (" + ro["name"].get<std::string>() + ")";
    int n = 0;
    for (const auto& p : lines) {
      if (p["readoff"] != name) continue;
      ++n;
      const double expect =
          ro["adev"].get<double>() *
          std::pow(p["tau"].get<double>() / ro["tau_s"].get<double>(), ro["slope"].get<double>());
      EXPECT_NEAR(p["adev"].get<double>(), expect, 1e-12 * expect);
    }
    EXPECT_GT(n, 1) << name;
  }
  EXPECT_EQ(spec["layer"][1]["encoding"]["y"]["title"], "Allan deviation [rad/s]");
}

TEST(Report, TitleOptionAndEscaping) {
  json r = fit_result();
  r["columns"][0]["column"] = "<script>alert(1)</script>";
  const std::string html = render_html(r, {"My <b> report"});
  EXPECT_NE(html.find("<title>My &lt;b&gt; report</title>"), std::string::npos);
  EXPECT_NE(html.find("Column &lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_EQ(html.find("<script>alert(1)"), std::string::npos);
  EXPECT_EQ(count(html, "</script>"), 5u);
}

TEST(Report, BadShapesNameTheirJsonPointer) {
  struct Case {
    std::function<void(json&)> damage;
    bool imu;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](json& j) { j["columns"][0]["wv"].erase("variance"); }, false,
       "report: /columns/0/wv/variance: missing"},
      {[](json& j) { j["columns"][1]["wv"]["variance"] = "x"; }, false,
       "/columns/1/wv/variance: is a string, expected an array"},
      {[](json& j) { j["columns"][0]["wv"]["variance"][3] = "a"; }, false,
       "/columns/0/wv/variance/3: is a string, expected a number"},
      {[](json& j) { j["columns"][0]["wv"]["ci_low"].erase(0); }, false,
       "/columns/0/wv/ci_low: has"},
      {[](json& j) { j["columns"][0]["parameters"][1].erase("value"); }, false,
       "/columns/0/parameters/1/value: missing"},
      {[](json& j) { j["columns"][0]["engineering"] = json::object(); }, false,
       "/columns/0/engineering: is an object, expected an array"},
      {[](json& j) { j["columns"] = json::array(); }, false, "/columns: is empty"},
      {[](json& j) { j["columns"][0] = 5; }, false, "/columns/0: is a number, expected an object"},
      {[](json& j) { j["axes"][2]["allan"].erase("tau_s"); }, true, "/axes/2/allan/tau_s: missing"},
      {[](json& j) { j["axes"][0]["readoffs"][1]["slope"] = "flat"; }, true,
       "/axes/0/readoffs/1/slope: is a string, expected a number"},
      {[](json& j) { j["axes"][5].erase("selection"); }, true, "/axes/5/selection: missing"},
      {[](json& j) { j["axes"][1]["selection"]["candidates"][0].erase("selected"); }, true,
       "/axes/1/selection/candidates/0/selected: missing"},
      {[](json& j) { j.erase("datasheet"); }, true, "/datasheet: missing"},
      {[](json& j) { j["datasheet"][3]["gmwm"] = json::object(); }, true,
       "/datasheet/3/gmwm/value: missing"},
  };
  for (const auto& c : cases) {
    json j = c.imu ? imu_fixture() : fit_result();
    c.damage(j);
    const std::string e = error_of(j);
    EXPECT_NE(e.find(c.message), std::string::npos) << e << "\nexpected: " << c.message;
  }
  // null is allowed where the schema says so: a datasheet entry without GMWM or Allan value.
  json j = imu_fixture();
  j["datasheet"][0]["gmwm"] = nullptr;
  j["datasheet"][0]["allan"] = nullptr;
  EXPECT_NO_THROW((void)render_html(j));
}

TEST(Report, FitWithoutWvGivesItsTables) {
  json r = fit_result();
  r["columns"][0].erase("wv");
  r["columns"][0]["method"] = "mle";
  const Page p = fit_page(r);
  EXPECT_EQ(p.chart_count(), 2);
  EXPECT_NE(render_page(p).find("Engineering quantities"), std::string::npos);
}

}  // namespace
}  // namespace latent::report
