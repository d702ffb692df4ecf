# A cross build without the host tools builds the suite that runs on the target: the core's.
if(RWTACHO_BUILD_HOST_TOOLS)
  set(rwtacho_test_dirs core model checks io numeric can sim analysis cli capture report docs bench platform
                        sync_model reliability fuzz accuracy sanitize)
else()
  set(rwtacho_test_dirs core)
endif()
if(RWTACHO_PLATFORM STREQUAL "mps2_an386" OR TARGET preempt_stress)
  list(APPEND rwtacho_test_dirs firmware)  # src/firmware/ images under QEMU (the demo, the preemption stress)
endif()
if(TARGET rwtacho_cortex_m_semihosting)
  list(APPEND rwtacho_test_dirs bench/target)  # the step's instruction count under QEMU, a gate
endif()
foreach(dir IN LISTS rwtacho_test_dirs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
