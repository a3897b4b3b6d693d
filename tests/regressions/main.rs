//! Regression tests: one module per issue_N_* file, each named after the failure it pins
//! (the soak test lives in tests/soak/). Some drive the built `crumble` binary
//! (tests/regressions/issue_8_support). The `issue_7_dynamics_*` modules other than
//! `issue_7_dynamics_scene_needs_the_feature` are built only with `--features dynamics`.

#[path = "../common/mod.rs"]
mod common;
#[path = "../issue_8_support/mod.rs"]
mod issue_8_support;

mod arguments_that_are_not_utf8_are_refused;
#[cfg(feature = "dynamics")]
mod dynamics_batches_settle_each_fragment_as_alone;
mod dynamics_cut_bonds_every_pair_closer_than_contact_tol;
mod dump_atom_count_must_match_its_rows;
mod inputs_that_are_not_regular_files_are_refused;
mod means_over_nothing_are_absent_never_zero;
mod radii_below_what_f64_resolves_at_the_width_are_refused;
mod set_names_the_allowed_range_as_the_scene_file_does;
mod unsettled_fragments_are_reported_wherever_counts_are_shown;
mod issue_10_soft_packing_run_creates_no_overlaps;
#[cfg(feature = "dynamics")]
mod issue_16_dynamics_ballistic_start_lands_as_the_stepped_fall;
#[cfg(feature = "dynamics")]
mod issue_16_dynamics_compound_fragment_has_the_discs_mass_and_inertia;
#[cfg(feature = "dynamics")]
mod issue_16_dynamics_compound_sees_a_second_contact_on_a_touched_disc;
#[cfg(feature = "dynamics")]
mod issue_16_dynamics_never_freezes_off_equilibrium;
#[cfg(feature = "dynamics")]
mod issue_16_dynamics_parallel_settling_equals_the_sequential_order;
mod issue_16_dynamics_rule_variants_plan;
mod issue_17_analyse_a_file_says_file_exists;
mod issue_17_analyse_folds_a_foreign_run_into_the_fits;
mod issue_17_analyse_of_a_killed_sweep_reports_na_without_a_word;
mod issue_17_contact_tol_nan_accepted;
mod issue_17_csv_duplicate_column_taken_silently;
mod issue_17_dump_declaring_10e12_atoms_aborts;
mod issue_17_dump_z_projected_without_a_word;
mod issue_17_duplicate_atom_lines_take_quadratic_time;
mod issue_17_jobs_0_accepted;
mod issue_17_resume_of_edited_scene_blames_overrides_never_given;
mod issue_17_run_sigkilled_after_its_checkpoint_keeps_later_rows;
mod issue_17_run_tables_rewritten_whole_every_generation;
mod issue_17_snapshot_every_5_of_10e9_generations_fills_the_disk;
mod issue_17_structure_killed_mixes_old_and_new_files;
mod issue_17_structure_of_interrupted_run_says_no_width;
mod issue_17_sweep_meshes_1e_minus_10_apart_give_alpha_0;
mod issue_17_sweep_negative_seeds_names_no_field;
mod issue_17_sweep_skips_a_run_by_its_summary_alone;
mod issue_17_two_runs_into_one_out_mix_their_files;
mod issue_17_two_sweeps_on_one_directory_leave_a_run_half_written;
mod issue_18_lattice_picture_memory_estimate_below_peak;
mod issue_19_shards_started_together_remove_each_others_temporaries;
mod issue_28_outputs_replace_or_remove_only_what_crumble_wrote;
mod issue_29_random_mesh_offset_resume_is_byte_identical;
mod issue_2_pivot_never_hangs_from_a_disc_above;
mod issue_2_scene_load_rejects_overlapping_listed_discs;
mod issue_2_wedged_disc_pivots_in_its_pocket;
mod issue_7_collinear_touching_pair_creeps_to_the_cap;
#[cfg(feature = "dynamics")]
mod issue_7_dynamics_compare_sees_the_kinematic_deposit;
#[cfg(feature = "dynamics")]
mod issue_7_dynamics_corridor_is_large_enough;
#[cfg(feature = "dynamics")]
mod issue_7_dynamics_exact_ties_with_equal_discs;
#[cfg(feature = "dynamics")]
mod issue_7_dynamics_fragment_never_sleeps_hits_step_cap;
#[cfg(feature = "dynamics")]
mod issue_7_dynamics_resting_penetration_grows_with_deposit_height;
mod issue_7_dynamics_scene_needs_the_feature;
#[cfg(feature = "dynamics")]
mod issue_7_dynamics_stale_contacts_after_sleep;
#[cfg(feature = "dynamics")]
mod issue_7_dynamics_tunnels_without_ccd_at_large_step;
mod issue_7_exact_ties_with_equal_discs;
mod issue_7_parry_nonlinear_cast_misses_grazing_contacts;
mod issue_8_broken_pipe_kills_the_run;
mod issue_8_coupled_overrides_rejected_one_at_a_time;
mod issue_8_fixed_radius_0_001_reports_height_0;
mod issue_8_integer_out_of_bounds_names_no_field;
mod issue_8_no_paraview_output;
mod issue_8_out_overwritten_without_a_word;
mod issue_8_restart_from_snapshot_restarts_generation_count;
mod issue_8_set_file_path_resolved_and_recorded_relative;
mod issue_8_sigint_leaves_tmp_and_no_summary;
mod issue_8_sweep_sigint_exits_130_and_resumes;
mod issue_8_width_1e300_panics;
mod issue_9_quasi_static_rests_are_frictionless_equilibria;
mod issue_9_rule_variants_pipeline;
