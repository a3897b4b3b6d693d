//! Each settling method checks its own outcome and `generations.csv` reports the count
//! (`violations`), never hides it. The check is compared here with a brute-force count over
//! every fragment (each settled disc against every disc settled before it, nearest periodic
//! image, and the floor), on a method that does produce overlaps:
//! `KinematicParryNonlinearPivot`, whose rotational cast misses contacts
//! (results/kinematic_parry.md); and it is zero for the two kinematic methods.

use crate::support;

use crumble::core::tolerances::CONTACT_TOL;
use crumble::run::observables::offlattice::COLUMNS as GENERATION_COLUMNS;

fn brute_violations(
    world: &[(f64, f64, f64)],
    before: &[crumble::offlattice::model::deposit::Disc],
    w: f64,
) -> u64 {
    let mut n = 0;
    for &(x, y, r) in world {
        n += (y - r < -CONTACT_TOL) as u64;
        for d in before {
            let dx = support::periodic_dx(x, d.x, w);
            n += ((dx * dx + (y - d.y).powi(2)).sqrt() < r + d.r - CONTACT_TOL) as u64;
        }
    }
    n
}

#[test]
fn violations_column_is_the_brute_force_count() {
    assert!(GENERATION_COLUMNS.contains(&"violations"));
    for (settling, expect_some) in [
        ("KinematicParryNonlinearPivot", true),
        ("Kinematic", false),
        ("KinematicParry", false),
    ] {
        let scene = support::offlattice(&format!(
            "discs: 800, width: 40.0, mesh: 10.0, generations: 2, seed: 3, settling: {settling}"
        ));
        let mut sim = support::simulation(&scene);
        let mut total = 0;
        for g in 1..=scene.generations {
            let mut brute = 0;
            let (st, _) = sim.generation_observed(g, &mut |s| {
                let n = s.deposit.len() - s.fragment.len();
                brute += brute_violations(s.world, &s.deposit.discs()[..n], scene.width);
            });
            assert_eq!(st.rests.violations, brute, "{settling}, generation {g}");
            total += brute;
        }
        eprintln!("{settling}: {total} violations");
        assert_eq!(total > 0, expect_some, "{settling}: {total} violations");
    }
}
