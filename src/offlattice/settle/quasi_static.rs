//! Rule variant: **quasi-static descent without friction** (scene `settling: QuasiStatic`).
//!
//! The fragment is released as in the default rule and falls straight down to its first
//! contact (closed form). From then on it moves by the overdamped, frictionless descent:
//!
//! 1. At the current contacts (gap below [`CONTACT_TOL`]; contact k between the fragment's
//!    disc i, centre c_i = G + r_i, and a deposited disc or the floor, normal n_k pointing
//!    into the fragment), a rigid velocity q̇ = (v, ω) changes the gap at the rate
//!    a_k · q̇ = n_k · (v + ω × r_i). The descent velocity is the gravity's velocity
//!    M⁻¹f (f = (0, −m, 0), M = diag(m, m, I), mass ∝ r² per disc) projected onto the
//!    cone {a_k · q̇ ≥ 0} in the kinetic-energy metric: q̇ = M⁻¹(f + Σ λ_k a_k) with
//!    λ = argmin_{λ ≥ 0} |M^{-1/2}(f + Σ λ_k a_k)| (non-negative least squares,
//!    [`crate::core::nnls::nnls`]). This is the velocity of a body under
//!    gravity, frictionless unilateral contacts and a drag proportional to each mass
//!    element's velocity; the λ_k are the contact forces, and the contacts with λ_k > 0
//!    are *binding* (they keep pressing).
//! 2. **At rest** exactly when q̇ = 0, i.e. when f + Σ λ_k a_k = 0 has a solution λ ≥ 0:
//!    the frictionless static-equilibrium condition (to [`REST_TOL`] in units of the weight).
//!    No other rest exists: nothing is jammed, hooked or hanging.
//! 3. **Move** along q̇ to the next event: the pose goes along q̇ (COM translated, body turned
//!    about the COM), then back onto the binding contacts (Gauss–Newton, the smallest
//!    correction in the same metric, gaps to [`CORRECTION_TOL`]); the move ends at the first
//!    of (a) a new contact, found with a rigorous second-order lower bound on every
//!    non-contact pair's gap along the straight move in pose space and the root of that
//!    bound (never by fixed steps: [`QuasiStatic::first_touch`]; current contacts are
//!    checked at the move's end only, and a non-binding one found closing is held shut and
//!    the move redone); (b) a line search: a move whose COM descends less than a quarter of
//!    the first-order rate (Armijo) is shortened to the minimum of the parabola through the
//!    heights at both ends and the initial rate (this tests the end point only: a move may
//!    overshoot a minimum along a linkage, or pass over a small rise); (c) a displacement of
//!    [`MOVE_MAX`] for the fastest disc, after which the direction is recomputed because it
//!    turns continuously on curved contact paths (two binding contacts make a four-bar
//!    linkage). A contact released (λ_k = 0 and separating) is dropped by the next
//!    projection; with no contact left the fragment falls in closed form again.
//! 4. `max_pivot_steps` caps the moves; a fragment at the cap is frozen where it is
//!    (`Rest::Frozen`, counted). So is one whose every move is refused (by the line search,
//!    or by a correction that does not converge) although the residual is above
//!    [`REST_TOL`]; the count does not tell the two apart. Hypothesis for the refusals: near
//!    a minimum the height drop of a move (~residual²/curvature) falls below the rounding of
//!    the COM height at large heights, so the line search sees only rounding.
//!
//! The rest states are exact frictionless equilibria whatever the path; the path itself
//! follows the metric's descent flow to first order in [`MOVE_MAX`] (the choice of metric,
//! drag on each mass element, is a reading: the rule asks for the "fastest" descent,
//! which needs a norm; this is the one that makes the flow an overdamped dynamics).

use crate::core::nnls::nnls;
use crate::core::tolerances::CONTACT_TOL;
use crate::offlattice::model::deposit::Deposit;
use crate::offlattice::settle::{
    fall_distance, find_contacts, place, Contact, Fragment, FromPose, Pose, Rest, Steps,
};

/// Largest displacement (mean radii) of any disc of the fragment in one move, after which
/// the descent direction is computed again. The direction turns continuously while the
/// fragment slides round a support, so a move of fixed direction follows the flow only to
/// first order in this length; the rest state does not depend on it (it is an exact
/// equilibrium), only which rest is reached. A quarter radius keeps the path within a few
/// hundredths of a radius of the flow on a support of radius 1 (second-order deviation
/// ~ MOVE_MAX² / 2).
pub const MOVE_MAX: f64 = 0.25;

/// The fragment is at rest when the out-of-balance force (units of the weight) and torque
/// (weight × mean radius) left by the best contact forces are below this. Ten times below
/// [`crate::offlattice::checks::equilibrium::EQUILIBRIUM_TOL`], so every rest state passes the
/// independent check with margin; far above the NNLS rounding (1e-13).
pub const REST_TOL: f64 = 1e-7;

/// Binding contacts are brought back to gaps below this after each move: well inside
/// [`CONTACT_TOL`], so a binding contact stays a contact. Coordinates round at ~1e-13 at
/// heights of 10^3, so this is only a few ulp there, and out of reach at heights of 10^4,
/// where we expect (not measured) corrections to fail and fragments to freeze: QuasiStatic
/// has run only at the heights of the quick sweep (mean heights up to ~1,100 radii).
pub const CORRECTION_TOL: f64 = 1e-12;

/// A contact force counts as pressing (the contact binding) above this share of the weight:
/// far above the NNLS rounding (1e-13), far below any force that holds a fragment.
const BINDING_FORCE: f64 = 1e-10;

/// Relative margin by which a move stops short of the first touch of a pair's gap bound
/// (see [`QuasiStatic::advance`]): large against the rounding of the correction (1e-12),
/// small enough that the next move closes the remaining gap at once.
const TOUCH_MARGIN: f64 = 1e-6;

/// The deposited discs gathered for a move are those a disc can reach by moving this far
/// (twice [`MOVE_MAX`]: room for the correction onto the binding contacts); a trial move
/// that takes a disc further is halved.
const GATHER_TRAVEL: f64 = 2.0 * MOVE_MAX;

/// Shortenings of one move (halvings, line-search and touch steps) before it gives up:
/// 2^-100 of the first trial is far below the resolution of a pose.
const MAX_HALVINGS: u32 = 100;

/// The quasi-static settler, with its scratch buffers.
pub struct QuasiStatic {
    pub max_moves: u32,
    pub world: Vec<(f64, f64, f64)>,
    pub contacts: Vec<Contact>,
    trial: Vec<(f64, f64, f64)>,
    near: Vec<Near>,
}

/// A deposited disc (image centre, radius) that a fragment disc may reach during a move.
#[derive(Clone, Copy, Debug)]
struct Near {
    disc: usize,
    /// Deposited disc index, or `u32::MAX` for the floor.
    with: u32,
    x: f64,
    y: f64,
    r: f64,
}

/// The descent at one contact state.
#[derive(Clone, Debug)]
pub struct Descent {
    /// Velocity (vx, vy, ω) of the COM and the body.
    pub qdot: [f64; 3],
    /// Contact forces λ_k (units of the weight), one per contact.
    pub forces: Vec<f64>,
    /// Largest component of the out-of-balance force and torque (units of the weight and
    /// weight × mean radius).
    pub residual: f64,
}

/// Mass (∝ Σ r²) and moment of inertia about the COM of the discs `world` (centre `com`).
pub fn mass_and_inertia(world: &[(f64, f64, f64)], com: (f64, f64)) -> (f64, f64) {
    let (mut m, mut i) = (0.0, 0.0);
    for &(x, y, r) in world {
        let w = r * r;
        let (dx, dy) = (x - com.0, y - com.1);
        m += w;
        i += w * (dx * dx + dy * dy + 0.5 * r * r);
    }
    (m, i)
}

/// The unit normal (into the fragment) of contact `c` of the fragment's discs `world`.
pub fn contact_normal(world: &[(f64, f64, f64)], c: &Contact) -> (f64, f64) {
    let (x, y, _) = world[c.disc];
    match c.with {
        None => (0.0, 1.0),
        Some((_, xj, yj)) => {
            let (dx, dy) = (x - xj, y - yj);
            let d = (dx * dx + dy * dy).sqrt().max(1e-300);
            (dx / d, dy / d)
        }
    }
}

/// Row a_k of contact k: the gap rate is a_k · (vx, vy, ω). The gap of a disc pair and of
/// a disc and the floor changes with the disc centre's velocity v + ω × r_i along n_k.
fn row(world: &[(f64, f64, f64)], com: (f64, f64), c: &Contact) -> [f64; 3] {
    let n = contact_normal(world, c);
    let (x, y, _) = world[c.disc];
    let (rx, ry) = (x - com.0, y - com.1);
    [n.0, n.1, rx * n.1 - ry * n.0]
}

/// The frictionless descent of a fragment (discs `world`, COM `com`) at `contacts`
/// (step 1 of the module's rule).
pub fn descent(world: &[(f64, f64, f64)], com: (f64, f64), contacts: &[Contact]) -> Descent {
    let (m, inertia) = mass_and_inertia(world, com);
    let w = [m.sqrt(), m.sqrt(), inertia.sqrt()];
    let rows: Vec<[f64; 3]> = contacts.iter().map(|c| row(world, com, c)).collect();
    let cols: Vec<[f64; 3]> = rows
        .iter()
        .map(|a| [a[0] / w[0], a[1] / w[1], a[2] / w[2]])
        .collect();
    // min |B λ − b| with B = M^{-1/2} A^T and b = −M^{-1/2} f = (0, √m, 0).
    let (lambda, _) = nnls(&cols, [0.0, w[1], 0.0]);
    // Out-of-balance generalised force F = f + A^T λ.
    let mut force = [0.0, -m, 0.0];
    for (a, &l) in rows.iter().zip(&lambda) {
        for k in 0..3 {
            force[k] += l * a[k];
        }
    }
    let qdot = [force[0] / m, force[1] / m, force[2] / inertia];
    let residual = force.iter().fold(0.0f64, |acc, f| acc.max(f.abs())) / m;
    Descent {
        qdot,
        forces: lambda.iter().map(|l| l / m).collect(),
        residual,
    }
}

fn gap_of(x: f64, y: f64, r: f64, n: &Near) -> f64 {
    if n.with == u32::MAX {
        y - r
    } else {
        let (dx, dy) = (x - n.x, y - n.y);
        (dx * dx + dy * dy).sqrt() - r - n.r
    }
}

impl QuasiStatic {
    pub fn new(max_moves: u32) -> Self {
        QuasiStatic {
            max_moves,
            world: Vec::new(),
            contacts: Vec::new(),
            trial: Vec::new(),
            near: Vec::new(),
        }
    }
}

impl FromPose for QuasiStatic {
    /// Fall, then descend until rest, from `pose`.
    fn settle_from(
        &mut self,
        frag: &Fragment,
        pose: &mut Pose,
        deposit: &Deposit,
    ) -> (Rest, Steps) {
        let mut steps = Steps::default();
        'fall: loop {
            place(frag, pose, &mut self.world);
            pose.y -= fall_distance(&self.world, deposit);
            loop {
                place(frag, pose, &mut self.world);
                find_contacts(&self.world, deposit, &mut self.contacts);
                if self.contacts.is_empty() {
                    continue 'fall;
                }
                let d = descent(&self.world, (pose.x, pose.y), &self.contacts);
                if d.residual <= REST_TOL {
                    return (Rest::Stable, steps);
                }
                if steps.pivots >= self.max_moves {
                    return (Rest::Frozen, steps);
                }
                steps.pivots += 1;
                let binding: Vec<Contact> = self
                    .contacts
                    .iter()
                    .zip(&d.forces)
                    .filter(|(_, &l)| l > BINDING_FORCE)
                    .map(|(c, _)| *c)
                    .collect();
                if !self.advance(frag, pose, &d.qdot, binding, deposit) {
                    place(frag, pose, &mut self.world);
                    find_contacts(&self.world, deposit, &mut self.contacts);
                    return (Rest::Frozen, steps);
                }
            }
        }
    }

    fn world(&self) -> &[(f64, f64, f64)] {
        &self.world
    }

    fn contacts(&self) -> &[Contact] {
        &self.contacts
    }
}

impl QuasiStatic {
    /// One move along `qdot` (step 3); `pose` is updated. False if no move lowers the COM.
    fn advance(
        &mut self,
        frag: &Fragment,
        pose: &mut Pose,
        qdot: &[f64; 3],
        mut binding: Vec<Contact>,
        deposit: &Deposit,
    ) -> bool {
        let reach_body = frag
            .discs
            .iter()
            .map(|&(x, y, _)| (x * x + y * y).sqrt())
            .fold(0.0f64, f64::max);
        let speed = (qdot[0] * qdot[0] + qdot[1] * qdot[1]).sqrt() + qdot[2].abs() * reach_body;
        if speed.is_nan() || speed <= 0.0 {
            return false;
        }
        let mut s = MOVE_MAX / speed;
        self.gather(GATHER_TRAVEL, deposit);
        let y0 = pose.y;
        let rate = qdot[1]; // dy/ds < 0 at s = 0
        for _ in 0..MAX_HALVINGS {
            let mut p1 = Pose {
                x: pose.x + s * qdot[0],
                y: pose.y + s * qdot[1],
                angle: pose.angle + s * qdot[2],
            };
            if !self.correct(frag, &mut p1, &binding, deposit)
                || travel(frag, pose, &p1) > GATHER_TRAVEL
            {
                s *= 0.5;
                continue;
            }
            // (b) the line search: enough decrease of the COM height (Armijo, 1/4 of the
            // first-order decrease), else the minimum of a parabola through y(0), y'(0), y(s).
            let dy = p1.y - y0;
            if dy > 0.25 * rate * s {
                let curv = dy - rate * s;
                let s_min = if curv > 0.0 {
                    -rate * s * s / (2.0 * curv)
                } else {
                    0.5 * s
                };
                s = s_min.clamp(0.1 * s, 0.5 * s);
                continue;
            }
            // (a) a new contact: the first touch of the lower bound along the move.
            let t = self.first_touch(frag, pose, &p1);
            if t < 1.0 {
                if t <= 0.0 {
                    return false;
                }
                // Shorten to just before the bound's first touch, where the true gap is
                // positive; the margin keeps the shortened move clear of the bound's
                // root despite the correction's nonlinearity, and the next move closes
                // the remaining gap (a millionth of this one's).
                s *= t * (1.0 - TOUCH_MARGIN);
                continue;
            }
            // Active contacts that did not bind may close at second order: keep them shut.
            place(frag, &p1, &mut self.trial);
            let mut closed = false;
            for c in &self.contacts {
                if binding.contains(c) {
                    continue;
                }
                let (x, y, r) = self.trial[c.disc];
                let g = match c.with {
                    None => y - r,
                    Some((j, xj, yj)) => {
                        let rj = deposit.discs()[j as usize].r;
                        ((x - xj).powi(2) + (y - yj).powi(2)).sqrt() - r - rj
                    }
                };
                if g < -CONTACT_TOL * 0.5 {
                    binding.push(*c);
                    closed = true;
                }
            }
            if closed {
                continue; // the same step again with that contact held shut
            }
            *pose = p1;
            return true;
        }
        false
    }

    /// The deposited discs (and the floor) that a disc of the fragment could reach by
    /// moving at most `travel` (periodic images included).
    fn gather(&mut self, travel: f64, deposit: &Deposit) {
        self.near.clear();
        let rmax = deposit.rmax();
        for (i, &(x, y, r)) in self.world.iter().enumerate() {
            let reach = r + rmax + travel;
            let near = &mut self.near;
            deposit.for_each_near(x, y, reach, |j, xj, d| {
                near.push(Near {
                    disc: i,
                    with: j,
                    x: xj,
                    y: d.y,
                    r: d.r,
                });
            });
            if y - r < travel {
                near.push(Near {
                    disc: i,
                    with: u32::MAX,
                    x,
                    y: 0.0,
                    r: 0.0,
                });
            }
        }
    }

    /// Smallest t in [0, 1] at which a lower bound on any non-contact pair's gap reaches 0
    /// along the straight move from `p0` to `p1` (COM and angle interpolated linearly);
    /// 1 or more when none does. The bound is g(t) ≥ g(0) + t ġ(0) − K t²/2, with
    /// K ≥ |g''| from the disc centre's acceleration (Δφ² |r_i|) and the turning of the
    /// line of centres (|ċ|² / |c − o|, with |c − o| ≥ r_i + r_j − tol while no overlap).
    fn first_touch(&mut self, frag: &Fragment, p0: &Pose, p1: &Pose) -> f64 {
        let (dx, dy, dphi) = (p1.x - p0.x, p1.y - p0.y, p1.angle - p0.angle);
        let (s, c) = p0.angle.sin_cos();
        let mut t_min = f64::INFINITY;
        for n in &self.near {
            // The same pair: the same disc and the same periodic image of the deposited
            // disc (a fragment as wide as the container may touch one image and approach
            // another).
            let is_contact = self.contacts.iter().any(|k| {
                k.disc == n.disc
                    && match k.with {
                        None => n.with == u32::MAX,
                        Some((j, xj, _)) => j == n.with && (xj - n.x).abs() < 0.5 * n.r,
                    }
            });
            if is_contact {
                continue;
            }
            let (bx, by, r) = frag.discs[n.disc];
            let (rx, ry) = (c * bx - s * by, s * bx + c * by);
            let (x, y) = (p0.x + rx, p0.y + ry);
            let g0 = gap_of(x, y, r, n);
            // Disc centre velocity along the move, and a bound on its speed.
            let (vx, vy) = (dx - dphi * ry, dy + dphi * rx);
            let arm = (bx * bx + by * by).sqrt();
            let speed = (dx * dx + dy * dy).sqrt() + dphi.abs() * arm;
            let (gdot, k) = if n.with == u32::MAX {
                (vy, dphi * dphi * arm)
            } else {
                let (ux, uy) = (x - n.x, y - n.y);
                let d = (ux * ux + uy * uy).sqrt().max(1e-300);
                let rho = (r + n.r - CONTACT_TOL).max(1e-300);
                (
                    (ux * vx + uy * vy) / d,
                    dphi * dphi * arm + speed * speed / rho,
                )
            };
            if g0 - speed > 0.0 {
                continue; // cannot reach it in this move
            }
            // First root of g0 + gdot t − k t²/2 = 0 in [0, 1].
            let t = if g0 <= 0.0 {
                0.0
            } else {
                // k t² − 2 ġ t − 2 g0 = 0: its positive root, in the form without
                // cancellation for either sign of ġ.
                let root = (gdot * gdot + 2.0 * k * g0).sqrt();
                if gdot <= 0.0 {
                    2.0 * g0 / (root - gdot)
                } else if k > 0.0 {
                    (gdot + root) / k
                } else {
                    f64::INFINITY
                }
            };
            if t < t_min {
                t_min = t;
            }
        }
        t_min
    }

    /// Bring the binding contacts back to zero gap at `pose` (Gauss–Newton, the smallest
    /// correction in the kinetic-energy metric). False if it does not converge.
    fn correct(
        &mut self,
        frag: &Fragment,
        pose: &mut Pose,
        binding: &[Contact],
        deposit: &Deposit,
    ) -> bool {
        if binding.is_empty() {
            return true;
        }
        for _ in 0..20 {
            place(frag, pose, &mut self.trial);
            let com = (pose.x, pose.y);
            let (m, inertia) = mass_and_inertia(&self.trial, com);
            let minv = [1.0 / m, 1.0 / m, 1.0 / inertia];
            let mut worst = 0.0f64;
            // Normal equations in pose space, regularised: (A^T A + ε M) δ = −A^T g.
            let mut h = [[0.0f64; 3]; 3];
            let mut rhs = [0.0f64; 3];
            for c in binding {
                let (x, y, r) = self.trial[c.disc];
                let (g, n) = match c.with {
                    None => (y - r, (0.0, 1.0)),
                    Some((j, xj, yj)) => {
                        let (ux, uy) = (x - xj, y - yj);
                        let d = (ux * ux + uy * uy).sqrt().max(1e-300);
                        let rj = deposit.discs()[j as usize].r;
                        (d - r - rj, (ux / d, uy / d))
                    }
                };
                worst = worst.max(g.abs());
                let (rx, ry) = (x - com.0, y - com.1);
                let a = [n.0, n.1, rx * n.1 - ry * n.0];
                // Scale rows by M^{-1/2} so the correction is smallest in the metric.
                let a = [
                    a[0] * minv[0].sqrt(),
                    a[1] * minv[1].sqrt(),
                    a[2] * minv[2].sqrt(),
                ];
                for p in 0..3 {
                    rhs[p] -= a[p] * g;
                    for q in 0..3 {
                        h[p][q] += a[p] * a[q];
                    }
                }
            }
            if worst <= CORRECTION_TOL {
                return true;
            }
            let eps = 1e-12 * (h[0][0] + h[1][1] + h[2][2]);
            for (p, row) in h.iter_mut().enumerate() {
                row[p] += eps;
            }
            let Some(z) = solve3(h, rhs) else {
                return false;
            };
            pose.x += z[0] * minv[0].sqrt();
            pose.y += z[1] * minv[1].sqrt();
            pose.angle += z[2] * minv[2].sqrt();
        }
        false
    }
}

/// The largest distance a disc of `frag` travels on the straight move from `p0` to `p1`.
fn travel(frag: &Fragment, p0: &Pose, p1: &Pose) -> f64 {
    let (dx, dy, dphi) = (p1.x - p0.x, p1.y - p0.y, p1.angle - p0.angle);
    let arm = frag
        .discs
        .iter()
        .map(|&(x, y, _)| (x * x + y * y).sqrt())
        .fold(0.0f64, f64::max);
    (dx * dx + dy * dy).sqrt() + dphi.abs() * arm
}

/// Solve a 3×3 system by Gaussian elimination with partial pivoting.
fn solve3(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> Option<[f64; 3]> {
    for col in 0..3 {
        let p = (col..3).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[p][col].abs() < 1e-300 {
            return None;
        }
        a.swap(col, p);
        b.swap(col, p);
        let (pivot_row, pivot_b) = (a[col], b[col]);
        for (row, br) in a.iter_mut().zip(b.iter_mut()).skip(col + 1) {
            let f = row[col] / pivot_row[col];
            for (x, p) in row.iter_mut().zip(pivot_row).skip(col) {
                *x -= f * p;
            }
            *br -= f * pivot_b;
        }
    }
    let mut x = [0.0; 3];
    for r in (0..3).rev() {
        let mut s = b[r];
        for k in r + 1..3 {
            s -= a[r][k] * x[k];
        }
        x[r] = s / a[r][r];
    }
    Some(x)
}
