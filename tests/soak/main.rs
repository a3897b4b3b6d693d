//! Soak tests: slow (tens of seconds), runs killed at random moments and resumed.

#[path = "../support/mod.rs"]
mod support;

mod runs_killed_and_resumed_end_as_uninterrupted;
mod sweeps_killed_at_seeded_moments_end_as_uninterrupted;
