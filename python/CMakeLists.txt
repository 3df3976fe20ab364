# The Python package `latent` (python/latent/*.py, *.pyi) and its compiled part latent._latent
# (python/src/*.cpp, pybind11), assembled in <build>/python/latent so that
#   PYTHONPATH=<build>/python /usr/bin/python3 -c "import latent"
# works right after the build. Debian's interpreter and packages only (pybind11-dev, python3-dev,
# python3-numpy; the tests python3-pytest, python3-pandas): no download.

# Debian's /usr/bin/python3, not the pyenv python3 that may be first on PATH (it has none of
# Debian's python3-* packages). Set Python3_EXECUTABLE to build for another interpreter.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Interpreter the Python package is built for")
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

set(LATENT_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/latent)

file(GLOB binding_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
# NO_EXTRAS: no LTO and no strip; the library it links is built without LTO anyway.
pybind11_add_module(latent_python_ext MODULE NO_EXTRAS ${binding_srcs})
set_target_properties(latent_python_ext PROPERTIES
  OUTPUT_NAME _latent
  LIBRARY_OUTPUT_DIRECTORY ${LATENT_PYTHON_PACKAGE_DIR})
target_link_libraries(latent_python_ext PRIVATE latent::core latent::process latent::variance
  latent::gmwm latent::statespace latent::nav latent::calibrate latent::regression fmt::fmt)
latent_set_warnings(latent_python_ext)

# The pure-Python files next to the extension, copied at build time (an edit needs a build, not a
# new configure).
set(py_files __init__.py __init__.pyi py.typed fleet.py)
set(copied "")
foreach(f IN LISTS py_files)
  add_custom_command(OUTPUT ${LATENT_PYTHON_PACKAGE_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/latent/${f}
            ${LATENT_PYTHON_PACKAGE_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/latent/${f}
    COMMENT "latent (Python): ${f}")
  list(APPEND copied ${LATENT_PYTHON_PACKAGE_DIR}/${f})
endforeach()
add_custom_target(latent_python ALL DEPENDS ${copied})
add_dependencies(latent_python latent_python_ext)

# `cmake --install <build> --component python` puts the package where Debian's interpreter looks
# for locally installed packages: <prefix>/lib/python3.X/dist-packages, i.e. with the default prefix
# /usr/local the /usr/local/lib/python3.11/dist-packages on /usr/bin/python3's sys.path (Debian's
# posix_local scheme; /usr/lib/python3/dist-packages is left to dpkg). Relative, so --prefix works.
set(LATENT_PYTHON_INSTALL_DIR
  "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
  CACHE STRING "Install directory of the Python package, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS latent_python_ext LIBRARY DESTINATION ${LATENT_PYTHON_INSTALL_DIR}/latent
  COMPONENT python)
install(FILES ${copied} DESTINATION ${LATENT_PYTHON_INSTALL_DIR}/latent COMPONENT python)

if(LATENT_BUILD_TESTS)
  # One ctest test per pytest file (label "python"). They run the package from the build tree and
  # compare it with the CLI of the same build (LATENT_CLI). The working directory is the build
  # tree's python/ (python -m puts it first on sys.path): the source python/latent, which has no
  # extension, is never imported by mistake. No cache or bytecode is written into the sources.
  file(GLOB py_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py")
  foreach(t IN LISTS py_tests)
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python_${name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_${name} PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;LATENT_CLI=$<TARGET_FILE:latent_cli>")
  endforeach()
  # The install: into a fresh prefix, then imported from outside the source and build trees with
  # only that prefix on the path (the extension must carry no RPATH into the build tree that it
  # needs, and every file of the package must be installed).
  add_test(NAME python_install
    COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DPYTHON=${Python3_EXECUTABLE}
            -DDIR=${LATENT_PYTHON_INSTALL_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
  set_tests_properties(python_install PROPERTIES LABELS python)
endif()
