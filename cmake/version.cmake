# Writes version.hpp from version.hpp.in with the current commit (`git describe --always
# --dirty`: a binary built from uncommitted changes says so). Run at every build by the
# crownsph_version target; the file is replaced only when its text changes, so an unchanged
# commit recompiles nothing.
execute_process(COMMAND git describe --always --dirty --abbrev=7
  WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE CROWNSPH_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT CROWNSPH_GIT_COMMIT)
  set(CROWNSPH_GIT_COMMIT "unknown")
endif()
set(PROJECT_VERSION ${VERSION})
configure_file(${IN} ${OUT}.tmp @ONLY)
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.tmp)
