#pragma once
// Reading a result's JSON with the JSON pointer of every value at hand, so that a value of the
// wrong shape is an InvalidArgument naming where it is and what was expected.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace latent::report {

class Node {
 public:
  Node(const nlohmann::json& value, std::string pointer) : v_(&value), ptr_(std::move(pointer)) {}
  const nlohmann::json& value() const { return *v_; }
  const std::string& pointer() const { return ptr_; }  // "" for the root, "/columns/0/wv"

  bool has(const std::string& key) const;          // an object with a non-null `key`
  Node at(const std::string& key) const;           // required member (any type but null)
  Node object(const std::string& key) const;       // required object member
  Node array(const std::string& key) const;        // required array member
  std::vector<Node> items() const;                 // the elements (this must be an array)
  std::string text(const std::string& key) const;  // required string
  std::string text_or(const std::string& key, const std::string& fallback) const;
  double number(const std::string& key) const;                         // required number (not null)
  std::optional<double> number_or_null(const std::string& key) const;  // number, null or absent
  bool flag(const std::string& key) const;                             // required boolean
  bool flag_or(const std::string& key, bool fallback) const;
  // A required array of numbers; null elements (non-finite values) become NaN.
  std::vector<double> numbers(const std::string& key) const;
  // An array of numbers of the same length as `n` (the pointer is named when it is not).
  std::vector<double> numbers(const std::string& key, std::size_t n) const;

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;

 private:
  const nlohmann::json* v_;
  std::string ptr_;
};

// "~" and "/" escaped as a JSON pointer reference token (RFC 6901).
std::string pointer_token(const std::string& key);

}  // namespace latent::report
