//! Command-line tests: the `crumble` binary, its commands and the scene and sweep files run
//! and loaded as a user would (tests/scenes, tests/sweeps, tests/golden, scenes/). One test
//! binary; each file is a module named after it.

mod disk_estimate_bounds_a_run;
mod figure_panels;
mod import_cli;
mod layout_dependencies_run_one_way;
mod layout_outputs_unchanged;
mod local_slopes_merges_analyses_of_a_reading;
mod offlattice_scenes;
mod reproduce_sweep;
mod reproduce_sweep_files;
mod structure_report;
mod summary_records_the_runs_cpu_time;
