# The CAN driver against a real kernel CAN stack: Debian's stock kernel booted under qemu with a
# real vcan0 (scripts/vcan-qemu-run.sh). The guest's init is static; the test binary is dynamic
# (rt's allocation counter interposes malloc, which a static libc forbids) and the script copies
# the libraries `ldd` lists into the initramfs. Skips (77) only where qemu is not installed.
if(NOT CAPSTEP_BUILD_TESTS)
  return()
endif()
add_executable(vcan_init vcan_init.c)
target_compile_options(vcan_init PRIVATE -O2)
target_link_options(vcan_init PRIVATE -static -s)

add_executable(can_vcan_tests vcan_test.cpp)
target_link_libraries(can_vcan_tests PRIVATE capstep_drivers capstep_options GTest::gtest
                      GTest::gtest_main)

add_test(NAME vcan.socketcan_under_qemu
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/vcan-qemu-run.sh $<TARGET_FILE:can_vcan_tests>
                 $<TARGET_FILE:vcan_init> ${PROJECT_BINARY_DIR}/vcan-qemu-cache)
set_tests_properties(vcan.socketcan_under_qemu PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
