//! `crumble rule-variants` (library entry `rule_variants::run`) on a tiny plan: it writes
//! the Markdown table, the per-run CSV and the SVG figure, and the α of each variant in the
//! table is the least-squares slope of ln h_∞ against ln l recomputed here from the CSV
//! (by hand: two meshes, so the slope is ln(h2/h1)/ln(l2/l1)), averaged over seeds.

use crumble::offlattice::rule_variants::{run, Plan, Variant};
use crumble::scene::Settling;

#[test]
fn rule_variants_writes_table_csv_and_figure_and_alpha_matches_the_csv() {
    let plan = Plan {
        discs: 1500,
        width: 60.0,
        meshes: vec![5.0, 10.0],
        seeds: vec![1, 2],
        generations: vec![4, 4],
        variants: vec![
            Variant::rule(Settling::Kinematic),
            Variant::rule(Settling::Rolling),
        ],
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sub").join("rv.md");
    run(&plan, &out, "test").unwrap();
    let md = std::fs::read_to_string(&out).unwrap();
    let csv = std::fs::read_to_string(out.with_extension("csv")).unwrap();
    let svg = std::fs::read_to_string(out.with_extension("svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<circle").count(), 8, "one point per run");
    let rows: Vec<Vec<String>> = csv
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|c| c.trim_matches('"').to_string())
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 8);
    for v in ["Kinematic", "Rolling"] {
        let h = |mesh: &str, seed: &str| -> f64 {
            rows.iter()
                .find(|r| r[0] == v && r[1] == mesh && r[2] == seed)
                .unwrap()[3]
                .parse()
                .unwrap()
        };
        let a: f64 = ["1", "2"]
            .iter()
            .map(|s| (h("10", s) / h("5", s)).ln() / 2f64.ln())
            .sum::<f64>()
            / 2.0;
        let line = md
            .lines()
            .find(|l| l.starts_with(&format!("| {v} |")))
            .unwrap_or_else(|| panic!("a row for {v}:\n{md}"));
        assert!(
            line.contains(&format!("| {a:.3} ±")),
            "α {a:.3} not in {line}"
        );
        // Kinematic methods are exact: no violations.
        assert!(rows.iter().filter(|r| r[0] == v).all(|r| r[13] == "0"));
    }
}
