# Tests of the oscillation fitter (core/fit).
gyrod_add_gtest(core_fit_test
  SOURCES fit_config_test.cpp start_values_test.cpp batch_fit_test.cpp incremental_fitter_test.cpp
          fit_checks_test.cpp readings_fit_test.cpp
  LIBS gyrod_core)

# The SciPy reference (scripts/validate-fit-scipy.py): this helper writes simulated series
# and the C++ fits; the script fits the same objective with scipy.optimize.least_squares.
add_executable(fit_scipy_export fit_scipy_export.cpp)
gyrod_target_defaults(fit_scipy_export)
target_link_libraries(fit_scipy_export PRIVATE gyrod_core nlohmann_json::nlohmann_json)

# An interpreter with NumPy and SciPy: the one CMake found, else Debian's own (a pyenv or
# venv python3 first in PATH often lacks python3-scipy).
set(GYROD_SCIPY_PYTHON "")
foreach(candidate ${Python3_EXECUTABLE} /usr/bin/python3)
  execute_process(COMMAND ${candidate} -c "import numpy, scipy.optimize"
                  RESULT_VARIABLE scipy_missing OUTPUT_QUIET ERROR_QUIET)
  if(scipy_missing EQUAL 0)
    set(GYROD_SCIPY_PYTHON ${candidate})
    break()
  endif()
endforeach()
if(NOT GYROD_SCIPY_PYTHON)
  message(WARNING "gyrod: no python3 with NumPy and SciPy; core_fit.scipy_reference will skip "
                  "(install python3-scipy: scripts/install-deps)")
  set(GYROD_SCIPY_PYTHON ${Python3_EXECUTABLE})
endif()
add_test(NAME core_fit.scipy_reference
  COMMAND ${GYROD_SCIPY_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/validate-fit-scipy.py
          --helper $<TARGET_FILE:fit_scipy_export>)
# The helper's code is the library the unit tests run under the sanitizers; the Python
# side would only be slowed down there.
set_tests_properties(core_fit.scipy_reference PROPERTIES LABELS "core_fit_test;scipy;no_sanitizer" SKIP_RETURN_CODE 77)
