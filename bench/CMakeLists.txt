find_package(benchmark REQUIRED)
# Every bench/*_benchmark.cpp is one Google Benchmark program.
file(GLOB bench_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp")
foreach(src IN LISTS bench_srcs)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE latent::latent benchmark::benchmark fmt::fmt)
endforeach()
# regression_benchmark reads ../shared/data/gnss (LATENT_SHARED_DATA overrides it; skipped if absent).
target_compile_definitions(regression_benchmark PRIVATE
  LATENT_SHARED_DATA_DEFAULT="${PROJECT_SOURCE_DIR}/../shared/data")
