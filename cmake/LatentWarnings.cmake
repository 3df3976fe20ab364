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
  # Eigen switches to its own over-allocating aligned_malloc/free when __SANITIZE_ADDRESS__ is set,
  # but the Ceres library we link (Debian's, built without ASan) carries the plain malloc/free
  # copies of those inline functions. The linker keeps one copy of each, so a block could be
  # allocated by one scheme and freed by the other (heap-buffer-overflow in handmade_aligned_free).
  # glibc and ASan both return 16-byte aligned blocks on x86-64, which is all Eigen needs here, so
  # make every translation unit agree with the prebuilt library.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

if(LATENT_BUILD_FUZZ)
  # Coverage instrumentation for the library code the fuzzers exercise. The same objects serve the
  # test suite's sanitizer run (scripts/test.sh): fuzzer-no-link only adds coverage callbacks, which
  # the ASan runtime provides outside libFuzzer. A UBSan report aborts, in the fuzzers and the tests.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)  # same reason as above
endif()
