# Writes the version header (OUT) from its template (IN) with the source tree's current git
# revision, at every build: summary.json, checkpoints and `sweep --resume` compare it, so an
# incremental build must not keep the revision of the tree it was configured from. The header is
# replaced only when its text changes, so an unchanged revision rebuilds nothing.
#   cmake -DSOURCE_DIR=... -DIN=... -DOUT=... -DPROJECT_VERSION=... -P write_version.cmake
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE MICPDEM_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT MICPDEM_GIT_REVISION)
  set(MICPDEM_GIT_REVISION "unknown")
endif()
configure_file(${IN} ${OUT}.new @ONLY)
file(COPY_FILE ${OUT}.new ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.new)
