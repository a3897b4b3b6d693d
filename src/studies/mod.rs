//! Studies built on the models: settling methods compared fragment by fragment
//! ([`compare`]) and charted speed against accuracy ([`speed_accuracy`]), the benchmarks
//! ([`bench_offlattice`], [`bench_lattice`], [`bench_kinematic_parry`], [`bench_run_tables`]),
//! and the paper's
//! reproduction: sweeps, fits, figures and the rule variants ([`reproduce`]), and the
//! paper's Fig. 1 and Fig. 6 assembled from a run's pictures ([`figure`]).

pub mod bench_dynamics;
pub mod bench_dynamics_batch;
pub mod bench_dynamics_parallel;
pub mod bench_kinematic_parry;
pub mod bench_lattice;
pub mod bench_offlattice;
pub mod bench_parallel;
pub mod bench_run_tables;
pub mod compare;
pub mod dynamics_convergence;
pub mod figure;
pub mod reproduce;
pub mod speed_accuracy;
