// The three pages: a fit result, a select result and the IMU calibration summary.
#include <string>

#include "latent/core/error.hpp"
#include "report/charts.hpp"
#include "report/html_text.hpp"

namespace latent::report {
namespace {

std::string files_text(const Node& root) {
  if (root.has("files") && root.at("files").value().is_array()) {
    std::string s;
    for (const auto& f : root.array("files").items())
      if (f.value().is_string()) s += (s.empty() ? "" : ", ") + f.value().get<std::string>();
    if (!s.empty()) return s;
  }
  return root.text_or("file", "");
}

std::string column_heading(const Node& column) {
  return "Column " + with_unit(column.text("column"), column.text_or("unit", ""));
}

}  // namespace

ResultKind result_kind(const nlohmann::json& result) {
  const Node root(result, "");
  if (!result.is_object())
    root.fail("", "expected a JSON object: a latent fit or select result, or an imu summary");
  const std::string command = root.text_or("command", "fit");
  if (command == "select") return ResultKind::select;
  if (command == "imu") return ResultKind::imu;
  if (command == "nav mc") return ResultKind::nav_mc;
  if (command == "regress") return ResultKind::regress;
  if (command == "fit") {
    (void)root.array("columns");
    return ResultKind::fit;
  }
  root.fail("command",
            "is '" + command +
                "', expected 'fit', 'select', 'imu', 'nav mc' or 'regress' (the result to report "
                "on)");
}

Page fit_page(const nlohmann::json& result) {
  const Node root(result, "");
  Page page;
  page.title = "latent fit: " + files_text(root);
  page.subtitle = "model " + root.text_or("model", "?") + " · method " +
                  root.text_or("method", "gmwm") +
                  (root.flag_or("pooled", false) ? " · pooled" : "");
  const auto columns = root.array("columns").items();
  if (columns.empty()) root.fail("columns", "is empty, expected at least one column");
  for (std::size_t c = 0; c < columns.size(); ++c) {
    Section s{section_id("column", c), column_heading(columns[c]), {}};
    add_fit_blocks(s, columns[c], columns[c].text_or("unit", ""));
    page.sections.push_back(std::move(s));
  }
  return page;
}

Page select_page(const nlohmann::json& result) {
  const Node root(result, "");
  Page page;
  page.title = "latent select: " + files_text(root);
  page.subtitle = "sub-models of " + root.text_or("model", "?") + " · criterion " +
                  root.text_or("criterion", "wvic") +
                  (root.flag_or("pooled", false) ? " · pooled" : "");
  const auto columns = root.array("columns").items();
  if (columns.empty()) root.fail("columns", "is empty, expected at least one column");
  for (std::size_t c = 0; c < columns.size(); ++c) {
    Section s{section_id("column", c), column_heading(columns[c]), {}};
    add_ranking_block(s, columns[c]);
    add_fit_blocks(s, columns[c].object("fit"), columns[c].text_or("unit", ""));
    page.sections.push_back(std::move(s));
  }
  return page;
}

}  // namespace latent::report
