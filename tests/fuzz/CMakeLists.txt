# libFuzzer targets (clang only; configured with -DCAPSTEP_BUILD_FUZZERS=ON, best together with
# -DCAPSTEP_SANITIZE=address). With CAPSTEP_BUILD_FUZZERS every capstep library is compiled with
# -fsanitize=fuzzer-no-link (cmake/capstep_helpers.cmake), so libFuzzer's coverage sees the code
# it fuzzes, not only these harness files. scripts/fuzz-short.sh builds and runs them; see
# docs/drivers.md for a longer run.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CAPSTEP_BUILD_FUZZERS needs clang (CC=clang CXX=clang++)")
endif()
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(src ${fuzz_sources})
  get_filename_component(stem ${src} NAME_WE)
  add_executable(${stem} ${src})
  target_link_libraries(${stem} PRIVATE capstep_process capstep_sim capstep_drivers capstep_options)
  target_compile_definitions(${stem} PRIVATE CAPSTEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${stem} PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
  target_link_options(${stem} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
