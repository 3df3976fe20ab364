# Every fuzz/*_fuzz.cpp defines LLVMFuzzerTestOneInput and becomes a libFuzzer binary.
file(GLOB fuzz_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp")
foreach(src IN LISTS fuzz_srcs)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE latent::latent)
endforeach()
