//! The static-equilibrium check (`src/offlattice/checks/equilibrium.rs`) against hand-worked
//! force balances and a brute force over subsets of columns (Carathéodory), then on rest
//! states of the kinematic rule where the answer is known from physics alone.

use crumble::core::nnls::nnls;
use crumble::offlattice::checks::equilibrium::{
    balance_columns, balance_residual, in_equilibrium, supports_from_contacts, Support,
    EQUILIBRIUM_TOL, WEIGHT_BALANCE,
};
use crumble::offlattice::settle::{centre_of_mass, Rest};

fn balanced(com: (f64, f64), s: &[Support], mu: f64) -> bool {
    in_equilibrium(com, s, mu, EQUILIBRIUM_TOL)
}

/// A disc of radius 1 at the origin resting on contacts at angles `a` from straight down.
fn disc_on(angles: &[f64]) -> Vec<Support> {
    angles
        .iter()
        .map(|&a| {
            let n = (-a.sin(), a.cos()); // pushes the disc away from the contact point
            Support {
                point: (-n.0, -n.1),
                normal: n,
            }
        })
        .collect()
}

#[test]
fn disc_in_a_symmetric_v_is_balanced_without_friction() {
    // Contacts 40° either side of straight down: normal forces 1 / (2 cos 40°) each.
    let s = disc_on(&[40f64.to_radians(), -40f64.to_radians()]);
    assert!(balanced((0.0, 0.0), &s, 0.0));
    let cols = balance_columns((0.0, 0.0), &s, 0.0);
    let (f, res) = nnls(&cols, WEIGHT_BALANCE);
    let expect = 1.0 / (2.0 * 40f64.to_radians().cos());
    assert!(res < 1e-12);
    assert!(
        (f[0] - expect).abs() < 1e-12 && (f[1] - expect).abs() < 1e-12,
        "{f:?}"
    );
}

#[test]
fn disc_in_an_asymmetric_v_is_balanced_without_friction_when_the_vertical_is_between_the_normals() {
    // 10° and −60°: the vertical lies between the normals, all lines through the centre.
    assert!(balanced(
        (0.0, 0.0),
        &disc_on(&[10f64.to_radians(), -60f64.to_radians()]),
        0.0
    ));
    // Both contacts on one side (10° and 50°): a frictionless disc slides off.
    assert!(!balanced(
        (0.0, 0.0),
        &disc_on(&[10f64.to_radians(), 50f64.to_radians()]),
        0.0
    ));
}

#[test]
fn disc_on_one_inclined_contact_rolls_at_any_friction() {
    // Friction at the contact has a torque about the centre: a disc on an incline rolls.
    let s = disc_on(&[20f64.to_radians()]);
    for mu in [0.0, 0.5, 1.0, 10.0] {
        assert!(!balanced((0.0, 0.0), &s, mu), "mu {mu}");
    }
    // Straight down: balanced by the normal force alone.
    assert!(balanced((0.0, 0.0), &disc_on(&[0.0]), 0.0));
}

#[test]
fn block_on_an_incline_is_balanced_iff_mu_at_least_tan_angle() {
    // Two contacts on a plane inclined by θ (normals both at θ from the vertical), the
    // COM above the segment between them: the block of the textbook.
    let theta = 25f64.to_radians();
    let n = (-theta.sin(), theta.cos());
    let t = (theta.cos(), theta.sin()); // along the plane, uphill to the right
    let p = |u: f64| (u * t.0, u * t.1);
    let s = [
        Support {
            point: p(-1.0),
            normal: n,
        },
        Support {
            point: p(1.0),
            normal: n,
        },
    ];
    let com = (n.0 * 0.5, n.1 * 0.5); // half a unit above the middle of the segment
    assert!(!balanced(com, &s, 0.0));
    assert!(!balanced(com, &s, theta.tan() - 1e-3));
    assert!(balanced(com, &s, theta.tan() + 1e-3));
    assert!(balanced(com, &s, 0.5));
}

#[test]
fn com_outside_the_supports_is_never_balanced() {
    // Two floor contacts at x = 0 and x = 1, the COM at x = 2, one unit up.
    let s = [
        Support {
            point: (0.0, 0.0),
            normal: (0.0, 1.0),
        },
        Support {
            point: (1.0, 0.0),
            normal: (0.0, 1.0),
        },
    ];
    for mu in [0.0, 0.5, 2.0, 100.0] {
        assert!(!balanced((2.0, 1.0), &s, mu), "mu {mu}");
    }
    // Inside: balanced without friction.
    assert!(balanced((0.3, 1.0), &s, 0.0));
}

#[test]
fn beam_under_a_hook_is_balanced_by_normal_forces() {
    // A beam of five unit discs along y = 0, x = 0, 2, .., 8 (COM at x = 4); a hook presses
    // its left end down at (0, 1); a support pushes up at (2, -1). By hand: N_hook = 1,
    // N_support = 2 (moments about the COM: 2 N_s = 4 N_h; forces: N_s - N_h = 1).
    let s = [
        Support {
            point: (0.0, 1.0),
            normal: (0.0, -1.0),
        },
        Support {
            point: (2.0, -1.0),
            normal: (0.0, 1.0),
        },
    ];
    let cols = balance_columns((4.0, 0.0), &s, 0.0);
    let (f, res) = nnls(&cols, WEIGHT_BALANCE);
    assert!(res < 1e-12, "{res}");
    assert!(
        (f[0] - 1.0).abs() < 1e-12 && (f[1] - 2.0).abs() < 1e-12,
        "{f:?}"
    );
    // Without the hook the beam tips over its support.
    assert!(!balanced((4.0, 0.0), &s[1..], 0.0));
    assert!(!balanced((4.0, 0.0), &s[1..], 0.5));
    // A hook pressing along a tilted normal: unbalanced without friction, balanced with.
    let tilted = [
        Support {
            point: (0.0, 1.0),
            normal: (0.2f64.sin(), -(0.2f64.cos())),
        },
        s[1],
    ];
    assert!(!balanced((4.0, 0.0), &tilted, 0.0));
    assert!(balanced((4.0, 0.0), &tilted, 0.5));
}

/// Is b a non-negative combination of some ≤ 3 columns (exactly solved subsets)? The
/// brute force of Carathéodory's theorem in R³, independent of the active-set algorithm.
fn brute_feasible(cols: &[[f64; 3]], b: [f64; 3], tol: f64) -> bool {
    let n = cols.len();
    let res = |x: &[(usize, f64)]| {
        let mut r = b;
        for &(i, xi) in x {
            for k in 0..3 {
                r[k] -= cols[i][k] * xi;
            }
        }
        (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt()
    };
    if res(&[]) <= tol {
        return true;
    }
    let solve3 = |a: [[f64; 3]; 3], b: [f64; 3]| -> Option<[f64; 3]> {
        // Cramer's rule on columns a[0], a[1], a[2].
        let det = |c0: [f64; 3], c1: [f64; 3], c2: [f64; 3]| {
            c0[0] * (c1[1] * c2[2] - c1[2] * c2[1]) - c1[0] * (c0[1] * c2[2] - c0[2] * c2[1])
                + c2[0] * (c0[1] * c1[2] - c0[2] * c1[1])
        };
        let d = det(a[0], a[1], a[2]);
        if d.abs() < 1e-12 {
            return None;
        }
        Some([
            det(b, a[1], a[2]) / d,
            det(a[0], b, a[2]) / d,
            det(a[0], a[1], b) / d,
        ])
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    for i in 0..n {
        let t = dot(cols[i], b) / dot(cols[i], cols[i]);
        if t >= 0.0 && res(&[(i, t)]) <= tol {
            return true;
        }
        for j in i + 1..n {
            // Least squares on two columns.
            let (aa, ab, bb) = (
                dot(cols[i], cols[i]),
                dot(cols[i], cols[j]),
                dot(cols[j], cols[j]),
            );
            let (ca, cb) = (dot(cols[i], b), dot(cols[j], b));
            let det = aa * bb - ab * ab;
            if det.abs() > 1e-12 {
                let x = (bb * ca - ab * cb) / det;
                let y = (aa * cb - ab * ca) / det;
                if x >= 0.0 && y >= 0.0 && res(&[(i, x), (j, y)]) <= tol {
                    return true;
                }
            }
            for k in j + 1..n {
                if let Some(x) = solve3([cols[i], cols[j], cols[k]], b) {
                    if x.iter().all(|&v| v >= 0.0) {
                        return true;
                    }
                }
            }
        }
    }
    false
}

#[test]
fn nnls_agrees_with_a_brute_force_over_column_subsets() {
    let mut rng = crumble::core::rng::Rng::new(77, 0);
    let mut agree = 0;
    let (mut yes, mut no) = (0, 0);
    for case in 0..3000 {
        // A random body: 1-5 contacts around a COM, normals mostly upward.
        let k = 1 + rng.below(5) as usize;
        let s: Vec<Support> = (0..k)
            .map(|_| {
                let a = (rng.uniform() - 0.5) * 3.5; // up to ±100° from the vertical
                let normal = (a.sin(), a.cos());
                let point = ((rng.uniform() - 0.5) * 4.0, (rng.uniform() - 0.5) * 4.0);
                Support { point, normal }
            })
            .collect();
        let com = ((rng.uniform() - 0.5) * 2.0, (rng.uniform() - 0.5) * 2.0);
        let mu = [0.0, 0.3, 0.5, 1.0][case % 4];
        let cols = balance_columns(com, &s, mu);
        let brute = brute_feasible(&cols, WEIGHT_BALANCE, 1e-9);
        let ours = balance_residual(com, &s, mu) <= 1e-9;
        // Borderline cases (residual between 1e-9 and 1e-7) may differ by rounding.
        let near = (balance_residual(com, &s, mu) - 1e-9).abs() < 1e-7;
        assert!(
            brute == ours || near,
            "case {case}: brute {brute}, nnls {ours}, mu {mu}, com {com:?}, {s:?}"
        );
        agree += (brute == ours) as u32;
        if brute {
            yes += 1
        } else {
            no += 1
        }
    }
    // Both answers occur often enough for the comparison to mean something.
    assert!(yes > 200 && no > 200, "yes {yes} no {no}");
    assert!(agree >= 2990, "{agree}");
}

#[test]
fn single_discs_in_a_pocket_of_the_kinematic_rule_are_frictionless_equilibria() {
    // A single disc that the rule calls stable with contacts on both sides of its centre
    // rests in a pocket: every normal passes through its centre (its COM), and the
    // vertical lies between them, so it is balanced without friction. Independent of the
    // rule: the force balance only sees the geometry.
    use crumble::offlattice::model::deposit::Deposit;
    use crumble::offlattice::settle::kinematic::Settler;
    use crumble::offlattice::settle::{settle_into, Fragment, Release, SettlingMethod};
    let mut rng = crumble::core::rng::Rng::new(5, 0);
    let mut dep = Deposit::new(40.0, 1.2);
    let mut settler = Settler::new(10_000);
    let mut checked = 0;
    for _ in 0..600 {
        let r = 0.9 + 0.2 * rng.uniform();
        let frag = Fragment {
            discs: vec![(0.0, 0.0, r)],
        };
        let x = rng.uniform() * 40.0;
        let out = settle_into(&mut settler, &frag, Release { x, angle: 0.0 }, &mut dep);
        let world = settler.world();
        let contacts = settler.contacts();
        let cx = world[0].0;
        let left = contacts.iter().any(|c| c.x < cx - 1e-6);
        let right = contacts.iter().any(|c| c.x > cx + 1e-6);
        let sup = supports_from_contacts(world, contacts);
        let com = centre_of_mass(world);
        if out.rest == Rest::Stable && left && right {
            assert!(balanced(com, &sup, 0.0), "{world:?} {contacts:?}");
            checked += 1;
        }
    }
    assert!(checked > 300, "{checked}");
}
