# The bare-metal Cortex-M runtime: vector table and reset (startup.c), the linker script for the
# board's memory, and the semihosting hooks for images that run under QEMU or a debugger.
#   rwtacho_cortex_m_runtime      startup + linker script (every bare-metal image)
#   rwtacho_cortex_m_semihosting  argv and exit through semihosting (test images, QEMU demos)
# The memory comes from the preset (cache variables), e.g. MPS2: 4 MiB at 0x0 and 0x20000000.
enable_language(C)
set(RWTACHO_FLASH_ORIGIN "0x00000000" CACHE STRING "Bare-metal image: flash (code) origin")
set(RWTACHO_FLASH_SIZE "4M" CACHE STRING "Bare-metal image: flash (code) size")
set(RWTACHO_RAM_ORIGIN "0x20000000" CACHE STRING "Bare-metal image: RAM origin")
set(RWTACHO_RAM_SIZE "4M" CACHE STRING "Bare-metal image: RAM size")
set(RWTACHO_STACK_SIZE "0x2000" CACHE STRING "Bare-metal image: bytes reserved for the main stack")
configure_file(cortex_m.ld.in ${CMAKE_CURRENT_BINARY_DIR}/cortex_m.ld @ONLY)

# OBJECT libraries: an image that links them gets the objects themselves (the vector table and
# Reset_Handler are reached from nothing but the linker script, so an archive would drop them).
add_library(rwtacho_cortex_m_runtime OBJECT startup.c)
target_include_directories(rwtacho_cortex_m_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(rwtacho_cortex_m_runtime PRIVATE -Wall -Wextra -Werror)
target_link_options(rwtacho_cortex_m_runtime INTERFACE -nostartfiles -T ${CMAKE_CURRENT_BINARY_DIR}/cortex_m.ld
                    -Wl,--gc-sections)

add_library(rwtacho_cortex_m_semihosting OBJECT semihosting.c)
target_link_libraries(rwtacho_cortex_m_semihosting PUBLIC rwtacho_cortex_m_runtime)
target_compile_options(rwtacho_cortex_m_semihosting PRIVATE -Wall -Wextra -Werror)
