//! The settings `crumble-bench dynamics` compares, per friction: the plain dynamics and
//! each speed-up added, the default, the candidates for the default and the finest
//! reference, in the report's order.

#[cfg(feature = "dynamics")]
pub(crate) use imp::*;

#[cfg(feature = "dynamics")]
mod imp {
    use super::super::imp::BEFORE;
    use crumble::offlattice::settle::dynamics::DynamicsParams;

    pub(crate) struct Setting {
        pub(crate) name: String,
        pub(crate) params: DynamicsParams,
        pub(crate) ballistic: bool,
        pub(crate) reuse: bool,
        pub(crate) gate: bool,
        pub(crate) rapier_sleep: bool,
        /// The fragment as one compound collider (false: a ball collider per disc).
        pub(crate) compound: bool,
    }

    /// The settings of one friction, built on the plain dynamics (`before`) and the default
    /// at that friction.
    struct SettingsAt {
        mu: f64,
        before: DynamicsParams,
        dflt: DynamicsParams,
    }

    impl SettingsAt {
        fn new(mu: f64) -> Self {
            SettingsAt {
                mu,
                before: DynamicsParams {
                    friction: mu,
                    ..BEFORE
                },
                dflt: DynamicsParams {
                    friction: mu,
                    ..DynamicsParams::DEFAULT
                },
            }
        }

        /// A setting with the speed-ups `ballistic`, `reuse` and `gate` as given, crumble's
        /// own sleep countdown and the compound collider.
        fn row(
            &self,
            name: &str,
            params: &DynamicsParams,
            ballistic: bool,
            reuse: bool,
            gate: bool,
        ) -> Setting {
            Setting {
                name: format!("μ={} {name}", self.mu),
                params: params.clone(),
                ballistic,
                reuse,
                gate,
                rapier_sleep: false,
                compound: true,
            }
        }

        /// A setting as [`Self::row`] with rapier's sleep and a ball collider per disc, as
        /// the plain dynamics has.
        fn old(
            &self,
            name: &str,
            params: &DynamicsParams,
            ballistic: bool,
            reuse: bool,
            gate: bool,
        ) -> Setting {
            Setting {
                rapier_sleep: true,
                compound: false,
                ..self.row(name, params, ballistic, reuse, gate)
            }
        }

        /// Every speed-up but the compound: a ball collider per disc, to measure the compound.
        fn balls(&self, name: &str, params: &DynamicsParams) -> Setting {
            Setting {
                compound: false,
                ..self.all(name, params)
            }
        }

        /// Every speed-up.
        fn all(&self, name: &str, params: &DynamicsParams) -> Setting {
            self.row(name, params, true, true, true)
        }

        /// The default at time step `dt`, sleep after `sleep` s below the plain dynamics'
        /// thresholds times `thr`, with `it` solver iterations.
        fn cand(&self, dt: f64, sleep: f64, thr: f64, it: u32) -> DynamicsParams {
            DynamicsParams {
                dt,
                time_until_sleep: sleep,
                sleep_linear: BEFORE.sleep_linear * thr,
                sleep_angular: BEFORE.sleep_angular * thr,
                solver_iterations: it,
                ..self.dflt.clone()
            }
        }

        /// The plain dynamics (first: the baseline of the poses), the same at half its time
        /// step, and the speed-ups added to it one after another.
        fn baselines(&self) -> Vec<Setting> {
            let before = &self.before;
            let half = DynamicsParams {
                dt: before.dt / 2.0,
                ..before.clone()
            };
            vec![
                self.old(
                    "before (stepped fall, world per fragment, rapier's sleep, no gate)",
                    before,
                    false,
                    false,
                    false,
                ),
                self.old(
                    "before at dt/2 (noise of the comparison)",
                    &half,
                    false,
                    false,
                    false,
                ),
                self.old("+ ballistic start", before, true, false, false),
                self.old("+ ballistic start + world reuse", before, true, true, false),
                self.old("+ world reuse only", before, false, true, false),
                self.old(
                    "+ ballistic + reuse + gate (rapier's sleep, woken from rest)",
                    before,
                    true,
                    true,
                    true,
                ),
                self.balls(
                    "+ ballistic + reuse + gate, own sleep countdown (velocity kept)",
                    before,
                ),
            ]
        }

        /// The default as it was before its last changes, and the default.
        fn defaults(&self) -> Vec<Setting> {
            // The default with rapier's contact recycling on, to measure what turning it off
            // costs.
            let recycling = DynamicsParams {
                contact_recycling: true,
                ..self.dflt.clone()
            };
            vec![
                self.balls(
                    "default but a ball collider per disc and contact recycling on (the default up to b82ef2c)",
                    &recycling,
                ),
                self.all(
                    "default but contact recycling on (the default up to 3922492)",
                    &recycling,
                ),
                self.all(
                    "default (all: the default sleep 0.1 s, one compound collider, no contact recycling)",
                    &self.dflt,
                ),
            ]
        }

        /// Candidates for the default: coarser time steps, shorter sleep, higher thresholds,
        /// fewer iterations ([`CANDIDATES`]).
        fn candidates(&self) -> Vec<Setting> {
            CANDIDATES
                .iter()
                .map(|&(label, dt, sleep, thresholds, iterations)| {
                    self.all(label, &self.cand(dt, sleep, thresholds, iterations))
                })
                .collect()
        }

        /// The finest reference (speed–accuracy chart's).
        fn reference(&self) -> Setting {
            self.all(
                "reference (dt 1/480, 8 iterations)",
                &DynamicsParams {
                    friction: self.mu,
                    ..crumble::studies::speed_accuracy::REFERENCE
                },
            )
        }
    }

    /// The candidates for the default, in the report's order: (label, dt, time until
    /// sleep, sleep thresholds × the default's, solver iterations).
    const CANDIDATES: [(&str, f64, f64, f64, u32); 8] = [
        ("candidate: sleep 0.1 s", 1.0 / 120.0, 0.1, 1.0, 4),
        (
            "candidate: sleep 0.1 s, thresholds ×4",
            1.0 / 120.0,
            0.1,
            4.0,
            4,
        ),
        (
            "candidate: dt 1/60, sleep 0.1 s, thresholds ×4",
            1.0 / 60.0,
            0.1,
            4.0,
            4,
        ),
        (
            "candidate: dt 1/60, sleep 0.1 s, thresholds ×10",
            1.0 / 60.0,
            0.1,
            10.0,
            4,
        ),
        (
            "candidate: dt 1/60, sleep 0.1 s, thresholds ×10, 2 iterations",
            1.0 / 60.0,
            0.1,
            10.0,
            2,
        ),
        (
            "candidate: dt 1/60, sleep 0.1 s, thresholds ×10, 1 iteration",
            1.0 / 60.0,
            0.1,
            10.0,
            1,
        ),
        (
            "candidate: dt 1/30, sleep 0.1 s, thresholds ×10, 2 iterations",
            1.0 / 30.0,
            0.1,
            10.0,
            2,
        ),
        (
            "candidate: dt 1/30, 16 iterations (the default's substep, dt / iterations = 1/480)",
            1.0 / 30.0,
            0.1,
            1.0,
            16,
        ),
    ];

    /// The settings at friction `mu`, in the report's order: the plain dynamics first (the
    /// baseline of the poses), the reference last.
    pub(crate) fn settings(mu: f64) -> Vec<Setting> {
        let at = SettingsAt::new(mu);
        let mut all = at.baselines();
        all.extend(at.defaults());
        all.extend(at.candidates());
        // Last of each friction: the finest reference (speed–accuracy chart's).
        all.push(at.reference());
        all
    }
}
