#pragma once
// The files the report inlines, built into the library (assets.cpp): the pinned Vega, Vega-Lite
// and vega-embed builds from web/node_modules (web/package-lock.json) and the page's own script
// and style sheet (web/report.js, web/report.css).
#include <string_view>

namespace latent::report::assets {

std::string_view vega_js();
std::string_view vega_lite_js();
std::string_view vega_embed_js();
std::string_view page_js();
std::string_view page_css();

}  // namespace latent::report::assets
