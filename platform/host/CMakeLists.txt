find_package(Threads REQUIRED)
add_library(rwtacho_platform STATIC host_platform.cpp)
target_link_libraries(rwtacho_platform PUBLIC Threads::Threads)
rwtacho_host_target(rwtacho_platform)
