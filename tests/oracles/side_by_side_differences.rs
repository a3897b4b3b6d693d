//! `crumble side-by-side`: two analyses in one table, each quantity's difference in units
//! of the combined standard errors, checked on two hand-written analysis.json files
//! whose differences are worked out by hand.

use crumble::studies::reproduce::side_by_side::side_by_side;

fn analysis(alpha: f64, se: f64, sys: f64) -> String {
    serde_json::json!({
        "command": "hand-written",
        "lattice": {
            "system": "a lattice",
            "quantities": {
                "nu_exponent": {
                    "value": alpha, "se": se, "sys": sys, "paper": -0.387, "paper_se": 0.005,
                    "what": "ν exponent", "fit_range": "l = 16..128"
                }
            },
            "per_mesh": [
                {"mesh": 16.0, "n0": {"value": 10.0, "se": 0.5}},
                {"mesh": 32.0, "n0": {"value": 12.0, "se": 0.25}}
            ]
        }
    })
    .to_string()
}

#[test]
fn each_quantity_is_put_beside_its_other_reading_with_the_hand_computed_difference() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.json"), dir.path().join("b.json"));
    std::fs::write(&a, analysis(-0.40, 0.003, 0.0)).unwrap();
    std::fs::write(&b, analysis(-0.35, 0.004, 0.012)).unwrap();
    let md = side_by_side(
        &a,
        &b,
        ("fixed", "random"),
        "crumble side-by-side a b",
        None,
    )
    .unwrap();
    let row = md
        .lines()
        .find(|l| l.contains("`nu_exponent`"))
        .unwrap_or_else(|| panic!("no row: {md}"));
    // Δ = −0.35 − (−0.40) = 0.05; stat √(0.003² + 0.004²) = 0.005: Δ/stat = +10.0;
    // σ = √(0.003² + 0.004² + 0.012²) = 0.013: Δ/σ = +3.8.
    assert!(row.contains("0.0500 ± 0.0050"), "{row}");
    assert!(row.contains("| +10.0 | +3.8 |"), "{row}");
    assert!(
        row.contains("-0.4000 ± 0.0030") && row.contains("-0.3500 ± 0.0040"),
        "{row}"
    );
    // The per-mesh relaxation times, matched by mesh.
    assert!(md.contains("| 16 | 10.00 ± 0.50 | 10.00 ± 0.50 |"), "{md}");
    // Two files that share no model are refused, naming both.
    let c = dir.path().join("c.json");
    std::fs::write(&c, r#"{"offlattice": {"quantities": {}}}"#).unwrap();
    let e = side_by_side(&a, &c, ("x", "y"), "cmd", None).unwrap_err();
    assert!(e.contains("no model analysed in both"), "{e}");
}
