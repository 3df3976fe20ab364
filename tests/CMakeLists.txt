find_package(GTest REQUIRED)
include(GoogleTest)

# Shared test helpers (tests/testing/).
add_library(latent_testing INTERFACE)
# src/ too: white-box tests of internal headers (src/<module>/*.hpp) include "<module>/x.hpp".
target_include_directories(latent_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(latent_testing INTERFACE
  LATENT_SHARED_DATA_DEFAULT="${PROJECT_SOURCE_DIR}/../shared/data"
  LATENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(latent_testing INTERFACE GTest::gtest GTest::gtest_main)

# One executable per module and kind of test, from the file names:
#   tests/<module>/*_test.cpp            -> test_<module>            (default suite)
#   tests/<module>/*_reference_test.cpp  -> test_<module>_reference  (label "reference": reads ../shared/data)
#   tests/<module>/*_mc_test.cpp         -> test_<module>_mc         (label "slow": Monte Carlo)
function(latent_module_tests module)
  file(GLOB all CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp")
  set(unit "")
  set(ref "")
  set(mc "")
  foreach(f IN LISTS all)
    if(f MATCHES "_reference_test\\.cpp$")
      list(APPEND ref ${f})
    elseif(f MATCHES "_mc_test\\.cpp$")
      list(APPEND mc ${f})
    else()
      list(APPEND unit ${f})
    endif()
  endforeach()
  foreach(kind IN ITEMS unit ref mc)
    if(NOT ${kind})
      continue()
    endif()
    set(exe test_${module})
    # One label per test: gtest_discover_tests does not forward list-valued properties reliably.
    set(labels ${module})
    if(kind STREQUAL "ref")
      set(exe test_${module}_reference)
      set(labels reference)
    elseif(kind STREQUAL "mc")
      set(exe test_${module}_mc)
      set(labels slow)
    endif()
    add_executable(${exe} ${${kind}})
    target_link_libraries(${exe} PRIVATE latent::latent latent_testing)
    latent_set_warnings(${exe})
    latent_pch(${exe} test ${LATENT_PCH_STD_HEADERS} ${LATENT_PCH_EIGEN_HEADERS} <gtest/gtest.h>
      <gmock/gmock.h> <nlohmann/json.hpp>)
    gtest_discover_tests(${exe} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS ${labels}
      DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

foreach(module IN ITEMS core io process variance gmwm statespace nav calibrate regression cli report)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${module})
    latent_module_tests(${module})
  endif()
endforeach()

# The nav tests check the geodesy against GeographicLib (test-only dependency).
if(TARGET test_nav)
  find_library(GEOGRAPHICLIB_LIBRARY GeographicLib REQUIRED)
  find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/NormalGravity.hpp REQUIRED)
  target_link_libraries(test_nav PRIVATE ${GEOGRAPHICLIB_LIBRARY})
  target_include_directories(test_nav SYSTEM PRIVATE ${GEOGRAPHICLIB_INCLUDE_DIR})
endif()

# The CLI tests run the real `latent` binary on real files.
foreach(exe IN ITEMS test_cli test_cli_reference test_report)
  if(TARGET ${exe})
    target_compile_definitions(${exe} PRIVATE LATENT_CLI_PATH="$<TARGET_FILE:latent_cli>")
    add_dependencies(${exe} latent_cli)
  endif()
endforeach()
