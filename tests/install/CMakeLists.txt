add_test(NAME OutOfTreePlugin.BuildsAgainstInstalledPackageAndLoads
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_plugin_test.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(OutOfTreePlugin.BuildsAgainstInstalledPackageAndLoads PROPERTIES TIMEOUT 300)
