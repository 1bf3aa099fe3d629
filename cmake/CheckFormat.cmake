# cmake -DCLANG_FORMAT=... -DSOURCE_DIR=... -P CheckFormat.cmake
# Fails if any C++ file of the project differs from .clang-format's style.
file(GLOB_RECURSE files
  ${SOURCE_DIR}/core/*.[ch]pp ${SOURCE_DIR}/codec/*.[ch]pp ${SOURCE_DIR}/sim/*.[ch]pp ${SOURCE_DIR}/capture/*.[ch]pp
  ${SOURCE_DIR}/config/*.[ch]pp ${SOURCE_DIR}/daemon/*.[ch]pp ${SOURCE_DIR}/tools/*.[ch]pp
  ${SOURCE_DIR}/tests/*.[ch]pp ${SOURCE_DIR}/bench/*.[ch]pp)
execute_process(COMMAND ${CLANG_FORMAT} --dry-run --Werror ${files}
  RESULT_VARIABLE result ERROR_VARIABLE errors)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "clang-format: these files need formatting (run scripts/format):\n${errors}")
endif()
