# The exported package works for another project: install this build into a scratch prefix, then
# configure, build and run tests/package/consumer against it with find_package(capstep).
if(NOT CAPSTEP_BUILD_TESTS)
  return()
endif()
set(prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
set(consumer_build ${CMAKE_CURRENT_BINARY_DIR}/consumer-build)
add_test(NAME package.install
         COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${prefix})
add_test(NAME package.find_package_consumer
         COMMAND ${CMAKE_COMMAND} -E env CXX=${CMAKE_CXX_COMPILER}
                 sh -c "rm -rf '${consumer_build}' && ${CMAKE_COMMAND} -S '${CMAKE_CURRENT_SOURCE_DIR}/consumer' -B '${consumer_build}' -DCMAKE_PREFIX_PATH='${prefix}' -DCMAKE_BUILD_TYPE=Release && ${CMAKE_COMMAND} --build '${consumer_build}' && '${consumer_build}/consumer'")
set_tests_properties(package.install PROPERTIES FIXTURES_SETUP capstep_installed TIMEOUT 300)
set_tests_properties(package.find_package_consumer PROPERTIES FIXTURES_REQUIRED capstep_installed
                     PASS_REGULAR_EXPRESSION "omega 4\\.0" TIMEOUT 300)
