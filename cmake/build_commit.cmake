# Writes OUT (ryudo/build_commit.hpp) with `git describe --always --dirty` of SRC at build time, so a
# binary names the source it was built from ("unknown" outside a repository). The file is rewritten only
# when the description changes, so an unchanged tree rebuilds nothing.
execute_process(COMMAND git -C "${SRC}" describe --always --dirty
                OUTPUT_VARIABLE commit ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR commit STREQUAL "")
  set(commit "unknown")
endif()
set(content "#pragma once\n// Generated at build time by cmake/build_commit.cmake.\nnamespace ryudo {\ninline constexpr const char* kBuildCommit = \"${commit}\";\n}\n")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL content)
  file(WRITE "${OUT}" "${content}")
endif()
