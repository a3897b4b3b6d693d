//! `crumble structure --contact-tol` is a finite number in (0, 0.5] mean radii, refused
//! otherwise with the flag and the range named, exit 1, before anything is read.
//!
//! Pins: `crumble structure --contact-tol` took NaN, -1 and 1e300 (NaN counted no contact,
//! 1e300 panicked).

use crate::support::*;

#[test]
fn contact_tol_out_of_range_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    for tol in ["NaN", "-1", "0", "1e300", "inf"] {
        let flag = format!("--contact-tol={tol}");
        let o = run(&["structure", "nowhere", &flag], dir.path());
        assert_named_error(&o, "--contact-tol: ");
        assert_named_error(&o, "allowed a finite number in (0, 0.5] (mean radii)");
    }
}
