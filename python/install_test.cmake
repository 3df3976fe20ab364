# ctest python_install: `cmake --install BUILD --component python --prefix <tmp>`, then
# `PYTHON -c "import latent ..."` from <tmp> with PYTHONPATH=<tmp>/DIR only: the installed package
# imports, is the installed copy, and computes.
set(prefix "${BUILD}/python_install_test")
file(REMOVE_RECURSE "${prefix}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD}" --component python --prefix "${prefix}"
  RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install --component python failed (${rc})")
endif()
set(code "import latent, latent.fleet, os, sys
assert os.path.realpath(latent.__file__).startswith(os.path.realpath(sys.argv[1])), latent.__file__
x = latent.simulate('WN(sigma2=1)', n=4096, rate=1.0, seed=1)
f = latent.fit(x, 'WN', 1.0)
assert abs(f.params[0]['value'] - 1) < 0.1, f.params
print('installed latent imports and fits from', os.path.dirname(latent.__file__))")
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=PYTHONPATH PYTHONPATH=${prefix}/${DIR}
  PYTHONDONTWRITEBYTECODE=1 ${PYTHON} -c "${code}" "${prefix}/${DIR}"
  WORKING_DIRECTORY "${prefix}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(REMOVE_RECURSE "${prefix}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed package does not import or run:\n${out}${err}")
endif()
message(STATUS "${out}")
