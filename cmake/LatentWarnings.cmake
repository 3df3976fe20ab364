function(latent_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12 false positive on std::string concatenation at -O2/-O3 (GCC bug 105329).
    # Also its -Warray-bounds false positives on Eigen fixed-size 1×1 products (GCC bug 106247).
    target_compile_options(${target} PRIVATE -Wno-restrict -Wno-array-bounds)
  endif()
  if(LATENT_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(LATENT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(LATENT_BUILD_FUZZ)
  # Coverage instrumentation for the library code the fuzzers exercise.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
