// latent info FILE: columns, length, sampling rate (given or inferred), units, basic statistics.
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/core.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "latent/core/summary.hpp"
#include "text_table.hpp"

namespace latent::cli {
namespace {

// Mean and SD without overflow (issue 9: ±1e308 printed nan): latent::summary_statistics.
using ColumnStats = SummaryStatistics;
ColumnStats stats(const std::vector<double>& x) { return summary_statistics(x); }

nlohmann::json topics_json(const std::vector<io::BagTopic>& topics) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& t : topics)
    a.push_back({{"name", t.name}, {"type", t.type}, {"messages", t.count}});
  return a;
}

void print_topics(const std::vector<io::BagTopic>& topics) {
  TextTable t({"topic", "type", "messages"});
  for (const auto& x : topics) t.add_row({x.name, x.type, std::to_string(x.count)});
  t.print();
}

// "1700000000.000000123" from integer ns: the absolute start stamp, exact.
std::string stamp_text(std::int64_t ns) {
  const bool neg = ns < 0;
  const std::uint64_t a = neg ? 0 - static_cast<std::uint64_t>(ns) : static_cast<std::uint64_t>(ns);
  return fmt::format("{}{}.{:09d}", neg ? "-" : "", a / 1000000000u, a % 1000000000u);
}

// A bag without --topic whose sensor_msgs/Imu topic is not unique: the topic list is the summary.
bool list_only(const InputArgs& in, const OutputArgs& out) {
  if (!in.topic.empty() || in.format != "auto" || io::detect_bag(in.path) == io::BagKind::none)
    return false;
  require_input_file(in.path, "input");
  const auto topics = io::list_bag_topics(in.path);
  std::size_t imu = 0;
  for (const auto& t : topics) imu += io::bag_message_type(t.type) == io::BagMessageType::imu;
  if (imu == 1) return false;
  nlohmann::json j;
  j["file"] = in.path;
  j["topics"] = topics_json(topics);
  auto csv = [&] {
    std::string s = "topic,type,messages\n";
    for (const auto& t : topics) s += fmt::format("{},{},{}\n", t.name, t.type, t.count);
    return s;
  };
  auto table = [&] {
    fmt::print("{}: bag with {} topic(s), {}; give --topic NAME to read one\n", in.path,
               topics.size(),
               imu == 0 ? "no sensor_msgs/Imu topic" : "several sensor_msgs/Imu topics");
    print_topics(topics);
  };
  emit(out, j, csv, table);
  return true;
}

void run(InputArgs in, const OutputArgs& out) {
  if (!begin_run(out, {}, {in.path})) return;
  if (list_only(in, out)) return;
  const bool is_bag = in.format == "auto" && io::detect_bag(in.path) != io::BagKind::none;
  const bool rate_known = in.rate_hz > 0 || !in.time_column.empty() || is_bag;
  if (!rate_known) in.rate_hz = 1.0;  // placeholder: reported as unknown
  const bool from_time = !in.time_column.empty() || is_bag;
  const io::SeriesFile f = load_input(in, /*require_finite=*/false);
  const double rate = f.series.empty() ? 0.0 : f.series[0].rate_hz;
  // From a time column the duration counts the missing samples of real gaps back in.
  const double duration =
      !rate_known || !(rate > 0)
          ? 0.0
          : (f.rate ? static_cast<double>(f.rows + f.rate->missing_samples) / rate
                    : static_cast<double>(f.rows) / rate);

  nlohmann::json j;
  j["file"] = in.path;
  j["rows"] = f.rows;
  j["rate_hz"] = rate_known ? nlohmann::json(rate) : nlohmann::json(nullptr);
  j["rate_source"] = is_bag && in.rate_hz > 0 ? "given"
                     : from_time              ? (is_bag ? "stamps" : "time column")
                     : rate_known             ? "given"
                                              : "unknown";
  if (f.bag) {
    const auto& b = *f.bag;
    j["bag"] = {{"topic", b.topic},
                {"type", b.type},
                {"messages", f.rows},
                {"stamps", b.stamp_source},
                {"start_stamp_ns", b.start_stamp_ns},
                {"start_stamp_s", stamp_text(b.start_stamp_ns)},
                {"topics", topics_json(b.topics)}};
  }
  j["duration_s"] = rate_known ? nlohmann::json(duration) : nlohmann::json(nullptr);
  if (f.rate) {
    const auto& r = *f.rate;
    j["time"] = {{"median_dt_s", r.median_dt_s},
                 {"span_s", r.span_s},
                 {"rate_from_median_dt_hz", r.median_rate_hz},
                 {"jitter", {{"rms_s", r.jitter_rms_s}, {"max_relative", r.max_rel_jitter}}},
                 {"gaps",
                  {{"count", r.gap_count},
                   {"missing_samples", r.missing_samples},
                   {"largest_s", r.largest_gap_s},
                   {"threshold_s", r.gap_threshold_s}}}};
  }
  j["warnings"] = f.warnings;
  std::vector<ColumnStats> st;
  for (const auto& s : f.series) {
    st.push_back(stats(s.samples));
    const auto& c = st.back();
    j["columns"].push_back({{"name", s.name},
                            {"unit", s.unit},
                            {"mean", c.mean},
                            {"sd", c.sd},
                            {"min", c.min},
                            {"max", c.max},
                            {"non_finite", c.non_finite}});
  }
  auto csv = [&] {
    std::string s = "name,unit,rows,rate_hz,mean,sd,min,max,non_finite\n";
    for (std::size_t i = 0; i < f.series.size(); ++i) {
      s += fmt::format("{},{},{},{},{},{},{},{},{}\n", f.series[i].name, f.series[i].unit, f.rows,
                       rate_known ? exact(rate) : "", exact(st[i].mean), exact(st[i].sd),
                       exact(st[i].min), exact(st[i].max), st[i].non_finite);
    }
    return s;
  };
  auto table = [&] {
    fmt::print("{}: {} rows, {} data column(s)\n", in.path, f.rows, f.series.size());
    if (f.bag) {
      const auto& b = *f.bag;
      fmt::print("topic {} ({}): {} messages, {} stamps, first stamp {} s\n", b.topic, b.type,
                 f.rows, b.stamp_source, stamp_text(b.start_stamp_ns));
    }
    if (rate_known) {
      fmt::print("sampling rate: {} Hz ({}), duration {} s ({} h)\n", num(rate, 8),
                 !from_time || (f.bag && in.rate_hz > 0) ? "given"
                 : f.bag ? "from the " + f.bag->stamp_source + " stamps"
                         : "from time column '" + in.time_column + "'",
                 num(duration), num(duration / 3600.0, 4));
    } else {
      fmt::print("sampling rate: unknown (give --rate HZ or --time-column NAME)\n");
    }
    if (f.rate) {
      const auto& r = *f.rate;
      fmt::print("time steps: median {} s ({} Hz), span {} s\n", num(r.median_dt_s),
                 num(r.median_rate_hz, 8), num(r.span_s));
      fmt::print("jitter: RMS {} s, max {} % of the median step\n", num(r.jitter_rms_s),
                 num(100.0 * r.max_rel_jitter, 3));
      fmt::print("gaps: {} (dt > {} s), {} missing sample(s){}\n", r.gap_count,
                 num(r.gap_threshold_s), r.missing_samples,
                 r.gap_count ? ", largest " + num(r.largest_gap_s) + " s" : "");
    }
    TextTable t({"column", "unit", "mean", "sd", "min", "max", "non-finite"});
    for (std::size_t i = 0; i < f.series.size(); ++i) {
      t.add_row({f.series[i].name, unit_or(f.series[i].unit, "-"), num(st[i].mean), num(st[i].sd),
                 num(st[i].min), num(st[i].max), std::to_string(st[i].non_finite)});
    }
    t.print();
    if (f.bag && f.bag->topics.size() > 1) {
      fmt::print("topics in the bag:\n");
      print_topics(f.bag->topics);
    }
  };
  emit(out, j, csv, table);
}

}  // namespace
}  // namespace latent::cli

void register_info_command(CLI::App& app) {
  using namespace latent::cli;
  auto* cmd = app.add_subcommand("info", "Columns, length, sampling rate, units and statistics");
  auto in = std::make_shared<InputArgs>();
  auto out = std::make_shared<OutputArgs>();
  add_input_args(*cmd, *in);
  add_output_args(*cmd, *out, "the summary");
  cmd->callback([in, out] { run(*in, *out); });
}
