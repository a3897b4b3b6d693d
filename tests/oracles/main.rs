//! Oracle tests: physics and behaviour checked against independent references (closed
//! forms, brute-force searches, parry2d-f64, hand-worked cases, force balances, synthetic
//! data with known parameters). One test binary; each file is a module named after it.

#[path = "../support/mod.rs"]
mod support;

#[cfg(feature = "dynamics")]
mod dynamics_closed_forms;
mod fuzz_binary;
mod fuzz_scenes;
mod import_formats;
mod import_tolerances;
mod large_fragment_searches_split;
mod lattice_boxcount;
mod lattice_model;
mod lattice_output;
mod mesh_offset;
mod offlattice_conservation;
mod offlattice_contact_closed_forms;
mod offlattice_determinism;
mod offlattice_equilibrium;
mod offlattice_fall_matches_parry;
mod offlattice_hand_worked;
mod offlattice_kinematic_parry_matches_kinematic;
mod offlattice_no_overlap;
mod offlattice_pivot_sweep_brute_force;
mod offlattice_stability;
mod offlattice_vertex_balance;
mod offlattice_violations_are_counted;
mod pictures_colour_fragments;
mod reproduce_fits;
mod reproduce_relaxation_times;
mod reproduce_systematics;
mod rule_variants_equilibrium;
mod rule_variants_rolling;
mod side_by_side_differences;
mod structure_fractals;
mod structure_pair_coordination;
mod structure_porosity;
mod structure_snapshot_fragments;
