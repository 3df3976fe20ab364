// libFuzzer target for the `latent kf` model file (YAML): any bytes are parsed, checked and, when
// they pass, built into a discrete model at the file's rate (1 Hz when it has none). Only the
// documented exceptions (IoError for YAML syntax, InvalidArgument for content) may escape; a
// model that builds must have consistent shapes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "kf_model.hpp"
#include "latent/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto file = latent::cli::parse_kf_model_file(text, "fuzz.yaml");
    const auto model = latent::cli::build_kf_model(file, file.rate_hz.value_or(1.0));
    const auto n = model.state_dim();
    if (model.system.Q.rows() != n || model.system.H.cols() != n || model.P0.rows() != n ||
        model.system.R.rows() != model.obs_dim())
      __builtin_trap();
  } catch (const latent::IoError&) {
  } catch (const latent::InvalidArgument&) {
  }
  return 0;
}
