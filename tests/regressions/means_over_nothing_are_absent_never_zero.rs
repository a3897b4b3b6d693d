//! A mean over nothing is absent (null, with the reason beside it) or NaN, never 0 or
//! −0.0: a given packing run for 0 generations has no fragments, so `summary.json` has
//! no mean fragment mass (it said 0.0), and the time of its no generations is 0, not
//! −0.0 (std's f64 sum of nothing).

use crate::support::*;

#[test]
fn a_given_packing_with_no_cycle_has_no_mean_fragment_mass_and_no_negative_zero() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("x,y,r\n");
    for i in 0..10 {
        csv.push_str(&format!("{},1,1\n", 1 + 2 * i));
    }
    write(dir.path(), "p.csv", &csv);
    write(
        dir.path(),
        "s.ron",
        "OffLattice(width: 20.0, mesh: 10.0, generations: 0, initial: File(\"p.csv\"))",
    );
    let o = run(&["run", "s.ron", "--out", "out", "--quiet"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["final"]["fragments"], 0);
    assert!(v["final"]["mean_fragment_mass"].is_null(), "{text}");
    assert_eq!(
        v["final"]["mean_fragment_mass_absent"],
        "no fragments: the packing was given and no cycle has cut it yet"
    );
    assert_no_negative_zero(&v, &text);
    let t = &v["timing"]["generation_seconds"];
    assert_eq!(t.as_f64().map(f64::to_bits), Some(0.0f64.to_bits()), "{t}");
    // generations.csv's row 0: no fragments, so no mean fragment mass (NaN, not 0).
    let rows = std::fs::read_to_string(dir.path().join("out/generations.csv")).unwrap();
    let header: Vec<&str> = rows.lines().next().unwrap().split(',').collect();
    let row0: Vec<&str> = rows.lines().nth(1).unwrap().split(',').collect();
    let col = |name: &str| row0[header.iter().position(|c| *c == name).unwrap()];
    assert_eq!(
        (col("fragments"), col("mean_fragment_mass")),
        ("0", "NaN"),
        "{rows}"
    );
}

#[test]
fn a_sedimented_packing_keeps_its_mean_fragment_mass() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "s.ron",
        "OffLattice(discs: 30, width: 20.0, mesh: 10.0, generations: 0)",
    );
    let o = run(&["run", "s.ron", "--out", "out", "--quiet"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap(),
    )
    .unwrap();
    // Generation 0 of a sedimentation: every disc its own fragment.
    assert_eq!(v["final"]["mean_fragment_mass"], 1.0);
    assert!(v["final"].get("mean_fragment_mass_absent").is_none());
}

/// No number of the JSON is −0.0.
fn assert_no_negative_zero(v: &serde_json::Value, text: &str) {
    match v {
        serde_json::Value::Number(n) => {
            let x = n.as_f64().unwrap();
            assert!(!(x == 0.0 && x.is_sign_negative()), "-0.0 in {text}");
        }
        serde_json::Value::Array(a) => a.iter().for_each(|x| assert_no_negative_zero(x, text)),
        serde_json::Value::Object(o) => o.values().for_each(|x| assert_no_negative_zero(x, text)),
        _ => {}
    }
}
