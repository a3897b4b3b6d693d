//! Lengths are in mean radii, so a mean radius outside 0.5 ..= 2
//! (`scene::MEAN_RADIUS_RANGE`) is refused, naming the field; given discs (list or file)
//! are held to the same range. At the edge of the range (Fixed(0.5)) the figures are right:
//! a monolayer of touching discs on the floor has height 2r = 1.
//!
//! Pins: `radius: Fixed(0.001)` ran and reported height 0 and solid fraction 0 (the surface
//! is sampled on columns 1 mean radius wide, between which such discs slip).

use crumble::scene::Scene;

#[test]
fn too_small_radius_is_a_named_error() {
    for r in ["0.001", "0.49", "2.5"] {
        let e = Scene::from_ron(&format!(
            "OffLattice(discs: 10, radius: Fixed({r}), width: 20.0, mesh: 10.0, generations: 1)"
        ))
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("`radius`") && e.contains("0.5 ..= 2"),
            "{r}: {e}"
        );
    }
    let e = Scene::from_ron(
        "OffLattice(width: 20.0, mesh: 10.0, generations: 1, initial: Discs([(5.0, 0.01, 0.01)]))",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("mean radius of the given discs"), "{e}");
}

#[test]
fn smallest_allowed_radius_gives_the_right_height() {
    // 40 discs of radius 0.5 side by side on the floor of a container 40 wide: the mean
    // surface height is the discs' top, 1 (up to the gaps between them at column centres:
    // columns are 1 wide and centred on the discs, so every column sees a disc's top).
    let discs: Vec<String> = (0..40).map(|i| format!("({}.5, 0.5, 0.5)", i)).collect();
    let s = Scene::from_ron(&format!(
        "OffLattice(width: 40.0, mesh: 10.0, generations: 0, initial: Discs([{}]))",
        discs.join(", ")
    ))
    .unwrap();
    let Scene::OffLattice(o) = s else { panic!() };
    let mut progress = crumble::io::output::Progress::new("t", 0, "discs", true);
    let (_, stats) = crumble::offlattice::cycles::Simulation::new(&o, &mut progress).unwrap();
    assert!(
        (stats.height_mean_surface - 1.0).abs() < 1e-12,
        "{}",
        stats.height_mean_surface
    );
    // Solid fraction of the bulk slab [0.25, 0.75] of a row of touching discs: the area of
    // each disc between those heights over its width 1, by the closed form of a circular
    // segment: 2 * ∫_{-1/4}^{1/4} sqrt(1/4 - t²) dt.
    let seg = |t: f64| t * (0.25 - t * t).sqrt() + 0.25 * (2.0 * t).asin();
    let want = (seg(0.25) - seg(-0.25)) / 0.5;
    assert!(
        (stats.solid_fraction_bulk - want).abs() < 1e-9,
        "{} vs {want}",
        stats.solid_fraction_bulk
    );
}
