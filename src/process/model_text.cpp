// Parser of the model text form (MATHS §1 "Text form"):
//   model  := term ('+' term)*
//   term   := [count '*'] CODE ['(' values ')']         count: integer 1..64
//   values := value (',' value)*                        all positional or all named
//   value  := number | name '=' number
// Whitespace is allowed between tokens; codes and parameter names are case-insensitive. Values,
// when given, must be complete (one per parameter). Errors name the 1-based column, the token and
// what was expected.
#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

#include "latent/core/error.hpp"
#include "latent/process/model.hpp"
#include "latent/process/registry.hpp"
#include "process/number_text.hpp"

namespace latent::process {
namespace {

constexpr int kMaxRepeat = 64;
constexpr std::size_t kMaxComponents = 256;

bool is_ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }
bool is_ident(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool is_delim(char c) {
  return is_space(c) || c == ',' || c == '(' || c == ')' || c == '=' || c == '*';
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

class Parser {
 public:
  explicit Parser(std::string_view text) : s_(text) {}

  Model parse() {
    Model m;
    skip_ws();
    if (i_ == s_.size()) fail(i_, "empty model text", "a process code such as WN or GM");
    while (true) {
      term(m);
      skip_ws();
      if (i_ == s_.size()) break;
      if (s_[i_] != '+') fail(i_, "unexpected " + quoted(token_at(i_)), "'+' or end of text");
      ++i_;
      skip_ws();
      if (i_ == s_.size()) fail(i_, "nothing after '+'", "a process code");
    }
    return m;
  }

 private:
  std::string_view s_;
  std::size_t i_ = 0;

  void skip_ws() {
    while (i_ < s_.size() && is_space(s_[i_])) ++i_;
  }

  // The token starting at pos, for messages.
  std::string_view token_at(std::size_t pos) const {
    if (pos >= s_.size()) return {};
    std::size_t e = pos;
    if (is_delim(s_[pos]) || s_[pos] == '+') return s_.substr(pos, 1);
    while (e < s_.size() && !is_delim(s_[e]) && s_[e] != '+') ++e;
    return s_.substr(pos, e - pos);
  }
  static std::string quoted(std::string_view t) {
    if (t.empty()) return "end of text";
    std::string out = "'";
    for (char c : t.substr(0, 40)) {
      out += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
    }
    return out + (t.size() > 40 ? "...'" : "'");
  }

  [[noreturn]] void fail(std::size_t pos, const std::string& what,
                         const std::string& expected) const {
    throw InvalidArgument("model text, column " + std::to_string(pos + 1) + ": " + what +
                          "; expected " + expected);
  }

  std::string_view identifier() {
    const std::size_t b = i_;
    if (i_ < s_.size() && is_ident_start(s_[i_])) {
      while (i_ < s_.size() && is_ident(s_[i_])) ++i_;
    }
    return s_.substr(b, i_ - b);
  }

  // Number token: everything up to the next delimiter.
  std::pair<double, std::size_t> number() {
    const std::size_t b = i_;
    while (i_ < s_.size() && !is_delim(s_[i_])) ++i_;
    const auto tok = s_.substr(b, i_ - b);
    if (tok.empty()) fail(b, "missing value before " + quoted(token_at(b)), "a number");
    const auto v = detail::parse_double(tok);
    if (!v) fail(b, "non-numeric value " + quoted(tok), "a finite decimal number");
    return {*v, b};
  }

  int repeat_count() {
    const std::size_t b = i_;
    while (i_ < s_.size() && !is_delim(s_[i_]) && s_[i_] != '+') ++i_;
    const auto tok = s_.substr(b, i_ - b);
    long n = 0;
    bool digits = !tok.empty() && tok.size() <= 3;
    for (char c : tok) {
      if (c < '0' || c > '9') digits = false;
    }
    if (digits) {
      for (char c : tok) n = n * 10 + (c - '0');
    }
    if (!digits || n < 1 || n > kMaxRepeat) {
      fail(b, "repeat count " + quoted(tok),
           "an integer from 1 to " + std::to_string(kMaxRepeat) + " before '*'");
    }
    skip_ws();
    if (i_ >= s_.size() || s_[i_] != '*') {
      fail(i_, "unexpected " + quoted(token_at(i_)), "'*' after the repeat count");
    }
    ++i_;
    skip_ws();
    return static_cast<int>(n);
  }

  void term(Model& m) {
    int count = 1;
    if (std::isdigit(static_cast<unsigned char>(s_[i_]))) count = repeat_count();
    const std::size_t code_pos = i_;
    const auto code = identifier();
    if (code.empty()) fail(code_pos, "unexpected " + quoted(token_at(code_pos)), "a process code");
    std::unique_ptr<Process> proto;
    try {
      proto = make_process(code);
    } catch (const InvalidArgument&) {
      std::string known;
      for (const auto& k : known_process_codes()) known += (known.empty() ? "" : ", ") + k;
      fail(code_pos, "unknown process " + quoted(code), "one of " + known);
    }
    skip_ws();
    if (i_ < s_.size() && s_[i_] == '(') values(*proto);
    if (m.size() + static_cast<std::size_t>(count) > kMaxComponents) {
      // The reason first: the text itself may be very long and is not repeated.
      throw InvalidArgument("model text: too many components (at most " +
                            std::to_string(kMaxComponents) + " components; component " +
                            std::to_string(kMaxComponents + 1) + " would be " + quoted(code) +
                            " at column " + std::to_string(code_pos + 1) + ")");
    }
    for (int k = 0; k < count; ++k) m.add(proto->clone());
  }

  struct Value {
    std::string name;  // lower case; empty if positional
    std::size_t name_pos = 0;
    double v = 0.0;
    std::size_t pos = 0;
    std::string_view token;
  };

  void values(Process& p) {
    const std::size_t open = i_;
    ++i_;  // '('
    std::vector<Value> vals;
    while (true) {
      skip_ws();
      Value val;
      if (i_ < s_.size() && is_ident_start(s_[i_])) {
        const std::size_t save = i_;
        const auto name = identifier();
        skip_ws();
        if (i_ < s_.size() && s_[i_] == '=') {
          val.name = lower(name);
          val.name_pos = save;
          ++i_;
          skip_ws();
        } else {
          i_ = save;  // not a name: let number() report it as non-numeric
        }
      }
      const std::size_t b = i_;
      auto [v, pos] = number();
      val.v = v;
      val.pos = pos;
      val.token = s_.substr(b, i_ - b);
      vals.push_back(std::move(val));
      skip_ws();
      if (i_ >= s_.size())
        fail(i_, "missing ')' for '(' at column " + std::to_string(open + 1), "')'");
      if (s_[i_] == ')') {
        ++i_;
        break;
      }
      if (s_[i_] != ',') fail(i_, "unexpected " + quoted(token_at(i_)), "',' or ')'");
      ++i_;
    }
    assign(p, vals, open);
  }

  void assign(Process& p, const std::vector<Value>& vals, std::size_t open) {
    const auto info = p.parameter_info();
    std::string names;
    for (const auto& pi : info) names += (names.empty() ? "" : ", ") + pi.name;
    const std::size_t n_named = static_cast<std::size_t>(
        std::count_if(vals.begin(), vals.end(), [](const Value& v) { return !v.name.empty(); }));
    if (n_named != 0 && n_named != vals.size()) {
      const auto& first = vals[0].name.empty()
                              ? *std::find_if(vals.begin(), vals.end(),
                                              [](const Value& v) { return !v.name.empty(); })
                              : *std::find_if(vals.begin(), vals.end(),
                                              [](const Value& v) { return v.name.empty(); });
      fail(first.name.empty() ? first.pos : first.name_pos,
           "mixed positional and named values at " +
               quoted(token_at(first.name.empty() ? first.pos : first.name_pos)),
           "all values positional or all named (" + names + ")");
    }
    std::vector<int> slot(vals.size(), -1);
    if (n_named == 0) {
      if (vals.size() != info.size()) {
        fail(open,
             std::string(p.code()) + " given " + std::to_string(vals.size()) + " value(s) at " +
                 quoted(token_at(vals[0].pos)),
             std::to_string(info.size()) + " value(s): " + names);
      }
      for (std::size_t k = 0; k < vals.size(); ++k) slot[k] = static_cast<int>(k);
    } else {
      std::vector<int> seen(info.size(), -1);
      for (std::size_t k = 0; k < vals.size(); ++k) {
        int idx = -1;
        for (std::size_t j = 0; j < info.size(); ++j) {
          if (lower(info[j].name) == vals[k].name) idx = static_cast<int>(j);
        }
        const auto name_tok = token_at(vals[k].name_pos);
        if (idx < 0) {
          fail(vals[k].name_pos,
               "unknown parameter " + quoted(name_tok) + " for " + std::string(p.code()), names);
        }
        if (seen[static_cast<std::size_t>(idx)] >= 0) {
          fail(vals[k].name_pos, "duplicate parameter " + quoted(name_tok),
               "each of " + names + " once");
        }
        seen[static_cast<std::size_t>(idx)] = static_cast<int>(k);
        slot[k] = idx;
      }
      for (std::size_t j = 0; j < info.size(); ++j) {
        if (seen[j] < 0) {
          fail(open,
               "missing value for parameter '" + info[j].name + "' of " + std::string(p.code()),
               "all of " + names);
        }
      }
    }
    Eigen::VectorXd v(static_cast<Eigen::Index>(info.size()));
    for (std::size_t k = 0; k < vals.size(); ++k) {
      const auto j = static_cast<std::size_t>(slot[k]);
      const Domain d = p.domain(j);
      if (!in_domain(vals[k].v, d)) {
        fail(vals[k].pos,
             std::string(p.code()) + " parameter " + info[j].name + " = " + quoted(vals[k].token) +
                 " is outside its domain",
             std::string(domain_text(d)));
      }
      v[static_cast<Eigen::Index>(j)] = vals[k].v;
    }
    try {
      p.set_values(v);
    } catch (const InvalidArgument& e) {
      fail(open, e.what(), "valid values");
    }
  }
};

}  // namespace

Model Model::parse(std::string_view text) { return Parser(text).parse(); }

}  // namespace latent::process
