# Parsers and writers of the project's file formats (each a small unit with line-numbered errors,
# so each can get a fuzz target).
add_library(rwtacho_io STATIC numbers.cpp csv.cpp count_log.cpp atomic_file.cpp message_text.cpp line_reader.cpp staged_dir.cpp interrupt_cleanup.cpp)
add_library(rwtacho::io ALIAS rwtacho_io)
target_include_directories(rwtacho_io PUBLIC ${PROJECT_SOURCE_DIR}/include)
rwtacho_host_target(rwtacho_io)
