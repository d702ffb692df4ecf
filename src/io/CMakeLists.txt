# Parsers and writers of the project's file formats (each a small unit with line-numbered errors,
# so each can get a fuzz target), and the logic-analyzer capture readers (sigrok sessions over
# zlib, VCD) with the edge counter that turns a capture into a count log.
find_package(ZLIB REQUIRED)
add_library(rwtacho_io STATIC numbers.cpp csv.cpp count_log.cpp atomic_file.cpp message_text.cpp line_reader.cpp
            staged_dir.cpp unique_temporary.cpp interrupt_cleanup.cpp
            zip_archive.cpp logic_trace.cpp sigrok_session.cpp vcd.cpp edge_counter.cpp column_map.cpp json_writer.cpp)
add_library(rwtacho::io ALIAS rwtacho_io)
target_include_directories(rwtacho_io PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(rwtacho_io PRIVATE ZLIB::ZLIB)
rwtacho_host_target(rwtacho_io)
