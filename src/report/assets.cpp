// The report's JavaScript and CSS, embedded by the assembler's .incbin: the bytes of each file
// become a read-only array of the object file at build time (no generated source, no code run by
// the build). The paths come from CMake (LATENT_REPORT_*_FILE), which fails at configure time
// when `npm ci --prefix web` has not been run.
#include "report/assets.hpp"

#define LATENT_INCBIN(name, file)                                                             \
  asm(".pushsection .rodata\n"                                                                \
      ".balign 16\n"                                                                          \
      ".global latent_report_" #name                                                          \
      "_begin\n"                                                                              \
      ".hidden latent_report_" #name                                                          \
      "_begin\n"                                                                              \
      "latent_report_" #name                                                                  \
      "_begin:\n"                                                                             \
      ".incbin \"" file                                                                       \
      "\"\n"                                                                                  \
      ".global latent_report_" #name                                                          \
      "_end\n"                                                                                \
      ".hidden latent_report_" #name                                                          \
      "_end\n"                                                                                \
      "latent_report_" #name                                                                  \
      "_end:\n"                                                                               \
      ".byte 0\n"                                                                             \
      ".popsection\n");                                                                       \
  extern "C" __attribute__((visibility("hidden"))) const char latent_report_##name##_begin[]; \
  extern "C" __attribute__((visibility("hidden"))) const char latent_report_##name##_end[]

LATENT_INCBIN(vega, LATENT_REPORT_VEGA_FILE);
LATENT_INCBIN(vega_lite, LATENT_REPORT_VEGA_LITE_FILE);
LATENT_INCBIN(vega_embed, LATENT_REPORT_VEGA_EMBED_FILE);
LATENT_INCBIN(page_js, LATENT_REPORT_PAGE_JS_FILE);
LATENT_INCBIN(page_css, LATENT_REPORT_PAGE_CSS_FILE);

namespace latent::report::assets {
namespace {
std::string_view between(const char* begin, const char* end) {
  return {begin, static_cast<std::size_t>(end - begin)};
}
}  // namespace

std::string_view vega_js() { return between(latent_report_vega_begin, latent_report_vega_end); }
std::string_view vega_lite_js() {
  return between(latent_report_vega_lite_begin, latent_report_vega_lite_end);
}
std::string_view vega_embed_js() {
  return between(latent_report_vega_embed_begin, latent_report_vega_embed_end);
}
std::string_view page_js() {
  return between(latent_report_page_js_begin, latent_report_page_js_end);
}
std::string_view page_css() {
  return between(latent_report_page_css_begin, latent_report_page_css_end);
}

}  // namespace latent::report::assets
