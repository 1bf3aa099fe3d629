# Warnings, sanitizers and the helper every gyrod target uses.
add_library(gyrod_compile_options INTERFACE)
target_compile_options(gyrod_compile_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wfloat-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Wnull-dereference
  $<$<BOOL:${GYROD_WERROR}>:-Werror>)
target_include_directories(gyrod_compile_options INTERFACE ${PROJECT_SOURCE_DIR})

if(GYROD_SANITIZE)
  message(STATUS "gyrod: building with -fsanitize=${GYROD_SANITIZE}")
  add_compile_options(-fsanitize=${GYROD_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${GYROD_SANITIZE})
  add_compile_definitions(GYROD_SANITIZED=1)
endif()

# gyrod_target_defaults(<target>): the project's warning set and include root.
function(gyrod_target_defaults target)
  target_link_libraries(${target} PRIVATE gyrod_compile_options)
endfunction()
