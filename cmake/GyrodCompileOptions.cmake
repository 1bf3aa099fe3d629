# Warnings, sanitizers and the helper every gyrod target uses.
# -Wnull-dereference is a flow analysis that depends on inlining: under the sanitizers'
# instrumentation GCC 12 reports paths inside libstdc++ and CLI11 that cannot happen.
# Unsanitized builds keep it; sanitized ones check at run time (UBSan). (Decided here,
# not in a generator expression: GYROD_SANITIZE's comma, "address,undefined", would
# split $<BOOL:...> into two arguments.)
if(GYROD_SANITIZE)
  set(GYROD_NULL_DEREFERENCE_WARNING "")
else()
  set(GYROD_NULL_DEREFERENCE_WARNING -Wnull-dereference)
endif()
add_library(gyrod_compile_options INTERFACE)
target_compile_options(gyrod_compile_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wfloat-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual
  ${GYROD_NULL_DEREFERENCE_WARNING}
  $<$<BOOL:${GYROD_WERROR}>:-Werror>)
target_include_directories(gyrod_compile_options INTERFACE ${PROJECT_SOURCE_DIR})

if(GYROD_SANITIZE)
  message(STATUS "gyrod: building with -fsanitize=${GYROD_SANITIZE}")
  # -O1 as the sanitizers' documentation recommends; -g1 keeps the line tables their
  # reports need. Both after the build type's flags, so they win: -O2 -g made every
  # sanitized translation unit ~1.6x as expensive to compile for no better report.
  add_compile_options(-fsanitize=${GYROD_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all -O1 -g1)
  add_link_options(-fsanitize=${GYROD_SANITIZE})
  add_compile_definitions(GYROD_SANITIZED=1)
endif()

# gyrod_target_defaults(<target>): the project's warning set and include root.
function(gyrod_target_defaults target)
  target_link_libraries(${target} PRIVATE gyrod_compile_options)
endfunction()
