#pragma once
// Aligned plain-text tables for the terminal (numbers right-aligned, text left-aligned).
#include <cstdio>
#include <string>
#include <vector>

namespace latent::cli {

class TextTable {
 public:
  explicit TextTable(std::vector<std::string> headers) : headers_(std::move(headers)) {}
  void add_row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  bool empty() const { return rows_.empty(); }
  void print(std::FILE* out = stdout, const std::string& indent = "  ") const;

 private:
  std::vector<std::string> headers_;
  std::vector<std::vector<std::string>> rows_;
};

// Compact number formatting for tables: 6 significant digits.
std::string num(double v, int digits = 6);
// Full round-trip precision (shortest representation), for CSV/JSON/model text.
std::string exact(double v);

}  // namespace latent::cli
