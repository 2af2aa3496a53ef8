# Writes OUT with the source tree's git commit; rewrites it only when it changed.
execute_process(COMMAND git -C ${SRC} rev-parse HEAD OUTPUT_VARIABLE _rev
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0 OR _rev STREQUAL "")
  set(_rev "unknown")
endif()
execute_process(COMMAND git -C ${SRC} status --porcelain --untracked-files=no
                OUTPUT_VARIABLE _dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT _dirty STREQUAL "")
  set(_rev "${_rev}-dirty")
endif()
set(_text "namespace saa::sim { const char* GitCommit() { return \"${_rev}\"; } }\n")
if(EXISTS ${OUT})
  file(READ ${OUT} _old)
endif()
if(NOT _old STREQUAL _text)
  file(WRITE ${OUT} "${_text}")
endif()
