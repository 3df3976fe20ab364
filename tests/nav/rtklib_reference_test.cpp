// The RTKLIB readers on the real recordings of ../shared/data/imu/rtklibexplorer (README.md
// there): the counts the README states, the time tags against the solutions, and the IMU log's
// byte offsets against its tag.
//
// Found on these files: the CSV copies have LF line ends, but RTKLIB logged CR LF: each IMU tag's
// last file_pos is the file size plus its line count (54 860 for the drive, 20 456 for the
// walk), while the binary .ubx of the walk matches its tag byte for byte. Only crlf_offset keeps
// the tag's time of each IMU line consistent with the IMU's own tick.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "latent/nav/rtklib.hpp"
#include "testing/shared_data.hpp"

namespace latent::nav {
namespace {

namespace fs = std::filesystem;

fs::path dataset(const fs::path& shared) { return shared / "imu" / "rtklibexplorer" / "data"; }

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Spread (max − min) over the samples of tag time minus IMU tick: the host's arrival-time jitter
// plus the drift between the two clocks, when `offset` is what the tag counted. Lines inside the
// first record's chunk are left out: that chunk is the backlog buffered before logging started,
// all stamped with the first record's time (the walk's first 17 lines, ≈ 100 ms of samples).
template <typename Offsets>
double tag_minus_tick_spread(const RtklibTimeTag& tag, const RtklibImuLog& log,
                             const Offsets& offset) {
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < log.tick_ms.size(); ++i) {
    if (offset[i] < tag.file_pos.front()) continue;
    const double d = rtklib_time_at(tag, offset[i]) - tag.start_gpst_s -
                     static_cast<double>(log.tick_ms[i] - log.tick_ms[0]) * 1e-3;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  return hi - lo;
}

std::size_t count_q1(const std::vector<RtklibSolution>& s) {
  return static_cast<std::size_t>(
      std::count_if(s.begin(), s.end(), [](const RtklibSolution& x) { return x.q == 1; }));
}

TEST(RtklibReference, DriveSolutionsMatchTheReadme) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  const auto pos = read_rtklib_pos(dataset(shared) / "drive_0708" / "gnss_1934_sf.pos");
  // README: 2 197 epochs at 4 Hz, 2 189 fixed; ≈ 40.0966 N, 105.1474 W, ≈ 1601 m (MSL).
  ASSERT_EQ(pos.size(), 2197u);
  EXPECT_EQ(count_q1(pos), 2189u);
  EXPECT_NEAR(pos.front().gpst_s, 1752003258.499, 1e-6);  // 2025/07/08 19:34:18.499 GPST
  EXPECT_NEAR(pos.back().gpst_s, 1752003807.499, 1e-6);   // 2025/07/08 19:43:27.499
  for (std::size_t i = 0; i < pos.size(); ++i) {
    SCOPED_TRACE(i);
    ASSERT_TRUE(pos[i].velocity_neu && pos[i].velocity_sd_neu && pos[i].velocity_sd_cross_ne_eu_un);
    EXPECT_TRUE(pos[i].q == 1 || pos[i].q == 2);
    EXPECT_NEAR(pos[i].lat_deg, 40.0966, 0.01);
    EXPECT_NEAR(pos[i].lon_deg, -105.1474, 0.01);
    EXPECT_NEAR(pos[i].height_m, 1601, 30);
    if (i > 0) {
      EXPECT_NEAR(pos[i].gpst_s - pos[i - 1].gpst_s, 0.25, 1e-6);  // no gap
    }
  }
  const double speed = pos[1000].velocity_neu->head<2>().norm();
  std::printf("drive .pos: %zu epochs, %zu with Q = 1, speed at epoch 1000 %.2f m/s\n", pos.size(),
              count_q1(pos), speed);
}

TEST(RtklibReference, DriveImuLogAndItsTimeTag) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  const fs::path dir = dataset(shared) / "drive_0708";
  const auto log = read_rtklib_imu_csv(dir / "imu_1934.csv");
  const auto tag = read_rtklib_time_tag(dir / "imu_1934.csv.tag");
  const auto gnss_tag = read_rtklib_time_tag(dir / "gnss_1934.ubx.tag");
  const auto pos = read_rtklib_pos(dir / "gnss_1934_sf.pos");

  // README: 54 858 samples over 548.6 s, steps 8–11 ms. The file has 54 860 complete lines (no
  // header, both ends intact): the README's count is two fewer, as if both ends were dropped
  // unconditionally.
  EXPECT_EQ(log.tick_ms.size(), 54860u);
  EXPECT_EQ(log.dropped_first, 0u);
  EXPECT_EQ(log.dropped_last, 0u);
  EXPECT_EQ(log.tick_ms.back() - log.tick_ms.front(), 548590);
  std::int64_t lo = 1 << 30, hi = 0;
  for (std::size_t i = 1; i < log.tick_ms.size(); ++i) {
    lo = std::min(lo, log.tick_ms[i] - log.tick_ms[i - 1]);
    hi = std::max(hi, log.tick_ms[i] - log.tick_ms[i - 1]);
  }
  EXPECT_EQ(lo, 8);
  EXPECT_EQ(hi, 11);
  // At rest on the roof at the start: |f| ≈ 1 g.
  EXPECT_NEAR(log.accel_g.front().norm(), 1.0, 0.05);

  for (const RtklibTimeTag* t : {&tag, &gnss_tag}) {
    EXPECT_EQ(t->header, "TIMETAG RTKLIB demo5");
    // tick_ms counts from the start (the first records come within a few hundred ms), not from
    // tick_f (the host's tick count, here ≈ 13 days of uptime).
    ASSERT_FALSE(t->tick_ms.empty());
    EXPECT_LT(t->tick_ms.front(), 1000u);
    EXPECT_GT(t->tick_f, 1'000'000u);
    // Both streams started within the first seconds of the solutions.
    EXPECT_GT(t->start_gpst_s, pos.front().gpst_s - 5.0);
    EXPECT_LT(t->start_gpst_s, pos.front().gpst_s + 5.0);
  }

  // The tag counted the file with CR LF line ends: its last file_pos is the size of the LF copy
  // plus one byte per line, i.e. the CR LF end offset of the last line.
  const std::string text = file_text(dir / "imu_1934.csv");
  const auto lines = static_cast<std::uint64_t>(std::count(text.begin(), text.end(), '\n'));
  EXPECT_EQ(tag.file_pos.back(), text.size() + lines);
  EXPECT_EQ(log.crlf_offset.back() + (text.size() - log.byte_offset.back()) + 1,
            tag.file_pos.back());
  for (std::size_t i = 0; i < log.tick_ms.size(); ++i) {
    ASSERT_LE(log.crlf_offset[i], tag.file_pos.back()) << i;  // inside the tag: no clamping
    ASSERT_EQ(log.crlf_offset[i], log.byte_offset[i] + i) << i;
  }
  const double t_first = rtklib_time_at(tag, log.crlf_offset.front());
  const double t_last = rtklib_time_at(tag, log.crlf_offset.back());
  EXPECT_GE(t_first, tag.start_gpst_s + tag.tick_ms.front() * 1e-3);
  EXPECT_LE(t_last, tag.start_gpst_s + tag.tick_ms.back() * 1e-3);
  // The samples span the IMU's own 548.59 s within the host's jitter.
  EXPECT_NEAR(t_last - t_first, 548.59, 0.05);

  // The tag's time of each line follows the IMU tick within ≈ 13 ms (host arrival jitter and
  // < 1 ms of clock drift) with the CR LF offsets; the LF offsets drift by 12 s over the run.
  const double spread_crlf = tag_minus_tick_spread(tag, log, log.crlf_offset);
  const double spread_lf = tag_minus_tick_spread(tag, log, log.byte_offset);
  EXPECT_LT(spread_crlf, 0.05);
  EXPECT_GT(spread_lf, 10.0);
  std::printf(
      "drive IMU: %zu samples kept, %zu + %zu dropped; tag %zu records, start %.3f s GPST "
      "(%.3f s after the first solution); tag − tick spread %.4f s (CR LF offsets), %.3f s (LF)\n",
      log.tick_ms.size(), log.dropped_first, log.dropped_last, tag.tick_ms.size(), tag.start_gpst_s,
      tag.start_gpst_s - pos.front().gpst_s, spread_crlf, spread_lf);
}

TEST(RtklibReference, WalkHasTruncatedEndsAndMatchesTheReadme) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  const fs::path dir = dataset(shared) / "walk_0827";
  // README: 20 455 samples over 134.3 s; 536 epochs, 349 fixed.
  const auto log = read_rtklib_imu_csv(dir / "imu_1730.csv");
  EXPECT_EQ(log.tick_ms.size(), 20455u);
  EXPECT_EQ(log.dropped_first, 1u);  // "0.007,1.011,0.038,-0.160,0.160,3326339": 6 fields
  EXPECT_EQ(log.dropped_last, 1u);   // "0.012,-0.042,1.009,0.015,-0.084,": cut, no line end
  EXPECT_NEAR((log.tick_ms.back() - log.tick_ms.front()) * 1e-3, 134.3, 0.1);  // 134.252 s
  const auto pos = read_rtklib_pos(dir / "gnss_1730_sf.pos");
  EXPECT_EQ(pos.size(), 536u);
  EXPECT_EQ(count_q1(pos), 349u);

  const auto tag = read_rtklib_time_tag(dir / "imu_1730.csv.tag");
  EXPECT_EQ(tag.header, "TIMETAG RTKLIB EX");
  const std::string text = file_text(dir / "imu_1730.csv");
  const auto lines = static_cast<std::uint64_t>(std::count(text.begin(), text.end(), '\n'));
  EXPECT_EQ(tag.file_pos.back(), text.size() + lines);  // CR LF here too
  const double spread = tag_minus_tick_spread(tag, log, log.crlf_offset);
  EXPECT_LT(spread, 0.05);
  // The binary stream was not converted: its tag ends at its size.
  const auto ubx_tag = read_rtklib_time_tag(dir / "gnss_1730.ubx.tag");
  EXPECT_EQ(ubx_tag.file_pos.back(), fs::file_size(dir / "gnss_1730.ubx"));
  EXPECT_NEAR(ubx_tag.start_gpst_s, pos.front().gpst_s, 5.0);
  std::printf(
      "walk IMU: %zu samples kept, %zu + %zu dropped, tag − tick spread %.4f s; .pos %zu epochs, "
      "%zu with Q = 1\n",
      log.tick_ms.size(), log.dropped_first, log.dropped_last, spread, pos.size(), count_q1(pos));
}

}  // namespace
}  // namespace latent::nav
