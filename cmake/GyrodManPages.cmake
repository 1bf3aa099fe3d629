# Man pages gyrod(8), gyroctl(1), gyrod.toml(5), generated at build time from the docs
# pages they document (one source: docs/gyrod.md, docs/gyroctl.md, docs/config.md) by
# pandoc, with docs/man/man-page.lua turning a docs page into a man page (its title into
# NAME, its tables into lists a terminal can show). Off only with -DGYROD_BUILD_MAN=OFF:
# a build that is asked for man pages and has no pandoc fails at configure, naming the
# package (scripts/install-deps installs it).
option(GYROD_BUILD_MAN "Generate and install the man pages (needs pandoc)" ON)
if(NOT GYROD_BUILD_MAN)
  return()
endif()
find_program(GYROD_PANDOC pandoc)
if(NOT GYROD_PANDOC)
  message(FATAL_ERROR "pandoc not found: it generates the man pages. Install it (apt-get install pandoc, "
                      "scripts/install-deps) or configure with -DGYROD_BUILD_MAN=OFF")
endif()
include(GNUInstallDirs)

set(GYROD_MAN_PAGES)
# gyrod_man_page(NAME SECTION HEADER SOURCE): ${CMAKE_BINARY_DIR}/man/NAME.SECTION.
function(gyrod_man_page name section header source)
  string(TOUPPER "${name}" title)
  set(output ${CMAKE_BINARY_DIR}/man/${name}.${section})
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${GYROD_PANDOC} --standalone --from markdown --to man
            --lua-filter ${PROJECT_SOURCE_DIR}/docs/man/man-page.lua
            --metadata title=${title} --metadata section=${section} --metadata "header=${header}"
            --metadata "footer=gyrod ${PROJECT_VERSION}" --metadata manname=${name}
            --output ${output} ${PROJECT_SOURCE_DIR}/${source}
    DEPENDS ${PROJECT_SOURCE_DIR}/${source} ${PROJECT_SOURCE_DIR}/docs/man/man-page.lua
    COMMENT "man page ${name}(${section}) from ${source}"
    VERBATIM)
  install(FILES ${output} DESTINATION ${CMAKE_INSTALL_MANDIR}/man${section})
  set(GYROD_MAN_PAGES ${GYROD_MAN_PAGES} ${output} PARENT_SCOPE)
endfunction()

gyrod_man_page(gyrod 8 "System Administration" docs/gyrod.md)
gyrod_man_page(gyroctl 1 "User Commands" docs/gyroctl.md)
gyrod_man_page(gyrod.toml 5 "File Formats" docs/config.md)
add_custom_target(gyrod_man_pages ALL DEPENDS ${GYROD_MAN_PAGES})
