#include "report/json_path.hpp"

#include <cmath>
#include <limits>

#include "latent/core/error.hpp"

namespace latent::report {
namespace {

std::string type_name(const nlohmann::json& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "null";
}

}  // namespace

std::string pointer_token(const std::string& key) {
  std::string t;
  for (char c : key) {
    if (c == '~')
      t += "~0";
    else if (c == '/')
      t += "~1";
    else
      t += c;
  }
  return t;
}

void Node::fail(const std::string& key, const std::string& problem) const {
  const std::string where = key.empty() ? ptr_ : ptr_ + "/" + pointer_token(key);
  throw InvalidArgument("report: " + (where.empty() ? std::string("/") : where) + ": " + problem);
}

bool Node::has(const std::string& key) const {
  return v_->is_object() && v_->contains(key) && !(*v_)[key].is_null();
}

Node Node::at(const std::string& key) const {
  if (!v_->is_object()) fail("", "is " + type_name(*v_) + ", expected an object");
  const auto it = v_->find(key);
  if (it == v_->end() || it->is_null()) fail(key, "missing");
  return Node(*it, ptr_ + "/" + pointer_token(key));
}

Node Node::object(const std::string& key) const {
  Node n = at(key);
  if (!n.value().is_object()) fail(key, "is " + type_name(n.value()) + ", expected an object");
  return n;
}

Node Node::array(const std::string& key) const {
  Node n = at(key);
  if (!n.value().is_array()) fail(key, "is " + type_name(n.value()) + ", expected an array");
  return n;
}

std::vector<Node> Node::items() const {
  if (!v_->is_array()) fail("", "is " + type_name(*v_) + ", expected an array");
  std::vector<Node> out;
  out.reserve(v_->size());
  for (std::size_t i = 0; i < v_->size(); ++i)
    out.emplace_back((*v_)[i], ptr_ + "/" + std::to_string(i));
  return out;
}

std::string Node::text(const std::string& key) const {
  Node n = at(key);
  if (!n.value().is_string()) fail(key, "is " + type_name(n.value()) + ", expected a string");
  return n.value().get<std::string>();
}

std::string Node::text_or(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

double Node::number(const std::string& key) const {
  Node n = at(key);
  if (!n.value().is_number()) fail(key, "is " + type_name(n.value()) + ", expected a number");
  return n.value().get<double>();
}

std::optional<double> Node::number_or_null(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return number(key);
}

bool Node::flag(const std::string& key) const {
  Node n = at(key);
  if (!n.value().is_boolean()) fail(key, "is " + type_name(n.value()) + ", expected a boolean");
  return n.value().get<bool>();
}

bool Node::flag_or(const std::string& key, bool fallback) const {
  return has(key) ? flag(key) : fallback;
}

std::vector<double> Node::numbers(const std::string& key) const {
  Node n = array(key);
  std::vector<double> out;
  out.reserve(n.value().size());
  for (std::size_t i = 0; i < n.value().size(); ++i) {
    const auto& e = n.value()[i];
    if (e.is_null()) {
      out.push_back(std::numeric_limits<double>::quiet_NaN());
    } else if (e.is_number()) {
      out.push_back(e.get<double>());
    } else {
      throw InvalidArgument("report: " + n.pointer() + "/" + std::to_string(i) + ": is " +
                            type_name(e) + ", expected a number");
    }
  }
  return out;
}

std::vector<double> Node::numbers(const std::string& key, std::size_t n) const {
  std::vector<double> out = numbers(key);
  if (out.size() != n)
    fail(key, "has " + std::to_string(out.size()) + " elements, expected " + std::to_string(n));
  return out;
}

}  // namespace latent::report
