//! A disc whose radius is below what f64 coordinates in a container of the scene's width
//! can resolve (`min_radius(width)` = width · 2^20 · ε) is refused, naming the field (the
//! disc, and the file it is in) and the allowed range, by `check` as by `run`: a disc of
//! radius 1e-300 in a packing 60 wide passed `crumble check`, then `run` spun for minutes
//! in the fall. Just above the floor, the same packing is accepted.

use crate::support::*;
use crumble::core::tolerances::{min_radius, MIN_RADIUS_ULPS_OF_WIDTH};

fn packing(tiny: f64) -> String {
    let mut s = String::from("x,y,r\n");
    for i in 0..30 {
        s.push_str(&format!("{},1,1\n", 1 + 2 * i));
    }
    s.push_str(&format!("30.5,5,{tiny:e}\n"));
    s
}

const SCENE: &str = "OffLattice(width: 60.0, mesh: 10.0, generations: 1, initial: File(\"p.csv\"))";

#[test]
fn the_floor_is_2_to_the_20_ulps_of_the_width() {
    assert_eq!(MIN_RADIUS_ULPS_OF_WIDTH, 1048576.0);
    assert_eq!(min_radius(60.0), 60.0 * 1048576.0 * f64::EPSILON);
    assert!((min_radius(60.0) - 1.3969838619232178e-8).abs() < 1e-22);
}

#[test]
fn a_packing_disc_of_radius_1e_minus_300_is_refused_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "p.csv", &packing(1e-300));
    write(dir.path(), "s.ron", SCENE);
    let want = "scene field `initial[30].r (of ";
    let range = "p.csv)` = 1e-300 is out of range: allowed > 1.3969838619232178e-8 (mean radii: 2^20 ulps of the container width 60;";
    for args in [
        &["check", "s.ron"][..],
        &["run", "s.ron", "--out", "out", "--quiet"],
    ] {
        let o = run(args, dir.path());
        assert_named_error(&o, want);
        assert_named_error(&o, range);
    }
    assert!(!dir.path().join("out").exists());
}

#[test]
fn a_disc_just_above_the_floor_is_accepted() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "p.csv", &packing(2.0 * min_radius(60.0)));
    write(dir.path(), "s.ron", SCENE);
    let o = run(&["check", "s.ron"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn a_listed_disc_or_a_distribution_below_the_floor_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "s.ron",
        "OffLattice(discs: 50, width: 60.0, mesh: 10.0, generations: 1)",
    );
    let o = run(
        &[
            "check",
            "s.ron",
            "--set",
            "radius=Uniform(min: 1e-300, max: 2.0)",
        ],
        dir.path(),
    );
    assert_named_error(
        &o,
        "scene field `radius.min` = 1e-300 is out of range: allowed > 1.3969838619232178e-8",
    );
    let o = run(
        &[
            "check",
            "s.ron",
            "--set",
            "discs=2",
            "--set",
            "initial=Discs([(5.0, 1.0, 1.0), (30.0, 1e-20, 1e-20)])",
        ],
        dir.path(),
    );
    assert_named_error(
        &o,
        "scene field `initial[1].r` = 1e-20 is out of range: allowed > 1.3969838619232178e-8",
    );
}
