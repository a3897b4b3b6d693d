//! Soak tests: slow (tens of seconds), runs killed at random moments and resumed.

#[path = "../issue_8_support/mod.rs"]
mod issue_8_support;

mod issue_17_soak_sigkilled_sweeps_rerun;
mod issue_8_soak_killed_and_resumed_runs;
