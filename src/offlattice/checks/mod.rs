//! Checks of settled fragments, apart from the physics they check (no settling method
//! imports them): static equilibrium with Coulomb friction or none ([`equilibrium`]), the
//! no-slip balance of rolling ([`no_slip`]), and every rest of a run checked against its
//! method's equilibrium model ([`rest_check`]).

pub mod equilibrium;
pub mod no_slip;
pub mod rest_check;
pub mod vertex_balance;
