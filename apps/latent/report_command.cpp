// latent report INPUT -o report.html: one self-contained interactive HTML page (Vega-Lite charts,
// tables) from a `fit` or `select` JSON result, or from a `latent imu` output directory
// (its summary.json).
#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "latent/core/error.hpp"
#include "latent/report/report.hpp"

namespace latent::cli {
namespace {

struct ReportArgs {
  std::string input;
  std::string output;
  std::string title;
};

// The JSON file behind INPUT: the file itself, or DIR/summary.json.
std::string json_path(const std::string& input) {
  struct stat st {};
  if (::stat(input.c_str(), &st) != 0)
    throw IoError(fmt::format("input '{}': {}", input, std::strerror(errno)));
  if (!S_ISDIR(st.st_mode)) return input;
  const std::string summary = (std::filesystem::path(input) / "summary.json").string();
  if (::stat(summary.c_str(), &st) != 0)
    throw IoError(fmt::format(
        "input '{}': is a directory without summary.json, expected a fit or select JSON file "
        "or the output directory of latent imu",
        input));
  return summary;
}

std::string read_text(const std::string& path) {
  require_input_file(path, "input");
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  if (!f && !f.eof()) throw IoError(fmt::format("input '{}': could not be read", path));
  return ss.str();
}

// Line and column (1-based) of byte offset `at` of `text`.
std::pair<std::size_t, std::size_t> line_column(const std::string& text, std::size_t at) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < at && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

// nlohmann's parse error gives a byte offset: turned into the line and column of the file. A
// number beyond double ("1e999") is its out_of_range error, located by the number's text.
nlohmann::json parse_json(const std::string& path, const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const auto [line, column] = line_column(text, e.byte == 0 ? 0 : e.byte - 1);
    std::string reason = e.what();
    const std::size_t colon = reason.find(": ", reason.find("parse error"));
    if (colon != std::string::npos) reason = reason.substr(colon + 2);
    throw IoError(fmt::format("input '{}': not valid JSON at line {}, column {}: {}", path, line,
                              column, reason));
  } catch (const nlohmann::json::out_of_range& e) {
    const std::string what = e.what();
    const std::size_t q = what.find('\'');
    const std::string number =
        q == std::string::npos ? "" : what.substr(q + 1, what.find('\'', q + 1) - q - 1);
    const std::size_t at = number.empty() ? std::string::npos : text.find(number);
    if (at == std::string::npos)
      throw IoError(
          fmt::format("input '{}': not valid JSON: a number beyond double precision", path));
    const auto [line, column] = line_column(text, at);
    throw IoError(fmt::format(
        "input '{}': not valid JSON at line {}, column {}: the number {} is beyond double "
        "precision",
        path, line, column, number));
  }
}

void run(const ReportArgs& a) {
  if (a.output != "-" && std::filesystem::path(a.output).extension() != ".html")
    throw UsageError("-o " + a.output + ": expected a file name ending in .html");
  if (validate_only()) return;
  const std::string path = json_path(a.input);
  check_output_paths({{"-o", a.output}}, {path});
  const nlohmann::json result = parse_json(path, read_text(path));
  std::string html;
  try {
    html = report::render_html(result, {a.title});
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(fmt::format("input '{}': {}", path, e.what()));
  }
  write_output(a.output, html);
  if (a.output != "-")
    fmt::print(stderr, "latent: wrote {} ({} kB)\n", a.output, (html.size() + 512) / 1024);
}

}  // namespace
}  // namespace latent::cli

void register_report_command(CLI::App& app) {
  using namespace latent::cli;
  auto* cmd = app.add_subcommand(
      "report",
      "One self-contained interactive HTML page (opens offline) from a fit or select JSON "
      "result or a latent imu output directory");
  auto a = std::make_shared<ReportArgs>();
  cmd->add_option("input", a->input,
                  "A JSON file written by fit or select (-o x.json), or a directory with "
                  "summary.json (latent imu)")
      ->required()
      ->check(file_name());
  cmd->add_option("-o,--output", a->output, "The page to write (.html; - for standard output)")
      ->required()
      ->check(file_name());
  cmd->add_option("--title", a->title, "Title of the page (default: from the result)");
  cmd->callback([a] { run(*a); });
}
