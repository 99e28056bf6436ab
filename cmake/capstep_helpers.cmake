# Shared build settings and the one function every library folder uses.

add_library(capstep_options INTERFACE)
add_library(capstep::options ALIAS capstep_options)
target_compile_options(capstep_options INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion>
  $<$<BOOL:${CAPSTEP_WERROR}>:-Werror>)
if(CAPSTEP_ARCH)
  target_compile_options(capstep_options INTERFACE -march=${CAPSTEP_ARCH})
endif()
if(CAPSTEP_SANITIZE STREQUAL "address")
  target_compile_options(capstep_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(capstep_options INTERFACE -fsanitize=address,undefined)
elseif(CAPSTEP_SANITIZE STREQUAL "thread")
  target_compile_options(capstep_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(capstep_options INTERFACE -fsanitize=thread)
elseif(NOT CAPSTEP_SANITIZE STREQUAL "")
  message(FATAL_ERROR "CAPSTEP_SANITIZE='${CAPSTEP_SANITIZE}': use '', 'address' or 'thread'")
endif()
# Fuzz builds: coverage instrumentation in every library, so libFuzzer is guided by the parsers'
# and loaders' own branches (the fuzz targets add -fsanitize=fuzzer for the driver).
if(CAPSTEP_BUILD_FUZZERS)
  target_compile_options(capstep_options INTERFACE -fsanitize=fuzzer-no-link)
endif()
install(TARGETS capstep_options EXPORT capstepTargets)

# capstep_add_library(<name> DEPS <targets...>): a static library from every .cpp below the calling
# folder (CONFIGURE_DEPENDS, so adding a file needs no CMake edit), headers installed alongside.
function(capstep_add_library name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
       ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
  get_filename_component(folder ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  if(sources)
    add_library(${name} STATIC ${sources})
    set(scope PUBLIC)
    target_link_libraries(${name} PRIVATE capstep_options)
  else()
    add_library(${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  add_library(capstep::${folder} ALIAS ${name})
  target_include_directories(${name} ${scope}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/capstep>)
  target_compile_features(${name} ${scope} cxx_std_20)
  target_link_libraries(${name} ${scope} ${ARG_DEPS})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${folder})
  foreach(h ${headers})
    get_filename_component(dir ${h} DIRECTORY)
    install(FILES ${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/capstep/${folder}/${dir})
  endforeach()
  install(TARGETS ${name} EXPORT capstepTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# capstep_add_test_folder(<name> DEPS <targets...>): one GoogleTest binary from every *_test.cpp below
# the calling folder; each TEST becomes its own CTest entry.
function(capstep_add_test_folder name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} capstep_options GTest::gtest GTest::gmock
                        GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE CAPSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             CAPSTEP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT})
endfunction()

# capstep_add_benchmarks(DEPS <targets...>): one Google Benchmark binary per *_bench.cpp.
function(capstep_add_benchmarks)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
  foreach(src ${sources})
    get_filename_component(stem ${src} NAME_WE)
    add_executable(${stem} ${src})
    target_link_libraries(${stem} PRIVATE ${ARG_DEPS} capstep_options benchmark::benchmark)
    target_compile_definitions(${stem} PRIVATE CAPSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
endfunction()
