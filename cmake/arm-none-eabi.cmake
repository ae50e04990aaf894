# Toolchain file: Cortex-M4(F), GNU Arm Embedded
# (Debian's gcc-arm-none-eabi + libnewlib-arm-none-eabi).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy)
set(CMAKE_SIZE arm-none-eabi-size)
set(CMAKE_NM arm-none-eabi-nm)

# No host executables can run the try-compile results.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# The floating-point ABI is set per library (firmware/CMakeLists.txt): hard
# float with the FPv4-SP unit for the float build, soft (no FP instruction) for
# the fixed-point build. Both must not appear on one command line, or the
# linker falls back to the ARM-mode C library.
set(SLOSH_MCU_FLAGS "-mcpu=cortex-m4 -mthumb")
# -fno-math-errno: sqrtf becomes the VSQRT instruction and libm never writes errno.
set(CMAKE_C_FLAGS_INIT "${SLOSH_MCU_FLAGS} -ffunction-sections -fdata-sections -fno-common -fno-math-errno")
set(CMAKE_CXX_FLAGS_INIT "${SLOSH_MCU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${SLOSH_MCU_FLAGS} -nostartfiles --specs=nano.specs -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
