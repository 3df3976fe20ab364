#pragma once
// What `latent imu` prints and writes: the datasheet table, summary.json / summary.csv, the Kalibr
// imu.yaml and the model files, all rendered in memory before the first file is written.
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "gmwm_args.hpp"
#include "latent/calibrate/imu_calibration.hpp"

namespace latent::cli {

struct ImuArgs {
  std::string gyro_columns, accel_columns;
  std::string gyro_unit, accel_unit;
  std::string model = std::string(calibrate::kDefaultImuModel);
  std::string criterion = "wvic";
  GmwmArgs g;
  std::string rostopic = "/imu0";
  bool rostopic_given = false;  // --rostopic on the command line; else a bag's topic replaces it
  std::string out_dir;          // -o DIR
  std::string report;           // --report FILE.html (besides DIR/report.html)
  bool json = false, csv = false, quiet = false;
};

// The files of a run as (flag, path) pairs for the same-file checks: those every run writes, and
// one model file per axis of `axes`.
struct Plan {
  std::vector<std::pair<std::string, std::string>> outputs;
};
Plan output_plan(const ImuArgs& a, const std::vector<calibrate::AxisInput>& axes);

struct ImuResult {
  nlohmann::json summary;                                  // summary.json
  std::string csv;                                         // summary.csv
  std::vector<std::pair<std::string, std::string>> files;  // name in the directory → content
  std::string report_html;                                 // the report page
  std::vector<std::string> notes;                          // printed under the table
};

ImuResult make_result(const ImuArgs& a, const std::string& path,
                      const std::vector<calibrate::AxisInput>& axes,
                      const calibrate::ImuCalibration& cal, double read_s, double estimate_s);
// Creates the directory if needed and writes every file atomically; if one fails, the files this
// run already wrote are removed and the error propagates.
void write_files(const std::string& dir, const ImuResult& r);
// The terminal forms: the tables (default), summary.json (--json) or summary.csv (--csv).
void print_result(const ImuArgs& a, const ImuResult& r);

// "model_gyro_x.txt": a column name made safe for a file name.
std::string model_file_name(const std::string& column);

}  // namespace latent::cli
