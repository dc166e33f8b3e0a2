# Dependencies point down only: the #include lines of every library source
# against the layer table in check-layers.sh (docs/architecture.md).
add_test(NAME layering_check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check-layers.sh ${PROJECT_SOURCE_DIR})
add_test(NAME layering_self_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/self-test.sh)
set_tests_properties(layering_check layering_self_test PROPERTIES LABELS unit TIMEOUT 60)
