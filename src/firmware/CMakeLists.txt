# Firmware images for the bare-metal boards in platform/ (RWTACHO_PLATFORM picks the board).
add_subdirectory(tacho_demo)
add_subdirectory(preempt_stress)  # issue 12: real interrupt preemption of the ISR -> task hand-off
