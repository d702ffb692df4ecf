# Physical effects: shared by the simulator (forward models) and the analysis (fits).
# Every .cpp here is an effect (or the shared machinery): the directory is globbed so that adding
# an effect is one file plus its line in registry.cpp (docs/tutorial-analysis-loop.md).
file(GLOB RWTACHO_EFFECT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rwtacho_effects STATIC ${RWTACHO_EFFECT_SOURCES})
add_library(rwtacho::effects ALIAS rwtacho_effects)
target_include_directories(rwtacho_effects PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(rwtacho_effects PUBLIC rwtacho_model rwtacho_io rwtacho_numeric)
rwtacho_host_target(rwtacho_effects)
