# The demo wheel (one place: the build generates its edge table from these, and the telemetry
# test checks the firmware's output against the same values). 169.9 rpm with P = 18 at Ts = 0.1 s
# is 5.097 counts per sample. Every pulse is misplaced by 1.0 to 1.5 deg, alternately early and
# late (the paper's Example 7 pattern, uneven): theta_e = 1.5 deg. Two pulses five spacings apart
# moved towards each other by 2.2 deg or more can lose a count when the sample's remainder is
# below that (Table 8's -1 case): N-1 = 4, outside the band an ideal tacho would allow (N..N+1).
set(RWTACHO_DEMO_RPM_MILLI 169900)
set(RWTACHO_DEMO_PULSES 18)
set(RWTACHO_DEMO_OFFSETS_MDEG "1500,-1400,1300,-1500,1200,-1500,1500,-1100,1400,-1500,1500,-1300,1000,-1500,1500,-1200,1500,-1500")
set(RWTACHO_DEMO_THETA_E_MDEG 1500)
set(RWTACHO_DEMO_START_MDEG 7300)
set(RWTACHO_DEMO_SAMPLES 600)
set(RWTACHO_DEMO_SAMPLE_PERIOD_US 100000)  # the core's default Ts, which the firmware runs with
math(EXPR RWTACHO_DEMO_SECONDS "${RWTACHO_DEMO_SAMPLES} * ${RWTACHO_DEMO_SAMPLE_PERIOD_US} / 1000000 + 2")
set(RWTACHO_DEMO_CLOCK_HZ 25000000)  # MPS2 SYSCLK (platform/mps2_an386 board.hpp)
