//! Sweep meshes closer than a relative 1e-6 are one mesh: the sweep file's validation
//! refuses them as repeats, naming both values; meshes a relative 1e-5 apart are two.
//!
//! Pins: sweep meshes closer than a relative 1e-6 (`[5.0, 5.0000000001]`) were accepted as
//! different and analysed to α = 0.0.

use crumble::studies::reproduce::sweep::SweepFile;

fn sweep(meshes: &str) -> String {
    format!("Sweep(base: OffLattice(discs: 20, width: 20.0, mesh: 10.0, generations: 1), meshes: {meshes}, seeds: Count(1), generations: Fixed(2))")
}

#[test]
fn meshes_within_1e_6_are_one_mesh_twice() {
    let e = SweepFile::from_ron(&sweep("[5.0, 10.0, 5.0000000001]"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("meshes[2]") && e.contains("meshes[0] = 5 and meshes[2] = 5.0000000001"),
        "{e}"
    );
    // A relative 1e-5 apart they are two meshes (this one is then refused for the width,
    // 20, not being a multiple of it, which is another check).
    let e = SweepFile::from_ron(&sweep("[5.0, 5.00005]"))
        .unwrap_err()
        .to_string();
    assert!(
        !e.contains("repeats") && e.contains("whole multiple of mesh"),
        "{e}"
    );
    assert!(SweepFile::from_ron(&sweep("[5.0, 10.0]")).is_ok());
}
