#pragma once
// A model given on the command line: text, or @FILE as written by `latent fit --model-out`.
// A model file holds one model per non-comment line, either bare ("WN(...)+RW(...)") or named
// ("gyro_x: WN(...)+RW(...)"); '#' starts a comment line.
#include <string>
#include <vector>

#include "latent/process/model.hpp"

namespace latent::cli {

struct NamedModelText {
  std::string name;  // empty for a bare line
  std::string text;
};

// The entries of `arg`: the argument itself (one unnamed entry), or the lines of FILE for "@FILE".
std::vector<NamedModelText> model_texts(const std::string& arg);
// Parses text; InvalidArgument messages name the text.
process::Model parse_model_text(const std::string& text);
// Exactly one model: the argument, or the single entry of @FILE, or (when the file has several)
// the entry named `column`. Throws InvalidArgument otherwise.
process::Model parse_model_arg(const std::string& arg, const std::string& column = "");

}  // namespace latent::cli
