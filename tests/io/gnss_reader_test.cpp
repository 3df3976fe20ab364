// GNSS coordinate series readers (gnss.hpp) on small inline files: each format, detection, the
// steps file, the dates, and every error with what its message must name.
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "latent/core/error.hpp"
#include "latent/io/gnss.hpp"
#include "testing/messages.hpp"

namespace latent::io {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::message_of;

GnssReadOptions with(GnssComponent c) {
  GnssReadOptions o;
  o.component = c;
  return o;
}

constexpr const char* kMom =
    "# sampling period 1.000000\n"
    "# offset 55285.000000\n"
    "# a comment Hector does not know\n"
    "# offset 55100.5\n"
    "# offset 55285.0\n"
    "55000.5 -0.01165\n"
    "55001.5 -0.01102\n"
    "\n"
    "55003.5 0.00250 0.00100\n";  // a third (model) column is ignored

TEST(GnssMom, ReadsValuesOffsetsAndSamplingPeriod) {
  const GnssSeries s = parse_gnss(kMom, "data/dobs.mom", {});
  EXPECT_EQ(s.format, GnssFormat::mom);
  EXPECT_EQ(s.station, "dobs");
  EXPECT_EQ(s.component, "");
  EXPECT_EQ(s.unit, "m");
  EXPECT_THAT(s.mjd, ElementsAre(55000.5, 55001.5, 55003.5));
  EXPECT_THAT(s.value, ElementsAre(-0.01165, -0.01102, 0.00250));
  EXPECT_TRUE(s.sigma.empty());
  EXPECT_THAT(s.offsets_mjd, ElementsAre(55100.5, 55285.0));  // sorted, unique
  EXPECT_EQ(s.sampling_period_days, 1.0);
}

TEST(GnssMom, SamplingPeriodOtherThanOneDay) {
  const GnssSeries s = parse_gnss("# sampling period 0.041667\n55000 1\n55000.041667 2\n", "h.mom");
  EXPECT_EQ(s.sampling_period_days, 0.041667);
  EXPECT_TRUE(s.offsets_mjd.empty());
}

TEST(GnssMom, BadHeaderValuesNameLineAndText) {
  const std::string m1 = message_of<IoError>([] { parse_gnss("# offset abc\n1 2\n", "x.mom"); });
  EXPECT_THAT(m1, HasSubstr("x.mom:1:"));
  EXPECT_THAT(m1, HasSubstr("\"abc\""));
  const std::string m2 =
      message_of<IoError>([] { parse_gnss("55000 1\n# sampling period -1\n", "x.mom"); });
  EXPECT_THAT(m2, HasSubstr("x.mom:2:"));
  EXPECT_THAT(m2, HasSubstr("\"-1\""));
  EXPECT_THAT(m2, HasSubstr("positive"));
}

TEST(GnssMom, ComponentIsRefused) {
  const std::string m =
      message_of<InvalidArgument>([] { parse_gnss(kMom, "d.mom", with(GnssComponent::up)); });
  EXPECT_THAT(m, HasSubstr("component 'up'"));
  EXPECT_THAT(m, HasSubstr("d.mom"));
  EXPECT_THAT(m, HasSubstr("one component"));
  GnssReadOptions o;
  o.value_column = "dE";
  EXPECT_THAT(message_of<InvalidArgument>([&] { parse_gnss(kMom, "d.mom", o); }),
              HasSubstr("CSV files only"));
}

// Two rows of LHAS_NGL_example.tenv3 (the first two of the file), with its header.
constexpr const char* kTenv3 =
    "site YYMMMDD yyyy.yyyy __MJD week d reflon _e0(m) __east(m) ____n0(m) _north(m) u0(m) "
    "____up(m) _ant(m) sig_e(m) sig_n(m) sig_u(m) __corr_en __corr_eu __corr_nu _latitude(deg) "
    "_longitude(deg) __height(m)\n"
    "LHAS 95MAY19 1995.3785 49856  801 5   91.1    385  0.888603   3282129  0.602585  3624  "
    "0.707878  0.0000 0.002231 0.001932 0.008643 -0.009728 -0.044382 -0.198749  29.6573392384 "
    "-268.8960142076  3624.70788\n"
    "LHAS 95MAY20 1995.3812 49857  801 6   91.1    385  0.913134   3282129  0.597342  3624  "
    "0.721752  0.0000 0.002567 0.002110 0.009596 -0.134953 -0.142806 -0.121507  29.6573391912 "
    "-268.8960139543  3624.72175\n";

TEST(GnssTenv3, ComponentIsIntegerPlusFractionalPart) {
  const GnssSeries e = parse_gnss(kTenv3, "LHAS.tenv3", with(GnssComponent::east));
  EXPECT_EQ(e.format, GnssFormat::tenv3);
  EXPECT_EQ(e.station, "LHAS");
  EXPECT_EQ(e.component, "east");
  EXPECT_THAT(e.mjd, ElementsAre(49856.0, 49857.0));
  EXPECT_THAT(e.value, ElementsAre(385.0 + 0.888603, 385.0 + 0.913134));
  EXPECT_THAT(e.sigma, ElementsAre(0.002231, 0.002567));
  const GnssSeries n = parse_gnss(kTenv3, "LHAS.tenv3", with(GnssComponent::north));
  EXPECT_THAT(n.value, ElementsAre(3282129.0 + 0.602585, 3282129.0 + 0.597342));
  EXPECT_THAT(n.sigma, ElementsAre(0.001932, 0.002110));
  const GnssSeries u = parse_gnss(kTenv3, "LHAS.tenv3", with(GnssComponent::up));
  EXPECT_THAT(u.value, ElementsAre(3624.0 + 0.707878, 3624.0 + 0.721752));
  EXPECT_THAT(u.sigma, ElementsAre(0.008643, 0.009596));
  EXPECT_TRUE(u.offsets_mjd.empty());
}

TEST(GnssTenv3, NeedsAComponent) {
  const std::string m = message_of<InvalidArgument>([] { parse_gnss(kTenv3, "L.tenv3", {}); });
  EXPECT_THAT(m, HasSubstr("L.tenv3"));
  EXPECT_THAT(m, HasSubstr("three components; choose north, east or up"));
}

TEST(GnssTenv3, TooFewColumnsNamesLineAndCounts) {
  const std::string text = std::string(kTenv3) + "LHAS 95MAY21 1995.3840 49858 802 0 91.1\n";
  const std::string m =
      message_of<IoError>([&] { parse_gnss(text, "L.tenv3", with(GnssComponent::up)); });
  EXPECT_THAT(m, HasSubstr("L.tenv3:4: 7 fields, expected 23"));
}

TEST(GnssTenv3, NonNumericFieldNamesColumnAndText) {
  std::string text = kTenv3;
  text.replace(text.find("0.913134"), 8, "0.91x134");
  const std::string m =
      message_of<IoError>([&] { parse_gnss(text, "L.tenv3", with(GnssComponent::east)); });
  EXPECT_THAT(m, HasSubstr("L.tenv3:3: column 9 (east): cannot parse \"0.91x134\" as a number"));
  // The same text in a column not read (north) is no error.
  EXPECT_NO_THROW(parse_gnss(text, "L.tenv3", with(GnssComponent::north)));
}

TEST(GnssTenv3, SecondStationIsAnError) {
  std::string text = kTenv3;
  text.replace(text.rfind("LHAS 95MAY20"), 4, "ABCD");
  const std::string m =
      message_of<IoError>([&] { parse_gnss(text, "L.tenv3", with(GnssComponent::up)); });
  EXPECT_THAT(m, HasSubstr("L.tenv3:3: column 1 (site): station \"ABCD\" differs from \"LHAS\""));
}

TEST(GnssTenv3, NegativeSigmaIsAnError) {
  std::string text = kTenv3;
  text.replace(text.find("0.002567"), 8, "-0.00257");
  const std::string m =
      message_of<IoError>([&] { parse_gnss(text, "L.tenv3", with(GnssComponent::east)); });
  EXPECT_THAT(m, HasSubstr("L.tenv3:3: column 15 (sig_e)"));
  EXPECT_THAT(m, HasSubstr("\"-0.00257\" is negative"));
}

// The header and first two rows of P156_PBO_example.pos (shortened field descriptions).
constexpr const char* kPos =
    "PBO Station Position Time Series. Reference Frame : ITRF08\n"
    "Format Version: 1.1.0\n"
    "4-character ID: P156\n"
    "Station name  : GibsonRdg_CN2006\n"
    "Start Field Description\n"
    "dN            Difference in North component from NEU reference position, meters\n"
    "End Field Description\n"
    "*YYYYMMDD HHMMSS JJJJJ.JJJJ         X             Y             Z            Sx        Sy "
    "      Sz     Rxy   Rxz    Ryz            NLat         Elong         Height         dN      "
    "  dE        dU         Sn       Se       Su      Rne    Rnu    Reu  Soln\n"
    " 20060608 120000 53894.5000 -2728552.75872 -4059578.68050  4080378.65052  0.00524  0.00799  "
    "0.00709  0.845 -0.808 -0.830      40.0244418478  236.0938835998  489.00262    -0.12280   "
    "0.06265   0.00276    0.00312  0.00246  0.01122 -0.159 -0.205  0.127 rapid\n"
    " 20060609 120000 53895.5000 -2728552.75864 -4059578.68047  4080378.65349  0.00305  0.00468  "
    "0.00411  0.833 -0.797 -0.841      40.0244418688  236.0938836005  489.00448    -0.12046   "
    "0.06271   0.00462    0.00178  0.00149  0.00654 -0.108 -0.224  0.150 rapid\n";

TEST(GnssPos, ReadsNeuDifferencesAndSigmas) {
  const GnssSeries n = parse_gnss(kPos, "dir/P156.pos", with(GnssComponent::north));
  EXPECT_EQ(n.format, GnssFormat::pos);
  EXPECT_EQ(n.station, "P156");
  EXPECT_EQ(n.component, "north");
  EXPECT_THAT(n.mjd, ElementsAre(53894.5, 53895.5));
  EXPECT_THAT(n.value, ElementsAre(-0.12280, -0.12046));
  EXPECT_THAT(n.sigma, ElementsAre(0.00312, 0.00178));
  const GnssSeries e = parse_gnss(kPos, "P156.pos", with(GnssComponent::east));
  EXPECT_THAT(e.value, ElementsAre(0.06265, 0.06271));
  EXPECT_THAT(e.sigma, ElementsAre(0.00246, 0.00149));
  const GnssSeries u = parse_gnss(kPos, "P156.pos", with(GnssComponent::up));
  EXPECT_THAT(u.value, ElementsAre(0.00276, 0.00462));
  EXPECT_THAT(u.sigma, ElementsAre(0.01122, 0.00654));
}

TEST(GnssPos, NeedsAComponentAndAColumnLine) {
  EXPECT_THAT(message_of<InvalidArgument>([] { parse_gnss(kPos, "P156.pos", {}); }),
              HasSubstr("three components"));
  const std::string m = message_of<IoError>([] {
    parse_gnss("PBO Station Position Time Series\n4-character ID: P156\n", "P.pos",
               with(GnssComponent::up));
  });
  EXPECT_THAT(m, HasSubstr("P.pos"));
  EXPECT_THAT(m, HasSubstr("no column line '*YYYYMMDD"));
}

TEST(GnssPos, HeaderOnlyHasNoDataRows) {
  std::string text = kPos;
  text.resize(text.find(" 20060608"));
  const std::string m =
      message_of<IoError>([&] { parse_gnss(text, "P.pos", with(GnssComponent::up)); });
  EXPECT_THAT(m, HasSubstr("P.pos: no data rows"));
}

TEST(GnssPos, TooFewColumns) {
  const std::string text = std::string(kPos) + " 20060610 120000 53896.5000 1 2 3\n";
  const std::string m =
      message_of<IoError>([&] { parse_gnss(text, "P.pos", with(GnssComponent::up)); });
  EXPECT_THAT(m, HasSubstr("P.pos:11: 6 fields, expected 25"));
}

TEST(GnssCsv, QuotedHeaderAndDetectedColumns) {
  const GnssSeries s =
      parse_gnss("\"mjd\",\"dE_m\"\n51130.5,0.11863\n51179.5,0.10927\n", "cola_dE.csv");
  EXPECT_EQ(s.format, GnssFormat::csv);
  EXPECT_EQ(s.station, "cola_dE");
  EXPECT_EQ(s.component, "dE_m");
  EXPECT_THAT(s.mjd, ElementsAre(51130.5, 51179.5));
  EXPECT_THAT(s.value, ElementsAre(0.11863, 0.10927));
  EXPECT_TRUE(s.sigma.empty());
  EXPECT_EQ(s.sampling_period_days, 1.0);
}

TEST(GnssCsv, TimeColumnNamesAnyCaseAndGivenColumns) {
  const GnssSeries t = parse_gnss("value;T\n1;55000\n2;55001\n", "a.csv");
  EXPECT_THAT(t.mjd, ElementsAre(55000.0, 55001.0));
  EXPECT_THAT(t.value, ElementsAre(1.0, 2.0));
  GnssReadOptions o;
  o.time_column = "epoch";
  o.value_column = "dN[mm]";
  const GnssSeries g = parse_gnss("epoch,dE,dN[mm],site\n55000,1,2,X\n55001,3,4,X\n", "b.csv", o);
  EXPECT_EQ(g.component, "dN");
  EXPECT_EQ(g.unit, "mm");  // the header's unit
  EXPECT_THAT(g.value, ElementsAre(2.0, 4.0));
  o.value_column = "3";  // by index, a text column: the reader says so
  EXPECT_THAT(
      message_of<IoError>([&] { parse_gnss("epoch,dE,dN,site\n55000,1,2,X\n", "b.csv", o); }),
      HasSubstr("b.csv:2: column 'site' (field 4): cannot parse \"X\""));
}

TEST(GnssCsv, ColumnErrors) {
  EXPECT_THAT(message_of<IoError>([] { parse_gnss("day,dE\n1,2\n", "c.csv"); }),
              HasSubstr("c.csv: no time column; expected a column named mjd, time or t"));
  EXPECT_THAT(message_of<InvalidArgument>([] { parse_gnss("mjd,dE,dN\n1,2,3\n", "c.csv"); }),
              HasSubstr("'c.csv' has 2 columns besides the time column 'mjd' (dE, dN)"));
  GnssReadOptions o;
  o.value_column = "dU";
  EXPECT_THAT(message_of<InvalidArgument>([&] { parse_gnss("mjd,dE,dN\n1,2,3\n", "c.csv", o); }),
              HasSubstr("unknown column 'dU'"));
  EXPECT_THAT(message_of<IoError>([] { parse_gnss("55000,1\n55001,2\n", "c.csv"); }),
              HasSubstr("not a header"));
  EXPECT_THAT(message_of<IoError>([] { parse_gnss("mjd\n55000\n", "c.csv"); }),
              HasSubstr("only the time column"));
  EXPECT_THAT(message_of<InvalidArgument>(
                  [] { parse_gnss("mjd,dE\n1,2\n", "c.csv", with(GnssComponent::east)); }),
              HasSubstr("value_column"));
}

TEST(GnssCsv, ErrorsNameLineColumnAndValue) {
  EXPECT_THAT(message_of<IoError>([] { parse_gnss("mjd,dE\n55000,0.1\n55001,abc\n", "c.csv"); }),
              HasSubstr("c.csv:3: column 'dE' (field 2): cannot parse \"abc\""));
  EXPECT_THAT(message_of<IoError>([] { parse_gnss("mjd,dE\n55000,nan\n", "c.csv"); }),
              HasSubstr("c.csv:2: column 'dE' (field 2): value \"nan\" is not finite"));
  EXPECT_THAT(message_of<IoError>([] { parse_gnss("mjd,dE\n", "c.csv"); }),
              HasSubstr("no data rows"));
  // Epoch order, with the physical lines (a comment and a blank line in between).
  EXPECT_THAT(message_of<IoError>([] { parse_gnss("mjd,dE\n55000,1\n# x\n\n55000,2\n", "c.csv"); }),
              HasSubstr("c.csv:5: epoch MJD 55000 repeats line 2"));
  EXPECT_THAT(message_of<IoError>([] { parse_gnss("mjd,dE\n55000,1\n54999.5,2\n", "c.csv"); }),
              HasSubstr("c.csv:3: epoch MJD 54999.5 is before MJD 55000 on line 2"));
}

// Errors common to every format, each through the .mom reader (the shared code) and, where
// the path differs, another.
TEST(GnssErrors, EmptyFile) {
  for (const char* text : {"", "\n  \n", "\xEF\xBB\xBF"}) {
    EXPECT_THAT(message_of<IoError>([&] { parse_gnss(text, "e.mom"); }),
                HasSubstr("e.mom: empty file"));
  }
}

TEST(GnssErrors, NoDataRows) {
  EXPECT_THAT(
      message_of<IoError>([] { parse_gnss("# sampling period 1\n# offset 55000\n", "h.mom"); }),
      HasSubstr("h.mom: no data rows"));
  EXPECT_THAT(message_of<IoError>([] {
                parse_gnss(std::string(kTenv3).substr(0, std::string(kTenv3).find('\n') + 1),
                           "h.tenv3", with(GnssComponent::up));
              }),
              HasSubstr("h.tenv3: no data rows"));
}

TEST(GnssErrors, NonNumericValue) {
  const std::string m =
      message_of<IoError>([] { parse_gnss("55000.5 0.1\n55001.5 0,2\n", "v.mom"); });
  EXPECT_THAT(m, HasSubstr("v.mom:2: column 2 (value): cannot parse \"0,2\" as a number"));
  EXPECT_THAT(message_of<IoError>([] { parse_gnss("55000.5 0.1\nday2 0.2\n", "v.mom"); }),
              HasSubstr("v.mom:2: column 1 (MJD): cannot parse \"day2\""));
}

TEST(GnssErrors, TooFewColumns) {
  EXPECT_THAT(message_of<IoError>([] { parse_gnss("55000.5 0.1\n55001.5\n", "f.mom"); }),
              HasSubstr("f.mom:2: 1 field, expected 2 (MJD value)"));
}

TEST(GnssErrors, NonFiniteValues) {
  for (const char* bad : {"nan", "inf", "-Infinity", "1e999"}) {
    const std::string text = std::string("55000.5 0.1\n55001.5 ") + bad + "\n";
    const std::string m = message_of<IoError>([&] { parse_gnss(text, "n.mom"); });
    EXPECT_THAT(
        m, HasSubstr("n.mom:2: column 2 (value): value \"" + std::string(bad) + "\" is not finite"))
        << bad;
  }
  std::string text = kPos;
  text.replace(text.find("0.00149"), 7, "    nan");
  EXPECT_THAT(message_of<IoError>([&] { parse_gnss(text, "n.pos", with(GnssComponent::east)); }),
              HasSubstr("n.pos:10: column 20 (Se): value \"nan\" is not finite"));
}

TEST(GnssErrors, DuplicatedEpoch) {
  std::string text;
  for (int i = 0; i < 11; ++i) text += std::to_string(54990 + i) + ".5 0.1\n";
  text += "55000.5 0.2\n";  // line 12 repeats line 11
  EXPECT_THAT(message_of<IoError>([&] { parse_gnss(text, "d.mom"); }),
              HasSubstr("d.mom:12: epoch MJD 55000.5 repeats line 11"));
}

TEST(GnssErrors, DecreasingEpoch) {
  EXPECT_THAT(
      message_of<IoError>([] { parse_gnss("55000.5 0.1\n\n55002.5 0.1\n55001.5 0.2\n", "d.mom"); }),
      HasSubstr("d.mom:4: epoch MJD 55001.5 is before MJD 55002.5 on line 3; expected strictly "
                "increasing"));
  std::string text = kPos;
  text.replace(text.rfind("53895.5000"), 10, "53890.5000");
  EXPECT_THAT(message_of<IoError>([&] { parse_gnss(text, "d.pos", with(GnssComponent::up)); }),
              HasSubstr("d.pos:10: epoch MJD 53890.5 is before MJD 53894.5 on line 9"));
}

TEST(GnssDetect, ByExtensionThenContent) {
  // By extension, also under .gz (the reader sees decompressed text).
  EXPECT_EQ(parse_gnss("mjd,x\n1,2\n", "a.CSV.gz").format, GnssFormat::csv);
  EXPECT_EQ(parse_gnss(kMom, "a.mom.gz").format, GnssFormat::mom);
  // By content, for names that say nothing.
  EXPECT_EQ(parse_gnss(kMom, "series.txt").format, GnssFormat::mom);
  EXPECT_EQ(parse_gnss("55000 1\n55001 2\n", "series").format, GnssFormat::mom);
  EXPECT_EQ(parse_gnss(kTenv3, "x.dat", with(GnssComponent::up)).format, GnssFormat::tenv3);
  EXPECT_EQ(parse_gnss(kPos, "x.txt", with(GnssComponent::up)).format, GnssFormat::pos);
  EXPECT_EQ(parse_gnss("\"mjd\",\"dE_m\"\n1,2\n", "x.txt").format, GnssFormat::csv);
  EXPECT_THAT(message_of<IoError>([] { parse_gnss("hello\n", "x.txt"); }),
              HasSubstr("x.txt: cannot tell the GNSS format"));
  // A given format wins over the extension.
  GnssReadOptions o;
  o.format = GnssFormat::mom;
  EXPECT_EQ(parse_gnss("55000 1\n", "x.csv", o).format, GnssFormat::mom);
}

TEST(GnssFiles, ReadsPlainAndGzipFiles) {
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("latent_gnss_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  testing::write_bytes(dir / "dobs.mom", kMom);
  testing::write_gzip(dir / "dobs.mom.gz", kMom);
  testing::write_gzip(dir / "P156.pos.gz", kPos);
  const GnssSeries plain = read_gnss(dir / "dobs.mom");
  const GnssSeries gz = read_gnss(dir / "dobs.mom.gz");
  EXPECT_EQ(gz.station, "dobs");
  EXPECT_EQ(gz.mjd, plain.mjd);
  EXPECT_EQ(gz.value, plain.value);
  EXPECT_EQ(gz.offsets_mjd, plain.offsets_mjd);
  EXPECT_EQ(read_gnss(dir / "P156.pos.gz", with(GnssComponent::up)).value.size(), 2u);
  EXPECT_THAT(message_of<IoError>([&] { read_gnss(dir / "missing.mom"); }),
              HasSubstr("missing.mom"));
  std::filesystem::remove_all(dir);
}

TEST(GnssNames, ComponentsAndFormats) {
  EXPECT_EQ(parse_gnss_component("north"), GnssComponent::north);
  EXPECT_EQ(parse_gnss_component("N"), GnssComponent::north);
  EXPECT_EQ(parse_gnss_component("dE"), GnssComponent::east);
  EXPECT_EQ(parse_gnss_component(" e "), GnssComponent::east);
  EXPECT_EQ(parse_gnss_component("Up"), GnssComponent::up);
  EXPECT_EQ(parse_gnss_component("v"), GnssComponent::up);
  EXPECT_EQ(parse_gnss_component("vertical"), GnssComponent::up);
  EXPECT_EQ(parse_gnss_component("none"), GnssComponent::none);
  const std::string m = message_of<InvalidArgument>([] { parse_gnss_component("west"); });
  EXPECT_THAT(m, HasSubstr("\"west\""));
  EXPECT_THAT(m, HasSubstr("north, east or up"));
  EXPECT_EQ(to_string(GnssComponent::east), "east");
  EXPECT_EQ(to_string(GnssFormat::tenv3), "tenv3");
  EXPECT_EQ(parse_gnss_format("POS"), GnssFormat::pos);
  EXPECT_EQ(parse_gnss_format("auto"), GnssFormat::detect);
  EXPECT_THAT(message_of<InvalidArgument>([] { parse_gnss_format("rinex"); }),
              HasSubstr("\"rinex\""));
}

TEST(GnssDates, CivilToMjd) {
  EXPECT_EQ(civil_to_mjd(1858, 11, 17), 0.0);     // the MJD epoch
  EXPECT_EQ(civil_to_mjd(1995, 5, 19), 49856.0);  // first row of LHAS_NGL_example.tenv3
  EXPECT_EQ(civil_to_mjd(2000, 1, 1), 51544.0);   // J2000.0 is JD 2451545.0 at 12:00
  EXPECT_EQ(civil_to_mjd(2006, 6, 8), 53894.0);   // P156_PBO_example.pos 20060608 120000 = 53894.5
  EXPECT_EQ(civil_to_mjd(1980, 1, 6), 44244.0);   // GPS week 0
  EXPECT_EQ(civil_to_mjd(2000, 3, 1) - civil_to_mjd(2000, 2, 28), 2.0);  // 2000 is a leap year
  EXPECT_EQ(civil_to_mjd(1900, 3, 1) - civil_to_mjd(1900, 2, 28), 1.0);  // 1900 is not
  EXPECT_EQ(civil_to_mjd(2024, 12, 31) - civil_to_mjd(2024, 1, 1), 365.0);
  EXPECT_THAT(message_of<InvalidArgument>([] { civil_to_mjd(2023, 2, 29); }),
              HasSubstr("day 29 of 2023-02: expected 1 to 28"));
  EXPECT_THAT(message_of<InvalidArgument>([] { civil_to_mjd(2023, 13, 1); }),
              HasSubstr("month 13"));
}

TEST(GnssDates, NglDates) {
  EXPECT_EQ(ngl_date_to_mjd("95MAY19"), 49856.0);
  EXPECT_EQ(ngl_date_to_mjd("07jan29"), 54129.0);  // last row of the LHAS example
  EXPECT_EQ(ngl_date_to_mjd("49DEC31"), civil_to_mjd(2049, 12, 31));
  EXPECT_EQ(ngl_date_to_mjd("50JAN01"), civil_to_mjd(1950, 1, 1));
  EXPECT_EQ(ngl_date_to_mjd("00FEB29"), civil_to_mjd(2000, 2, 29));
  for (const char* bad : {"95MAY32", "95XYZ01", "1995MAY19", "95MAY1", "01FEB29"}) {
    EXPECT_THAT(message_of<InvalidArgument>([&] { ngl_date_to_mjd(bad); }),
                HasSubstr(std::string("\"") + bad + "\""));
  }
}

TEST(GnssDates, ParseEpoch) {
  EXPECT_EQ(parse_epoch_mjd("2005-03-13"), civil_to_mjd(2005, 3, 13));
  EXPECT_EQ(parse_epoch_mjd("1995-05-19"), 49856.0);
  EXPECT_EQ(parse_epoch_mjd(" 55000 "), 55000.0);
  EXPECT_EQ(parse_epoch_mjd("55000.5"), 55000.5);
  EXPECT_EQ(parse_epoch_mjd("2006-06-08T12:00"), 53894.5);
  EXPECT_EQ(parse_epoch_mjd("2006-06-08 18:00:00"), 53894.75);
  for (const char* bad : {"", "abc", "2005-02-30", "2005-3-13", "2005-03-13x", "2005-03-13T25:00",
                          "nan", "2005", "2005.5", "-1", "1e6", "2450-03-03", "1858-11-16"}) {
    const std::string m = message_of<InvalidArgument>([&] { parse_epoch_mjd(bad); });
    EXPECT_THAT(m, HasSubstr(std::string("epoch \"") + bad + "\"")) << bad;
    EXPECT_THAT(m, HasSubstr("expected an ISO date YYYY-MM-DD")) << bad;
  }
  EXPECT_THAT(message_of<InvalidArgument>([] { parse_epoch_mjd("2005"); }),
              HasSubstr("looks like a year"));
}

constexpr const char* kSteps =
    "LHAS  96APR01  1  ASH700936A_M    NONE ASH700936A_M    SNOW\n"
    "AB01  02NOV03  2  0.9 187.56 7.9 ak0023dtb5p\n"
    "LHAS  08MAR21  2  0.9 158.74 6.1 us2008pxa8\n"
    "LHAS  95JUN01  3  software change\n"
    "LHAS  08MAR21  1  TRM41249.00     NONE\n";

TEST(GnssSteps, OneStationSortedByDate) {
  const auto steps = parse_ngl_steps(kSteps, "steps.txt", "lhas");
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_EQ(steps[0].mjd, civil_to_mjd(1995, 6, 1));
  EXPECT_EQ(steps[0].code, 3);
  EXPECT_FALSE(steps[0].earthquake);
  EXPECT_EQ(steps[0].description, "software change");
  EXPECT_EQ(steps[1].mjd, civil_to_mjd(1996, 4, 1));
  EXPECT_EQ(steps[1].code, 1);
  EXPECT_EQ(steps[1].description, "ASH700936A_M NONE ASH700936A_M SNOW");
  EXPECT_EQ(steps[2].mjd, civil_to_mjd(2008, 3, 21));  // same date: file order
  EXPECT_EQ(steps[2].code, 2);
  EXPECT_TRUE(steps[2].earthquake);
  EXPECT_EQ(steps[2].description, "0.9 158.74 6.1 us2008pxa8");
  EXPECT_EQ(steps[3].code, 1);
  EXPECT_TRUE(parse_ngl_steps(kSteps, "steps.txt", "ZZZZ").empty());
}

TEST(GnssSteps, Errors) {
  const std::string bad_date = std::string(kSteps) + "LHAS 08FOO21 1 x\n";
  const std::string m = message_of<IoError>([&] { parse_ngl_steps(bad_date, "s.txt", "LHAS"); });
  EXPECT_THAT(m, HasSubstr("s.txt:6: column 2 (YYMMMDD): date \"08FOO21\""));
  // Another station's bad line is not read.
  EXPECT_EQ(parse_ngl_steps(bad_date, "s.txt", "AB01").size(), 1u);
  EXPECT_THAT(message_of<IoError>([] { parse_ngl_steps("LHAS 08MAR21 7 x\n", "s.txt", "LHAS"); }),
              HasSubstr("s.txt:1: column 3 (code): \"7\" is not a step code"));
  EXPECT_THAT(message_of<IoError>([] { parse_ngl_steps("LHAS 08MAR21\n", "s.txt", "LHAS"); }),
              HasSubstr("s.txt:1: 2 fields, expected at least 3"));
  EXPECT_THAT(message_of<IoError>(
                  [] { parse_ngl_steps("LHAS 08MAR21 2 0.9 abc 6.1 id\n", "s.txt", "LHAS"); }),
              HasSubstr("s.txt:1: column 5 (distance): cannot parse \"abc\""));
  EXPECT_THAT(message_of<IoError>([] { parse_ngl_steps("LHAS 08MAR21 2 0.9\n", "s.txt", "LHAS"); }),
              HasSubstr("expected 7 for an earthquake"));
  EXPECT_THAT(message_of<IoError>([] { parse_ngl_steps("\n\n", "s.txt", "LHAS"); }),
              HasSubstr("s.txt: no step lines"));
  EXPECT_THAT(message_of<InvalidArgument>([] { parse_ngl_steps(kSteps, "s.txt", " "); }),
              HasSubstr("station: empty"));
}

}  // namespace
}  // namespace latent::io
