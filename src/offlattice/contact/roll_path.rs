//! The path of a fragment rolling without slipping on its support, and the conservative
//! first-root search used for every event along it.
//!
//! Disc i of the fragment (centre c_i, radius r_i) touches its support: a deposited disc
//! of centre Q and radius r_j, or the floor. Rolling without slipping, parametrised by
//! θ ≥ 0 in the sense `sense` (+1 counter-clockwise):
//!
//! - on a disc, c_i sweeps the circle of radius R = r_i + r_j about Q, its polar angle
//!   going from a0 to a0 + sense·θ, and the body turns by sense·k·θ, k = R / r_i (a coin
//!   rolling round an equal coin turns twice per orbit);
//! - on the floor, c_i moves along the floor by −sense·r_i·θ and the body turns by
//!   sense·θ.
//!
//! A body point p0 (world position at θ = 0) goes to p(θ) = c_i(θ) + Rot(turn(θ)) (p0 − c_i).
//! Its speed |dp/dθ| is at most |dc_i/dθ| + k |p0 − c_i| ([`RollPath::speed_bound`]), which
//! makes every gap along the path Lipschitz in θ with a known constant: the first root of a
//! gap is then found by [`first_root`], a branch-and-bound that discards an interval when
//! the Lipschitz lower bound of the gap is positive on it and bisects the rest to
//! [`ROOT_TOL`]; no fixed steps, and no root can be jumped over.

/// Width in θ (radians) to which a root is bisected: far below the contact tolerance
/// (1e-9 in length) for any path speed up to 100 radii per radian.
pub const ROOT_TOL: f64 = 1e-12;

/// A rolling path (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollPath {
    /// The support: Some((Qx, Qy, r_j)) a deposited disc (image touched), None the floor.
    pub support: Option<(f64, f64, f64)>,
    /// Centre of the rolling disc at θ = 0.
    pub ci: (f64, f64),
    pub ri: f64,
    /// +1: the body turns counter-clockwise; −1 clockwise.
    pub sense: f64,
}

impl RollPath {
    /// Body turn per unit θ: (r_i + r_j) / r_i on a disc, 1 on the floor.
    #[inline]
    pub fn k(&self) -> f64 {
        match self.support {
            Some((_, _, rj)) => (self.ri + rj) / self.ri,
            None => 1.0,
        }
    }

    /// Speed of the rolling disc's centre per unit θ.
    #[inline]
    fn centre_speed(&self) -> f64 {
        match self.support {
            Some((_, _, rj)) => self.ri + rj,
            None => self.ri,
        }
    }

    /// The rigid transform at θ: (c_i(θ), (sin, cos) of the body's turn).
    #[inline]
    pub fn at(&self, theta: f64) -> ((f64, f64), (f64, f64)) {
        match self.support {
            Some((qx, qy, rj)) => {
                let rr = self.ri + rj;
                let a0 = (self.ci.1 - qy).atan2(self.ci.0 - qx);
                let (sa, ca) = (a0 + self.sense * theta).sin_cos();
                (
                    (qx + rr * ca, qy + rr * sa),
                    (self.sense * self.k() * theta).sin_cos(),
                )
            }
            None => (
                (self.ci.0 - self.sense * self.ri * theta, self.ci.1),
                (self.sense * theta).sin_cos(),
            ),
        }
    }

    /// Where the body point at `p0` (world, θ = 0) is at θ, given the transform `at(θ)`.
    #[inline]
    pub fn carry(&self, p0: (f64, f64), t: ((f64, f64), (f64, f64))) -> (f64, f64) {
        let ((cx, cy), (s, c)) = t;
        let (ux, uy) = (p0.0 - self.ci.0, p0.1 - self.ci.1);
        (cx + c * ux - s * uy, cy + s * ux + c * uy)
    }

    /// The body point at `p0` at θ.
    #[inline]
    pub fn point(&self, p0: (f64, f64), theta: f64) -> (f64, f64) {
        self.carry(p0, self.at(theta))
    }

    /// Upper bound of |dp/dθ| for the body point at `p0`, over every θ.
    #[inline]
    pub fn speed_bound(&self, p0: (f64, f64)) -> f64 {
        let d = (p0.0 - self.ci.0).hypot(p0.1 - self.ci.1);
        self.centre_speed() + self.k() * d
    }

    /// The contact point of the rolling disc with its support at θ.
    #[inline]
    pub fn contact_point(&self, theta: f64) -> (f64, f64) {
        let ((cx, cy), _) = self.at(theta);
        match self.support {
            Some((qx, qy, rj)) => {
                let rr = self.ri + rj;
                (qx + (cx - qx) * rj / rr, qy + (cy - qy) * rj / rr)
            }
            None => (cx, 0.0),
        }
    }

    /// Velocity (per unit θ) of the body point `p` (world, at θ = 0): the body turns at
    /// sense·k about the contact point, its instantaneous centre.
    #[inline]
    pub fn velocity0(&self, p: (f64, f64)) -> (f64, f64) {
        let cp = self.contact_point(0.0);
        let w = self.sense * self.k();
        (-w * (p.1 - cp.1), w * (p.0 - cp.0))
    }
}

/// The first θ in [a, b] at which the continuous function `g` (positive at a, Lipschitz
/// with constant `lip`) is ≤ 0, to [`ROOT_TOL`]; None if g stays positive on [a, b].
///
/// Branch and bound over intervals, leftmost first: on [x, y] the Lipschitz bound gives
/// g ≥ (g(x) + g(y) − lip·(y − x)) / 2, so an interval where that is positive holds no root
/// and is dropped; others are halved. An interval narrower than [`ROOT_TOL`] that is not
/// dropped holds the first root (or a graze within lip·ROOT_TOL of touching, reported as
/// a contact); its right end is returned when g is ≤ 0 there, else its midpoint.
pub fn first_root(g: impl Fn(f64) -> f64, lip: f64, a: f64, b: f64) -> Option<f64> {
    first_root_eval(&g, lip, a, g(a), b, g(b))
}

fn first_root_eval(
    g: &impl Fn(f64) -> f64,
    lip: f64,
    a: f64,
    ga: f64,
    b: f64,
    gb: f64,
) -> Option<f64> {
    if ga <= 0.0 {
        return Some(a);
    }
    // Explicit stack of intervals; the left half is pushed last so it is taken first.
    let mut stack: Vec<(f64, f64, f64, f64)> = Vec::with_capacity(64);
    stack.push((a, ga, b, gb));
    while let Some((x, gx, y, gy)) = stack.pop() {
        // An interval whose right end is ≤ 0 holds a root whatever the rounding of the
        // bound (a head-on approach runs at the bound's speed, where the bound is tight).
        if gy > 0.0 && (gx + gy - lip * (y - x)) * 0.5 > 0.0 {
            continue; // no root in [x, y]
        }
        if y - x <= ROOT_TOL {
            return Some(if gy <= 0.0 { y } else { 0.5 * (x + y) });
        }
        let m = 0.5 * (x + y);
        let gm = g(m);
        if gm <= 0.0 {
            // A root in [x, m]: bisect for the first one there (the right half is later).
            stack.clear();
            stack.push((x, gx, m, gm));
            continue;
        }
        stack.push((m, gm, y, gy));
        stack.push((x, gx, m, gm));
    }
    None
}
