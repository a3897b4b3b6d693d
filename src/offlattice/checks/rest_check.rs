//! Does a settled fragment pass the static-equilibrium check of its own settling model?
//! (`crumble rule-variants` requires that every rest state pass the static-equilibrium
//! check of its own model.)
//!
//! The contacts are found again from the geometry, against the deposit the fragment came to
//! rest on (the fragment's own discs, the last ones of [`Settled::deposit`], left out), with
//! the method's contact tolerance; the method's own contact list is not used. The balance is
//! then decided by the existing checks:
//!
//! - [`EquilibriumModel::NoSlip`]: unlimited friction, each contact force in the half-plane
//!   f·n ≥ 0 ([`crate::offlattice::checks::no_slip::held_no_slip`], the Farkas dual);
//! - [`EquilibriumModel::Frictionless`]: normal forces only
//!   ([`crate::offlattice::checks::equilibrium`], non-negative least squares, μ = 0);
//! - [`EquilibriumModel::Coulomb`]: the friction cone |f_t| ≤ μ f_n (the same NNLS with the
//!   cone's edge rays).
//!
//! The residual tolerance is [`equilibrium_tol_for`] of the contact tolerance
//! ([`crate::offlattice::checks::equilibrium::EQUILIBRIUM_TOL`] = 1e-6 for the kinematic methods).

use crate::offlattice::checks::equilibrium::{
    equilibrium_tol_for, in_equilibrium, supports_from_contacts,
};
use crate::offlattice::checks::no_slip::{contact_frames, held_no_slip};
use crate::offlattice::cycles::packing::RestKind;
use crate::offlattice::cycles::Settled;
use crate::offlattice::settle::{centre_of_mass, find_contacts_tol, supports, Contact, Rest};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The static-equilibrium model a settling method's rest states are checked against.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum EquilibriumModel {
    /// Unlimited friction: the model of rolling without slipping, and of the kinematic
    /// rule's rest (two supports straddling the COM hold a body if friction is large
    /// enough).
    NoSlip,
    /// Frictionless contacts (normal forces only): the quasi-static frictionless descent.
    Frictionless,
    /// Coulomb friction with this coefficient μ > 0.
    Coulomb(f64),
}

impl EquilibriumModel {
    /// A short name for tables: `no slip`, `frictionless`, `Coulomb μ = 0.5`.
    pub fn name(&self) -> String {
        match self {
            EquilibriumModel::NoSlip => "no slip (unlimited friction)".into(),
            EquilibriumModel::Frictionless => "frictionless".into(),
            EquilibriumModel::Coulomb(mu) => format!("Coulomb, μ = {mu}"),
        }
    }

    /// Check the model's parameter: μ finite and > 0.
    pub fn validate(&self) -> Result<(), String> {
        match self {
            EquilibriumModel::Coulomb(mu) if !(mu.is_finite() && *mu > 0.0) => Err(format!(
                "check: Coulomb({mu}) is out of range: allowed a finite μ > 0 (Frictionless for μ = 0)"
            )),
            _ => Ok(()),
        }
    }
}

/// Is a fragment with discs `world` (x unwrapped) and these contacts at rest in `model`?
/// `contact_tol`: how exactly the contacts are located (sets the residual tolerance).
pub fn passes(
    model: EquilibriumModel,
    world: &[(f64, f64, f64)],
    contacts: &[Contact],
    contact_tol: f64,
) -> bool {
    let com = centre_of_mass(world);
    match model {
        EquilibriumModel::NoSlip => held_no_slip(com, &contact_frames(world, contacts)),
        EquilibriumModel::Frictionless => in_equilibrium(
            com,
            &supports_from_contacts(world, contacts),
            0.0,
            equilibrium_tol_for(contact_tol),
        ),
        EquilibriumModel::Coulomb(mu) => in_equilibrium(
            com,
            &supports_from_contacts(world, contacts),
            mu,
            equilibrium_tol_for(contact_tol),
        ),
    }
}

/// The contacts of the fragment just settled, found again from the deposit it rests on
/// (gap below `contact_tol`): the floor and the discs deposited before it.
pub fn rest_contacts(s: &Settled, contact_tol: f64) -> Vec<Contact> {
    let before = (s.deposit.len() - s.fragment.len()) as u32;
    let mut out = Vec::new();
    find_contacts_tol(s.world, s.deposit, contact_tol, &mut out);
    out.retain(|c| c.with.is_none_or(|(j, _, _)| j < before));
    out
}

/// The rest kind of a settled fragment as `generations.csv` counts it: a jammed fragment
/// with a contact that does not support it is `Hooked`.
pub fn rest_kind(rest: Rest, world: &[(f64, f64, f64)], contacts: &[Contact]) -> RestKind {
    match rest {
        Rest::Stable => RestKind::Stable,
        Rest::Hanging => RestKind::Hanging,
        Rest::Jammed if contacts.iter().any(|c| !supports(c, world)) => RestKind::Hooked,
        Rest::Jammed => RestKind::Jammed,
        Rest::Frozen => RestKind::Frozen,
        Rest::StepCap => RestKind::StepCap,
    }
}

/// The column name of a rest kind (as in `generations.csv`).
pub fn rest_kind_name(k: RestKind) -> &'static str {
    match k {
        RestKind::Stable => "stable",
        RestKind::Hanging => "hanging",
        RestKind::Jammed => "jammed (not hooked)",
        RestKind::Hooked => "jammed, hooked",
        RestKind::Frozen => "frozen (cap)",
        RestKind::Given => "given",
        RestKind::StepCap => "step cap",
    }
}

/// Fragments checked and failures, by rest kind.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Tally {
    /// (checked, failed) per rest kind name.
    pub by_rest: BTreeMap<String, (u64, u64)>,
}

impl Tally {
    /// Check the fragment just settled against `model` and count it.
    pub fn observe(&mut self, s: &Settled, model: EquilibriumModel, contact_tol: f64) {
        let contacts = rest_contacts(s, contact_tol);
        let ok = passes(model, s.world, &contacts, contact_tol);
        let kind = rest_kind(s.rest, s.world, &contacts);
        let e = self
            .by_rest
            .entry(rest_kind_name(kind).to_string())
            .or_default();
        e.0 += 1;
        e.1 += (!ok) as u64;
    }

    pub fn checked(&self) -> u64 {
        self.by_rest.values().map(|v| v.0).sum()
    }

    pub fn failed(&self) -> u64 {
        self.by_rest.values().map(|v| v.1).sum()
    }
}
