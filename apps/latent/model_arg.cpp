#include "model_arg.hpp"

#include <fstream>

#include "latent/core/error.hpp"
#include "latent/core/message.hpp"

namespace latent::cli {
namespace {
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}
}  // namespace

std::vector<NamedModelText> model_texts(const std::string& arg) {
  if (arg.empty() || arg[0] != '@') return {{"", arg}};
  const std::string path = arg.substr(1);
  std::ifstream f(path);
  if (!f) throw IoError(path + ": cannot open the model file (given as @" + path + ")");
  std::vector<NamedModelText> out;
  std::string line;
  while (std::getline(f, line)) {
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    // Model text never contains ':', so "name: model" is unambiguous.
    const auto colon = line.find(':');
    if (colon == std::string::npos) {
      out.push_back({"", line});
    } else {
      out.push_back({trim(line.substr(0, colon)), trim(line.substr(colon + 1))});
    }
  }
  if (out.empty()) throw IoError(path + ": the model file has no model line");
  return out;
}

process::Model parse_model_text(const std::string& text) {
  try {
    return process::Model::parse(text);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument("model '" + truncate_for_message(text) + "': " + e.what());
  }
}

process::Model parse_model_arg(const std::string& arg, const std::string& column) {
  const auto entries = model_texts(arg);
  if (entries.size() == 1) return parse_model_text(entries[0].text);
  for (const auto& e : entries) {
    if (!column.empty() && e.name == column) return parse_model_text(e.text);
  }
  // A column of one of several recordings ("imu1/gyro_x") takes the model of its column name.
  const auto slash = column.rfind('/');
  if (slash != std::string::npos) {
    for (const auto& e : entries)
      if (e.name == column.substr(slash + 1)) return parse_model_text(e.text);
  }
  std::string names;
  for (const auto& e : entries) names += (names.empty() ? "" : ", ") + e.name;
  throw InvalidArgument(arg + ": " + std::to_string(entries.size()) +
                        " models in the file and none named '" + column + "' (has: " + names + ")");
}

}  // namespace latent::cli
