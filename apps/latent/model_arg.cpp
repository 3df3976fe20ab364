#include "model_arg.hpp"

#include <fstream>
#include <sstream>

#include "latent/core/error.hpp"

namespace latent::cli {

std::string model_text(const std::string& arg) {
  if (arg.empty() || arg[0] != '@') return arg;
  const std::string path = arg.substr(1);
  std::ifstream f(path);
  if (!f) throw IoError(path + ": cannot open the model file (given as --model @" + path + ")");
  std::string text, line;
  while (std::getline(f, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto b = line.find_first_not_of(" \t");
    if (b == std::string::npos || line[b] == '#') continue;
    text += line.substr(b);
  }
  if (text.empty()) throw IoError(path + ": the model file has no model text");
  return text;
}

process::Model parse_model_arg(const std::string& arg) {
  const std::string text = model_text(arg);
  try {
    return process::Model::parse(text);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument("--model '" + text + "': " + e.what());
  }
}

}  // namespace latent::cli
