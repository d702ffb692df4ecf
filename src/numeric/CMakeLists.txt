add_library(rwtacho_numeric STATIC linalg.cpp optimize.cpp fft.cpp)
add_library(rwtacho::numeric ALIAS rwtacho_numeric)
target_include_directories(rwtacho_numeric PUBLIC ${PROJECT_SOURCE_DIR}/include)
rwtacho_host_target(rwtacho_numeric)
