//! The paper's values, each once, with where it stands in the paper
//! (`../shared/reference/paper-fractal-substructures-2009.tex`). Every comparison with the
//! paper (the analysis, its plots, the structure table) takes them from here.

/// A value of the paper: its best estimate and its ± (0 where the paper gives none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperValue {
    pub value: f64,
    pub se: f64,
}

/// h_∞(l) ∝ l^α, α = 0.327 (Eq. (2), the best fit of Fig. 2); its ± is that of d_f = 2 − α.
pub const ALPHA: PaperValue = PaperValue {
    value: 0.327,
    se: 0.03,
};

/// d_f = 2 − α = 1.67 ± 0.03 (Eq. (3)).
pub const D_F: PaperValue = PaperValue {
    value: 1.67,
    se: 0.03,
};

/// The chunk mass m_c = 0.304 l^1.695 (Fig. 5 and its text): its exponent, the d_f of the
/// data collapse of Fig. 4.
pub const M_C_EXPONENT: PaperValue = PaperValue {
    value: 1.695,
    se: 0.0,
};

/// The prefactor of m_c = 0.304 l^1.695 (Fig. 5).
pub const M_C_PREFACTOR: PaperValue = PaperValue {
    value: 0.304,
    se: 0.0,
};

/// The dust exponent τ = 1.41, from the scaling relation d_f (2 − τ) = 1 (Eq. (7)) with
/// d_f = 1.695 (Fig. 4).
pub const TAU: PaperValue = PaperValue {
    value: 1.41,
    se: 0.0,
};

/// The box-counting dimension of the lattice model's bulk below l, d_f = 1.5 ± 0.1 (Fig. 8:
/// the figure's slope, read off it).
pub const LATTICE_BOXCOUNT_D_F: PaperValue = PaperValue {
    value: 1.5,
    se: 0.1,
};

/// The lattice model's steady bulk density ν ∝ l^(d_f − 2) = l^(−0.387 ± 0.005) (Fig. 7 and
/// its text).
pub const LATTICE_NU_EXPONENT: PaperValue = PaperValue {
    value: -0.387,
    se: 0.005,
};

/// The bulk solid fraction ∝ l^(d_f − 2), implied by d_f = 1.67 ± 0.03 (not fitted in
/// the paper).
pub const SOLID_FRACTION_EXPONENT: PaperValue = PaperValue {
    value: -0.33,
    se: 0.03,
};

/// M/N_f ∝ l: the mean fragment mass's exponent (Fig. 3, the text after Eq. (4)).
pub const FRAGMENT_MASS_EXPONENT: PaperValue = PaperValue {
    value: 1.0,
    se: 0.0,
};

/// N_f/N_p ∝ l^(d_f − 1) (Eq. (4)), with d_f = 1.67 ± 0.03.
pub const FRAGMENTS_PER_PORTION_EXPONENT: PaperValue = PaperValue {
    value: 0.67,
    se: 0.03,
};

/// The relaxation time n0 ∝ l^z, z = 1 (Eq. (1); the lattice model likewise, its text).
pub const Z: PaperValue = PaperValue {
    value: 1.0,
    se: 0.0,
};
