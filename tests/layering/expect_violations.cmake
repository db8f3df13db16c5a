# Runs the layering check on bad_tree/ and requires it to fail with exactly the
# two violations planted there (an upward #include and an upward link).
execute_process(
  COMMAND ${CMAKE_COMMAND} -DROOT=${BAD_TREE} -P ${CHECK}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(text "${out}${err}")
string(REGEX REPLACE "[ \t\r\n]+" " " text "${text}")
if(rc EQUAL 0)
  message(FATAL_ERROR "the check passed a tree with upward uses:\n${text}")
endif()
foreach(expected
    "src/low/low.cc: #include \"rigcal/high/high.h\": module 'low' uses 'high'"
    "src/low/CMakeLists.txt: links rigcal_high_extra: module 'low' uses 'high'"
    "layering: 2 violation")
  string(FIND "${text}" "${expected}" at)
  if(at LESS 0)
    message(FATAL_ERROR "missing from the check's output: ${expected}\noutput: ${text}")
  endif()
endforeach()
message(STATUS "the check found both planted violations")
