//! Studies built on the models: settling methods compared fragment by fragment
//! ([`compare`]) and charted speed against accuracy ([`speed_accuracy`]), the paper's
//! reproduction: sweeps, fits, figures and the rule variants ([`reproduce`]), and the
//! paper's Fig. 1 and Fig. 6 assembled from a run's pictures ([`figure`]). The speed and
//! memory benchmarks are a crate of their own (`benchmarks/`, `crumble-bench`).

pub mod compare;
pub mod figure;
pub mod reproduce;
pub mod speed_accuracy;
