#pragma once
// Readers of the files an RTKLIB (demo5) logging session leaves behind: binary time tags (*.tag),
// position solutions (*.pos) and the raw IMU CSV logged beside them, as in the rtklibexplorer
// car drive and walk of ../shared/data/imu/rtklibexplorer.
//
// Times are GPST seconds since 1970-01-01 00:00:00 counted like Unix time without leap seconds
// (the GPST calendar: 1980-01-06 00:00:00 GPST = 315 964 800 s).
//
// Errors: IoError when the bytes are malformed (missing or unparsable field, bad date, truncated
// binary record), InvalidArgument when well-formed values are out of range or out of order. Both
// name the file, the line and column (text files) or record and byte offset (time tags), the
// offending text or values, and what was expected.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace latent::nav {

// Days from 1970-01-01 to year/month/day of the proleptic Gregorian calendar (negative before).
// Expects 1 ≤ month ≤ 12 and 1 ≤ day ≤ 31 (not checked against the month's length).
std::int64_t days_from_civil(std::int64_t year, unsigned month, unsigned day);

// ---------------------------------------------------------------------------------------------
// Time tag: RTKLIB writes one record each time it appends a chunk to the logged stream's file.

struct RtklibTimeTag {
  std::string header;         // the 60-byte ASCII header up to its NUL padding, blanks trimmed
  std::uint32_t tick_f = 0;   // host tick [ms] when logging started (informative only)
  double start_gpst_s = 0.0;  // time + sec of the tag header: GPST when logging started
  std::vector<std::uint32_t> tick_ms;   // per record: host ms since start_gpst_s (non-decreasing)
  std::vector<std::uint32_t> file_pos;  // per record: bytes of the logged file written by then
};

// Reads a little-endian tag: 60-byte header starting "TIMETAG", uint32 tick_f, uint32 time,
// float64 sec, then 8-byte records uint32 tick_ms, uint32 file_pos. A tag without records is
// accepted (rtklib_time_at then throws). Throws IoError: shorter than 76 bytes, header not
// "TIMETAG…", trailing partial record (its byte offset named); InvalidArgument: non-finite sec,
// tick_ms or file_pos decreasing (record index and both values named).
RtklibTimeTag read_rtklib_time_tag(const std::filesystem::path& path);

// GPST at which the logged file's size reached `byte_offset` bytes, i.e. by which every byte
// before that offset had been written: tick_ms interpolated linearly over file_pos between the
// bracketing records (the first record whose file_pos ≥ byte_offset and the one before it), plus
// start_gpst_s. Before the first record's file_pos: the first record's time. Past the last
// record's file_pos: CLAMPED to the last record's time (those bytes were never logged under this
// tag; compare with tag.file_pos.back() to detect it). Non-decreasing in byte_offset. Throws
// InvalidArgument when the tag has no records.
double rtklib_time_at(const RtklibTimeTag& tag, std::uint64_t byte_offset);

// ---------------------------------------------------------------------------------------------
// Position solution (*.pos), latitude/longitude/height output in degrees with GPST time stamps.

struct RtklibSolution {
  double gpst_s = 0.0;  // from "YYYY/MM/DD HH:MM:SS.sss" (GPST)
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double height_m = 0.0;  // as in the file (above mean sea level in the rtklibexplorer data)
  int q = 0;              // 1 fix, 2 float, 3 SBAS, 4 DGPS, 5 single, 6 PPP
  int ns = 0;             // satellites used
  Eigen::Vector3d sd_neu = Eigen::Vector3d::Zero();  // 1σ north, east, up [m]
  // sdne, sdeu, sdun: RTKLIB's signed square roots sign(c)·√|c| of the covariances [m].
  Eigen::Vector3d sd_cross_ne_eu_un = Eigen::Vector3d::Zero();
  double age_s = 0.0;                              // age of the differential corrections
  double ratio = 0.0;                              // ambiguity ratio test value
  std::optional<Eigen::Vector3d> velocity_neu;     // vn, ve, vu [m/s] (up, not down)
  std::optional<Eigen::Vector3d> velocity_sd_neu;  // sdvn, sdve, sdvu [m/s]
  // sdvne, sdveu, sdvun (signed square roots) when the line has all 24 fields.
  std::optional<Eigen::Vector3d> velocity_sd_cross_ne_eu_un;
};

// Reads the data lines "date time lat lon height Q ns sdn sde sdu sdne sdeu sdun age ratio
// [vn ve vu sdvn sdve sdvu [sdvne sdveu sdvun]]" separated by blanks: 15 fields without velocity,
// 21 to 24 with it; any other count is an error. '%' lines are comments; the column header
// ("%  GPST  latitude(deg) …") is checked: another time system (UTC, JST) or position format
// (ECEF, ENU, d'm's") is rejected. Q and ns may be written as reals ("1.0000000") but must be
// whole. Throws IoError (bad date/time, non-numeric or non-finite field, wrong field count, no
// data line) or InvalidArgument (latitude outside [−90, 90], longitude outside [−180, 180], Q not
// in 1..6, ns not in 0..255, negative σ, time not strictly increasing).
std::vector<RtklibSolution> read_rtklib_pos(const std::filesystem::path& path);

// ---------------------------------------------------------------------------------------------
// Raw IMU CSV logged by RTKLIB's stream server beside the GNSS stream.

struct RtklibImuLog {
  std::vector<Eigen::Vector3d> accel_g;     // acc_x, acc_y, acc_z [g], IMU axes, not converted
  std::vector<Eigen::Vector3d> gyro_deg_s;  // gyro_x, gyro_y, gyro_z [deg/s]
  std::vector<std::int64_t> tick_ms;        // IMU ms since power-up, strictly increasing
  // Offset of the start of each kept line in the file as read (after gzip decompression).
  std::vector<std::uint64_t> byte_offset;
  // The same offset had every line ended in CR LF, as RTKLIB on Windows logged it: byte_offset
  // plus one per earlier line ended by a bare LF. The rtklibexplorer copies were converted to LF
  // (each tag's last file_pos = file size + line count), so it is this offset that the tag knows;
  // byte_offset would place the drive's last samples 12 s early.
  std::vector<std::uint64_t> crlf_offset;
  std::size_t dropped_first = 0;  // 1 if the first data line was truncated and dropped
  std::size_t dropped_last = 0;   // 1 if the last data line was truncated and dropped
};

// Reads lines of 7 comma-separated numbers acc_x, acc_y, acc_z, gyro_x, gyro_y, gyro_z, tick
// (blanks around fields allowed; tick a non-negative integer), after an optional header naming
// exactly those columns. Blank lines are skipped; CR LF line ends accepted. The first and the
// last data line may be truncated (logging started or stopped mid-line): such a line with fewer
// than 7 fields or an unparsable or non-finite number is dropped and counted, as is a last line
// without line end whose tick does not increase (a cut tick). A truncation inside the first
// field that leaves 7 parsable numbers (e.g. "-0.119" cut to "0.119") cannot be seen here.
// Throws IoError (the same faults on any other line, more than 7 fields, a header with other
// names, no sample left) or InvalidArgument (tick not strictly increasing: line, both values).
RtklibImuLog read_rtklib_imu_csv(const std::filesystem::path& path);

}  // namespace latent::nav
