# Precompiled headers, to save CI build time: Eigen, the standard library, GoogleTest, CLI11 and
# nlohmann_json were parsed again by every translation unit (about 2.5 s per library file and 5.5 s
# per test file under the ASan flags).
#
# A PCH is only used with the same -fPIC/-fPIE and the same definitions of the macros it depends on,
# so there are three: one for the module libraries (compiled once, for latent_core, and reused),
# one for latent_cli_lib and one for the test executables (compiled once, for the first of them, and
# reused). None contains a header whose meaning depends on a definition that differs between the
# targets that share it (e.g. fmt and FMT_SHARED, absent from latent_core); the donor's definitions
# are a subset of every user's, as clang requires. GCC warns (-Winvalid-pch, added by CMake) when it
# cannot use one, which -Werror makes a build error; clang refuses with an error.
#
# Off with -DLATENT_PCH=OFF (e.g. to check that every file includes what it uses), and off in the
# release preset: with a PCH, GCC 12 at -O3 no longer silences its -Wstringop-overflow false positive
# inside libstdc++'s char_traits (std::operator+ inlined into src/process/unit_text.hpp), which
# -Werror turns into a build error; without the PCH the same code compiles cleanly.
option(LATENT_PCH "Use precompiled headers" ON)

set(LATENT_PCH_STD_HEADERS
  <algorithm> <array> <chrono> <cmath> <cstddef> <cstdint> <cstdio> <cstdlib> <cstring>
  <filesystem> <fstream> <functional> <limits> <map> <memory> <numbers> <optional> <span>
  <sstream> <string> <string_view> <utility> <vector>)
set(LATENT_PCH_EIGEN_HEADERS <Eigen/Core> <Eigen/Cholesky> <Eigen/Eigenvalues>)

function(latent_pch_enabled out)
  if(LATENT_PCH AND CMAKE_CXX_COMPILER_ID MATCHES "^(GNU|Clang)$")
    set(${out} ON PARENT_SCOPE)
  else()
    set(${out} OFF PARENT_SCOPE)
  endif()
endfunction()

# latent_pch(<target> <group> <headers>...): the first target of a group compiles the PCH, the
# others reuse it.
function(latent_pch target group)
  latent_pch_enabled(pch_on)
  if(NOT pch_on)
    return()
  endif()
  get_property(donor GLOBAL PROPERTY LATENT_PCH_DONOR_${group})
  if(donor)
    target_precompile_headers(${target} REUSE_FROM ${donor})
  else()
    target_precompile_headers(${target} PRIVATE ${ARGN})
    set_property(GLOBAL PROPERTY LATENT_PCH_DONOR_${group} ${target})
  endif()
endfunction()
