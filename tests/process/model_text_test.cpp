// Model text form: parse, print, round trip, bad input (MATHS §1 "Text form").
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/process/model.hpp"
#include "latent/process/registry.hpp"

namespace latent::process {
namespace {

TEST(ModelText, ParsesCodesRepeatsAndValues) {
  const auto m = Model::parse(" wn + 3 * GM +AR1( 0.9 , 1e-3 )+ar1(phi=0.5,SIGMA2=2)\t+RW");
  ASSERT_EQ(m.size(), 7u);
  EXPECT_EQ(m[0].code(), "WN");
  EXPECT_FALSE(m[0].has_values());
  for (int k = 1; k <= 3; ++k) EXPECT_EQ(m[static_cast<std::size_t>(k)].code(), "GM");
  EXPECT_EQ(m[4].code(), "AR1");
  EXPECT_EQ(m[4].values()[0], 0.9);
  EXPECT_EQ(m[4].values()[1], 1e-3);
  EXPECT_EQ(m[5].values()[0], 0.5);
  EXPECT_EQ(m[5].values()[1], 2.0);
  EXPECT_EQ(m[6].code(), "RW");
  EXPECT_FALSE(m.has_values());
  EXPECT_EQ(m.to_string(), "WN+3*GM+AR1(phi=0.9,sigma2=0.001)+AR1(phi=0.5,sigma2=2)+RW");
}

TEST(ModelText, NamedValuesInAnyOrderAndRepeatWithValues) {
  const auto m = Model::parse("GM(sigma2_gm=1e-6, beta=0.01)+2*WN(4)");
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].values()[0], 0.01);
  EXPECT_EQ(m[0].values()[1], 1e-6);
  EXPECT_EQ(m[1].values()[0], 4.0);
  EXPECT_EQ(m[2].values()[0], 4.0);
}

TEST(ModelText, RoundTripIsBitIdentical) {
  // Values that have no short decimal form: to_string must print enough digits.
  auto m = Model::parse("WN+QN+RW+DR+AR1+GM+GM");
  Eigen::VectorXd theta(m.parameter_count());
  theta << 1.0 / 3.0, 2.0 / 7.0, 1e-300, -std::nextafter(2.3, 3.0), 0.1 + 0.2, 5e-324 * 0 + 1e-17,
      std::nextafter(6.9314718, 0.0), 1.0 / 9.0, 0.999999999999, 123456789.123456789;
  m.set_values(theta);
  const auto back = Model::parse(m.to_string());
  ASSERT_EQ(back.parameter_count(), m.parameter_count());
  const Eigen::VectorXd v = back.values();
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    EXPECT_EQ(std::memcmp(&v[i], &theta[i], sizeof(double)), 0) << i << " " << m.to_string();
  }
  EXPECT_EQ(back.to_string(), m.to_string());
}

TEST(ModelText, LongRunsPrintWithinTheRepeatLimit) {
  const auto m = Model::parse("64*GM+64*GM+3*GM");
  ASSERT_EQ(m.size(), 131u);
  EXPECT_EQ(m.to_string(), "64*GM+64*GM+3*GM");
  EXPECT_EQ(Model::parse(m.to_string()).size(), 131u);
  EXPECT_THROW(Model::parse("64*WN+64*WN+64*WN+64*WN+WN"), InvalidArgument);  // > 256
}

TEST(ModelText, ParameterNames) {
  const auto m = Model::parse("WN+GM+AR1+GM");
  const std::vector<std::string> expected = {"WN.sigma2",      "GM[1].beta", "GM[1].sigma2_gm",
                                             "AR1.phi",        "AR1.sigma2", "GM[2].beta",
                                             "GM[2].sigma2_gm"};
  EXPECT_EQ(m.parameter_names(), expected);
}

// Each bad input throws InvalidArgument whose message contains `needle` (the offending token)
// and the 1-based column.
struct Bad {
  const char* text;
  const char* needle;
  const char* column;
};

TEST(ModelText, BadInputNamesColumnAndToken) {
  const Bad cases[] = {
      {"", "empty", "column 1"},
      {"   ", "empty", "column 4"},
      {"WN+XYZ", "'XYZ'", "column 4"},                 // unknown process
      {"WN+AR1(0.5,1", "missing ')'", "column 13"},    // missing )
      {"AR1(0.5)", "1 value", "column 4"},             // wrong number of values
      {"AR1(0.5,1,2)", "3 value", "column 4"},         // wrong number of values
      {"AR1(rho=0.5,sigma2=1)", "'rho'", "column 5"},  // unknown parameter name
      {"AR1(phi=0.5,phi=0.4)", "duplicate", "column 13"},
      {"AR1(phi=0.5)", "missing value for parameter 'sigma2'", "column 4"},
      {"WN(-1e-4)", "'-1e-4'", "column 4"},  // negative variance
      {"AR1(1.5,1)", "'1.5'", "column 5"},   // |φ| ≥ 1
      {"AR1(-1,1)", "'-1'", "column 5"},
      {"RW(abc)", "'abc'", "column 4"},      // non-numeric
      {"RW(1e999)", "'1e999'", "column 4"},  // overflow
      {"RW(nan)", "'nan'", "column 4"},
      {"RW(inf)", "'inf'", "column 4"},
      {"0*GM", "'0'", "column 1"},
      {"65*GM", "'65'", "column 1"},
      {"2.5*GM", "'2.5'", "column 1"},
      {"3 GM", "'GM'", "column 3"},
      {"AR1(0.5,sigma2=1)", "mixed", "column 9"},  // mixed positional/named
      {"WN+", "after '+'", "column 4"},
      {"WN WN", "'WN'", "column 4"},
      {"WN()", "missing value", "column 4"},
      {"WN(1,)", "missing value", "column 6"},
      {"WN(1;2)", "'1;2'", "column 4"},
      {"+WN", "'+'", "column 1"},
      {"GM(0.1,1)x", "'x'", "column 10"},
  };
  for (const auto& c : cases) {
    try {
      (void)Model::parse(c.text);
      ADD_FAILURE() << "no exception for '" << c.text << "'";
    } catch (const InvalidArgument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(c.needle), std::string::npos) << "'" << c.text << "' -> " << msg;
      EXPECT_NE(msg.find(c.column), std::string::npos) << "'" << c.text << "' -> " << msg;
    }
  }
}

TEST(ModelText, UnknownProcessListsKnownCodes) {
  try {
    (void)make_process("FOO");
    FAIL();
  } catch (const InvalidArgument& e) {
    const std::string msg = e.what();
    for (const auto& code : known_process_codes()) EXPECT_NE(msg.find(code), std::string::npos);
    EXPECT_NE(msg.find("FOO"), std::string::npos);
  }
}

TEST(Model, Identifiability) {
  EXPECT_NO_THROW(Model::parse("WN+QN+RW+DR+3*GM+2*AR1").require_identifiable());
  for (const char* code : {"WN", "QN", "RW", "DR"}) {
    const auto m = Model::parse(std::string("GM+") + code + "+" + code);
    try {
      m.require_identifiable();
      ADD_FAILURE() << code;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(code) + " appears 2 times"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(Model, CanonicalOrder) {
  auto m = Model::parse("WN(1)+GM(0.5,1)+AR1(0.2,1)+GM(0.01,1)+AR1(0.9,1)+DR(1)");
  m.set_rate_hz(10.0);
  const auto c = m.canonical_order();
  // Codes sorted; AR1 by φ descending (0.9, 0.2); GM by φ = e^{−β/f} descending (β 0.01, 0.5).
  EXPECT_EQ(c.to_string(),
            "AR1(phi=0.9,sigma2=1)+AR1(phi=0.2,sigma2=1)+DR(omega=1)+GM(beta=0.01,sigma2_gm=1)+"
            "GM(beta=0.5,sigma2_gm=1)+WN(sigma2=1)");
  EXPECT_EQ(c.rate_hz(), 10.0);
  // Order-independence: any permutation of the text gives the same canonical form.
  auto m2 = Model::parse("DR(1)+AR1(0.9,1)+GM(0.01,1)+WN(1)+AR1(0.2,1)+GM(0.5,1)");
  m2.set_rate_hz(10.0);
  EXPECT_EQ(m2.canonical_order().to_string(), c.to_string());
}

TEST(Model, SetValuesIsAllOrNothing) {
  auto m = Model::parse("WN(1)+AR1(0.5,1)");
  Eigen::VectorXd bad(3);
  bad << 2.0, 1.5, 1.0;  // φ = 1.5 invalid
  EXPECT_THROW(m.set_values(bad), InvalidArgument);
  EXPECT_EQ(m.values()[0], 1.0);
  Eigen::VectorXd short_(2);
  EXPECT_THROW(m.set_values(short_), InvalidArgument);
}

TEST(Model, CopyIsDeep) {
  auto m = Model::parse("WN(1)+AR1(0.5,1)");
  Model c = m;
  Eigen::VectorXd v(3);
  v << 2.0, 0.1, 3.0;
  c.set_values(v);
  EXPECT_EQ(m.values()[0], 1.0);
  EXPECT_EQ(c.values()[0], 2.0);
}

}  // namespace
}  // namespace latent::process
