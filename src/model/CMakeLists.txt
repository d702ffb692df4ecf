# The paper's model: equations (double forms here, integer twins inline in the header) and the
# exact forward model. Builds for targets too: no OS, no heap.
add_library(rwtacho_model STATIC equations.cpp forward.cpp)
add_library(rwtacho::model ALIAS rwtacho_model)
target_include_directories(rwtacho_model PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_options(rwtacho_model PRIVATE ${RWTACHO_HOST_WARNINGS} -Wconversion -Wsign-conversion
                                             -fno-exceptions -fno-rtti)
