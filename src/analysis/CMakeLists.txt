# The analysis loop: engine (likelihood and structure fit), diagnosis, report, plots.
add_library(rwtacho_analysis STATIC engine.cpp trajectory.cpp accepted_edges.cpp counter_unwrap.cpp slip_tables.cpp normal_cdf.cpp poisson_binomial.cpp forward_pass.cpp pulse_forward.cpp structure_fit.cpp structure_steps.cpp initial_fits.cpp pulse_slips.cpp fresh_start.cpp refit_evidence.cpp whole_log_refits.cpp fit_threads.cpp screen_block.cpp term_slots.cpp claim_checks.cpp candidate_fits.cpp own_gain.cpp phase_timer.cpp diagnosis_run.cpp candidate_ranking.cpp acceptance.cpp verdict.cpp diagnose.cpp locate.cpp structure_test.cpp spectral_lines.cpp report.cpp report_number.cpp report_json.cpp report_plots.cpp svg_chart.cpp true_params.cpp html_report.cpp log_observations.cpp)
add_library(rwtacho::analysis ALIAS rwtacho_analysis)
# the no-reference ranking's bound from a line's first samples (initial_fits.cpp)
target_sources(rwtacho_analysis PRIVATE rank_prefix_bound.cpp)
target_include_directories(rwtacho_analysis PUBLIC ${PROJECT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(rwtacho_analysis PUBLIC rwtacho_effects rwtacho_numeric rwtacho_io rwtacho_model Threads::Threads)
rwtacho_host_target(rwtacho_analysis)
