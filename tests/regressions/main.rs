//! Regression tests: one module per file, each named after the guarantee it gives; the
//! failure it pins is the `Pins:` line of its header (the soak tests live in tests/soak/).
//! Some drive the built `crumble` binary (tests/support). The modules marked
//! `#[cfg(feature = "dynamics")]` are built only with `--features dynamics`.

#[path = "../support/mod.rs"]
mod support;

mod a_closed_pipe_neither_stops_a_run_nor_panics;
mod a_collinear_touching_pair_does_not_stop_the_turn;
mod a_column_named_twice_is_refused;
mod a_dump_declaring_more_atoms_than_it_can_hold_is_refused;
mod a_dump_with_non_zero_z_is_named_in_the_load_report;
mod a_mean_radius_outside_its_range_is_refused;
mod a_run_killed_after_its_checkpoint_resumes_to_the_uninterrupted_tables;
mod a_run_whose_output_exceeds_the_free_disk_is_refused;
mod a_scene_beyond_the_machines_memory_is_refused;
mod a_scene_beyond_the_process_memory_limit_is_refused;
mod a_second_run_into_a_running_out_is_refused;
mod a_second_sweep_on_a_running_sweep_directory_is_refused;
mod a_set_file_path_is_recorded_absolute_and_checked_as_run_does;
mod a_sweep_rerun_resumes_an_unfinished_run_from_its_checkpoint;
mod an_out_holding_another_run_is_refused_unless_forced;
mod analyse_of_a_file_says_it_is_not_a_sweep_directory;
mod analyse_of_an_incomplete_sweep_names_the_missing_runs;
mod analyse_refuses_a_foreign_run_in_a_sweep;
mod arguments_that_are_not_utf8_are_refused;
mod coupled_overrides_are_validated_together;
mod dump_atom_count_must_match_its_rows;
#[cfg(feature = "dynamics")]
mod dynamics_awake_fragment_stops_at_the_step_cap_and_is_counted;
#[cfg(feature = "dynamics")]
mod dynamics_ballistic_start_lands_as_the_stepped_fall;
#[cfg(feature = "dynamics")]
mod dynamics_batches_settle_each_fragment_as_alone;
#[cfg(feature = "dynamics")]
mod dynamics_compare_sees_the_kinematic_deposit;
#[cfg(feature = "dynamics")]
mod dynamics_compound_fragment_has_the_discs_mass_and_inertia;
#[cfg(feature = "dynamics")]
mod dynamics_compound_sees_a_second_contact_on_a_touched_disc;
#[cfg(feature = "dynamics")]
mod dynamics_corridor_is_large_enough;
mod dynamics_cut_bonds_every_pair_closer_than_contact_tol;
#[cfg(feature = "dynamics")]
mod dynamics_exact_ties_with_equal_discs_never_overlap;
#[cfg(feature = "dynamics")]
mod dynamics_never_freezes_off_equilibrium;
#[cfg(feature = "dynamics")]
mod dynamics_parallel_settling_equals_the_sequential_order;
#[cfg(feature = "dynamics")]
mod dynamics_resting_contacts_come_from_the_final_pose;
#[cfg(feature = "dynamics")]
mod dynamics_resting_penetration_does_not_grow_with_height;
mod dynamics_rule_variants_plan_runs_every_variant;
mod dynamics_scene_needs_the_feature;
#[cfg(feature = "dynamics")]
mod dynamics_tunnelling_without_ccd_is_flagged;
mod every_method_settles_in_lanes_as_the_sequential_loop;
mod exact_ties_with_equal_discs_never_overlap;
mod inputs_that_are_not_regular_files_are_refused;
mod jobs_0_is_refused;
mod lattice_memory_estimate_bounds_a_run_with_pictures;
mod means_over_nothing_are_absent_never_zero;
mod out_of_bounds_integers_name_their_field;
mod outputs_replace_or_remove_only_what_crumble_wrote;
mod pivot_closed_form_finds_the_grazing_contacts_parrys_cast_misses;
mod pivot_never_hangs_from_a_disc_above;
mod quasi_static_rests_are_frictionless_equilibria;
mod radii_below_what_f64_resolves_at_the_width_are_refused;
mod random_mesh_offset_resume_is_byte_identical;
mod resume_from_a_checkpoint_is_byte_identical;
mod resume_of_an_edited_scene_names_its_scene_and_checkpoint;
mod rule_variants_runs_every_variant_through_the_pipeline;
mod run_tables_are_appended_a_row_at_a_time;
mod run_with_lanes_is_byte_identical_to_one_thread;
mod scene_load_rejects_overlapping_listed_discs;
mod set_names_the_allowed_range_as_the_scene_file_does;
mod shards_started_together_all_finish_the_sweep;
mod sigint_checkpoints_writes_the_summary_and_resumes;
mod snapshots_are_the_same_bytes_on_any_number_of_threads;
mod soft_packing_run_creates_no_overlaps;
mod structure_contact_tol_out_of_range_is_refused;
mod structure_killed_leaves_the_old_or_the_new_folder_whole;
mod structure_of_an_interrupted_run_names_its_resume_command;
mod sweep_meshes_within_1e_6_are_refused_as_repeats;
mod sweep_out_of_range_seeds_name_their_field;
mod sweep_sigint_exits_130_and_resumes;
mod the_overlap_search_stops_at_the_first_pair_beyond_tolerance;
mod the_scene_layer_reads_no_packing_file;
mod unsettled_fragments_are_reported_wherever_counts_are_shown;
mod vtk_snapshots_read_back_as_the_packing_files;
mod wedged_disc_pivots_in_its_pocket;
