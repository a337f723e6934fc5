# Toolchain: GNU Arm Embedded (Debian gcc-arm-none-eabi + newlib) for an
# ARM Cortex-M4F, hard float (FPv4-SP: single precision only, so `float`
# arithmetic is native and `double` would be software).
#
#   cmake --preset cortex-m4        (CMakePresets.json)
#
# Firmware images are linked by hal/ports/cortex_m with their own start-up
# code (no newlib crt0, no heap); nosys.specs supplies stubs for anything
# the C library might reference.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_AR arm-none-eabi-ar)
set(CMAKE_RANLIB arm-none-eabi-ranlib)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy)
set(CMAKE_SIZE arm-none-eabi-size)

set(AMR_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
set(CMAKE_C_FLAGS_INIT "${AMR_CPU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_ASM_FLAGS_INIT "${AMR_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${AMR_CPU_FLAGS} -nostartfiles --specs=nosys.specs -Wl,--gc-sections")

# The compiler cannot link a test program without our start-up code.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Headers and libraries from the cross sysroot only; programs (lcm-gen,
# python) from the host.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE NEVER)
