# The layering check (tools/check_layering.cmake) on the real source tree, and
# on bad_tree/, where module `low` includes a header of, and links, module
# `high` above it: there the check must fail and name both uses.
add_test(NAME layering/check
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
          -P ${PROJECT_SOURCE_DIR}/tools/check_layering.cmake)
set_tests_properties(layering/check PROPERTIES PASS_REGULAR_EXPRESSION "layering ok: ")
add_test(NAME layering/check_catches_upward_use
  COMMAND ${CMAKE_COMMAND} -DBAD_TREE=${CMAKE_CURRENT_SOURCE_DIR}/bad_tree
          -DCHECK=${PROJECT_SOURCE_DIR}/tools/check_layering.cmake
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_violations.cmake)
