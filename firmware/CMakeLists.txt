# Firmware images for the bare-metal boards in platform/ (RWTACHO_PLATFORM picks the board).
add_subdirectory(tacho_demo)
