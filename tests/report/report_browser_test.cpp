// The report in a real browser: Debian's headless Chromium opens pages made by the real CLI
// (fit, pooled fit, select, the imu summary fixture) with the network disabled, and the page
// script's marker on <body> must say that every chart rendered SVG marks and that nothing was
// logged as an error or warning. Skipped only when chromium is not installed.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "testing/temp_dir.hpp"

namespace latent::testing {
namespace {

namespace fs = std::filesystem;

std::string read_all(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string find_chromium() {
  if (const char* env = std::getenv("LATENT_CHROMIUM")) return env;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin");
  for (std::string dir; std::getline(dirs, dir, ':');)
    for (const char* name : {"chromium", "chromium-browser"}) {
      const fs::path p = fs::path(dir) / name;
      if (::access(p.c_str(), X_OK) == 0) return p.string();
    }
  return "";
}

int run(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string cli(const std::string& args) {
  return std::string("'") + LATENT_CLI_PATH + "' " + args + " 2>>cli.log";
}

struct Rendered {
  std::map<std::string, std::string> body;  // data-* attributes of <body>
  std::string messages;                     // what the page recorded (errors, warnings)
  std::string browser_log;                  // console lines Chromium logged on stderr
};

class ReportInBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    chromium_ = find_chromium();
    if (chromium_.empty())
      GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it)";
    fs::current_path(dir_.path());
  }
  void TearDown() override { fs::current_path(fs::temp_directory_path()); }

  // Opens `page` with every network path closed (no DNS, a dead proxy) on top of the page's
  // own CSP, lets Vega run for up to 20 s of virtual time and reads the DOM back.
  // A headless start that never ran the page script (no data-report-done: the browser, not the
  // page, failed — seen once in a parallel ctest run) is retried once, and says so.
  Rendered open(const fs::path& page) {
    Rendered r = open_once(page);
    if (r.body.count("data-report-done") == 0) {
      std::fprintf(stderr, "%s: the page script did not finish; opening it again\n",
                   page.filename().c_str());
      r = open_once(page);
    }
    return r;
  }

  Rendered open_once(const fs::path& page) {
    const fs::path dom = dir_ / (page.stem().string() + ".dom"), log = dir_ / "chromium.log";
    const std::string cmd =
        "timeout 120 '" + chromium_ +
        "' --headless --no-sandbox --disable-gpu --no-first-run --disable-extensions "
        "--disable-background-networking --disable-component-update --disable-sync "
        "--host-resolver-rules='MAP * ~NOTFOUND' --proxy-server=127.0.0.1:9 "
        "--user-data-dir='" +
        (dir_ / "profile").string() +
        "' --enable-logging=stderr --v=0 --virtual-time-budget=20000 --dump-dom 'file://" +
        fs::absolute(page).string() + "' >'" + dom.string() + "' 2>'" + log.string() + "'";
    EXPECT_EQ(run(cmd), 0) << cmd << "\n" << read_all(log);
    Rendered r;
    const std::string html = read_all(dom);
    std::smatch m;
    // The last <body ...> of the dump is the real one (the inlined page script mentions the tag).
    std::string body_tag;
    const std::regex body_re("<body([^>]*)>");
    for (auto it = std::sregex_iterator(html.begin(), html.end(), body_re);
         it != std::sregex_iterator(); ++it)
      body_tag = (*it)[1];
    const std::regex attr_re(R"re((data-[a-z-]+)="([^"]*)")re");
    for (auto it = std::sregex_iterator(body_tag.begin(), body_tag.end(), attr_re);
         it != std::sregex_iterator(); ++it)
      r.body[(*it)[1]] = (*it)[2];
    if (std::regex_search(html, m, std::regex(R"(<pre id="latent-messages">([\s\S]*?)</pre>)")))
      r.messages = m[1];
    std::istringstream lines(read_all(log));
    for (std::string line; std::getline(lines, line);)
      if (line.find("CONSOLE") != std::string::npos || line.find("Uncaught") != std::string::npos ||
          line.find("Refused to") != std::string::npos)
        r.browser_log += line + "\n";
    return r;
  }

  // Every chart of the page drew marks, and nothing was logged.
  void expect_rendered(const fs::path& page, int charts) {
    SCOPED_TRACE(page.string());
    const auto t0 = std::chrono::steady_clock::now();
    const Rendered r = open(page);
    std::fprintf(stderr, "%s: %.1f s in chromium, marks %s\n", page.filename().c_str(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                 r.body.count("data-chart-marks") ? r.body.at("data-chart-marks").c_str() : "-");
    ASSERT_EQ(r.body.count("data-report-done"), 1u) << "the page script did not finish";
    EXPECT_EQ(r.body.at("data-charts-total"), std::to_string(charts));
    EXPECT_EQ(r.body.at("data-charts-rendered"), std::to_string(charts));
    std::stringstream marks(r.body.at("data-chart-marks"));
    int n = 0;
    for (std::string count; std::getline(marks, count, ',');) {
      EXPECT_GT(std::stoi(count), 0) << "chart " << n + 1 << " has no SVG mark";
      ++n;
    }
    EXPECT_EQ(n, charts);
    EXPECT_EQ(r.body.at("data-errors"), "0") << r.messages;
    EXPECT_EQ(r.body.at("data-warnings"), "0") << r.messages;
    EXPECT_EQ(r.browser_log, "");
  }

  void make(const std::string& args) { ASSERT_EQ(run(cli(args)), 0) << read_all(dir_ / "cli.log"); }

  std::string chromium_;
  TempDir dir_;
};

TEST_F(ReportInBrowser, FitAndPooledFitPagesRenderEveryChartOffline) {
  const std::string model = "'WN(1e-4)+RW(1e-9)+GM(beta=0.5,sigma2_gm=1e-6)'";
  make("simulate --model " + model + " --n 100000 --rate 100 --seed 3 --names gyro_x -o a.csv");
  make("simulate --model " + model + " --n 60000 --rate 100 --seed 4 --names gyro_x -o b.csv");
  make("fit a.csv --rate 100 --unit rad/s --model WN+RW+GM -q -o fit.json --report fit.html");
  expect_rendered("fit.html", 2);
  // latent report on the JSON gives the same page as --report.
  make("report fit.json -o fit2.html");
  EXPECT_EQ(read_all(dir_ / "fit.html"), read_all(dir_ / "fit2.html"));
  make("fit a.csv b.csv --pool --rate 100 --unit rad/s --model WN+RW+GM -q --report pool.html");
  expect_rendered("pool.html", 3);
}

TEST_F(ReportInBrowser, SelectAndImuPagesRenderEveryChartOffline) {
  make(
      "simulate --model 'WN(1e-4)+RW(1e-9)+GM(beta=0.5,sigma2_gm=1e-6)' --n 100000 --rate 100 "
      "--seed 3 -o a.csv");
  make("select a.csv --rate 100 --unit rad/s --model WN+RW+DR+2*GM -q -o sel.json");
  make("report sel.json -o sel.html --title 'Gyro selection'");
  expect_rendered("sel.html", 3);
  fs::create_directory(dir_ / "calib");
  fs::copy_file(fs::path(LATENT_SOURCE_DIR) / "tests/report/data/imu_summary.json",
                dir_ / "calib/summary.json");
  make("report calib -o imu.html");
  expect_rendered("imu.html", 24);
}

// latent nav mc --report: the NEES chart and one drift chart per compared filter model.
TEST_F(ReportInBrowser, NavMonteCarloPageRendersEveryChartOffline) {
  {
    std::ofstream t(dir_ / "traj.csv");
    t << "t_s,x_N_m,x_E_m,x_D_m,roll_rad,pitch_rad,yaw_rad\n";
    for (int i = 0; i <= 600; ++i) t << i / 100.0 << "," << i / 100.0 << ",0,0,0,0,0\n";
  }
  for (const char* d : {"bias", "wn"}) fs::create_directory(dir_ / d);
  std::ofstream(dir_ / "bias" / "gyro_models.txt") << "RC(sigma2=1e-8)+WN(sigma2=1e-8)\n";
  std::ofstream(dir_ / "wn" / "gyro_models.txt") << "WN(sigma2=1e-8)\n";
  make(
      "nav mc --trajectory traj.csv --runs 4 --outage 2-4 --truth-gyro 'RC(1e-8)+WN(1e-8)' "
      "--compare bias,wn -o mc.json --report mc.html");
  expect_rendered("mc.html", 3);
  make("report mc.json -o mc2.html");
  EXPECT_EQ(read_all(dir_ / "mc.html"), read_all(dir_ / "mc2.html"));
}

// latent regress --report: the series and the residual WV.
TEST_F(ReportInBrowser, RegressPageRendersEveryChartOffline) {
  {
    std::ofstream m(dir_ / "S.mom");
    m << "# sampling period 1.0\n# offset 55400.0\n";
    for (int k = 0; k < 1200; ++k)
      if (k % 9 != 4)
        m << 55000.5 + k << " " << 1e-5 * k + 2e-3 * std::sin(0.3 * k) + (k > 400 ? 3e-3 : 0.0)
          << "\n";
  }
  make("regress S.mom --model WN+AR1 -q -o r.json --report r.html");
  expect_rendered("r.html", 2);
  make("report r.json -o r2.html");
  EXPECT_EQ(read_all(dir_ / "r.html"), read_all(dir_ / "r2.html"));
}

// The checks can fail: a page that makes a network request (blocked by the CSP) and one whose
// chart cannot be drawn are both caught. (The request is made by a script: an <img> in the markup
// is found by Chromium's preload scanner and blocked before the page script can listen.)
TEST_F(ReportInBrowser, BlockedRequestsAndBrokenChartsAreCaught) {
  fs::create_directory(dir_ / "calib");
  fs::copy_file(fs::path(LATENT_SOURCE_DIR) / "tests/report/data/imu_summary.json",
                dir_ / "calib/summary.json");
  make("report calib -o imu.html");
  std::string html = read_all(dir_ / "imu.html");
  std::string fetching = html;
  // The rejected fetch is left unhandled: the page records it whenever the CSP's violation event
  // arrives, also after the charts are done (it came after them in parallel ctest runs; the page
  // script then publishes the count again), and Chromium logs the refusal itself.
  fetching.insert(fetching.find("<h1>"), "<script>fetch(\"http://example.com/x.json\");</script>");
  std::ofstream(dir_ / "fetching.html", std::ios::binary) << fetching;
  Rendered r = open("fetching.html");
  ASSERT_EQ(r.body.count("data-report-done"), 1u) << "the page script did not finish";
  EXPECT_NE(r.body.at("data-errors"), "0") << r.messages;
  EXPECT_TRUE(r.messages.find("Content-Security-Policy") != std::string::npos ||
              r.browser_log.find("Content Security Policy") != std::string::npos)
      << "page: " << r.messages << "\nbrowser: " << r.browser_log;
  // A spec Vega-Lite cannot compile: the chart is counted as not rendered.
  std::string broken = html;
  const std::string area = "\"type\":\"area\"";
  const std::size_t at = broken.find(area, broken.find("id=\"latent-charts\""));
  ASSERT_NE(at, std::string::npos);
  broken.replace(at, area.size(), "\"type\":\"nosuchmark\"");
  std::ofstream(dir_ / "broken.html", std::ios::binary) << broken;
  r = open("broken.html");
  ASSERT_EQ(r.body.count("data-report-done"), 1u) << "the page script did not finish";
  EXPECT_EQ(r.body.at("data-charts-rendered"), "23");
  EXPECT_NE(r.body.at("data-errors"), "0");
}

}  // namespace
}  // namespace latent::testing
