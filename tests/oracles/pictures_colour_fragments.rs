//! The snapshot pictures colour fragments (as the paper's Fig. 1 and Fig. 6
//! show the packing with its fragments coloured and the mesh drawn), against hand-worked
//! cases:
//! - a lattice generation of two fragments deposited at chosen columns: every pixel of the
//!   picture (one pixel per site) worked out by hand, the fragments' colours where they
//!   landed, the mesh's grey on empty pixels of the cell boundaries, white elsewhere;
//! - generation 0 of the lattice drawn by its own cut: three fragments, two in one cell;
//! - the off-lattice cut's fragment of each disc (what the generation-0 picture is
//!   coloured by), on five discs in two mesh cells, worked out by hand.

use crumble::core::tolerances::CONTACT_TOL;
use crumble::io::output::{fragment_colour, MESH_GREY};
use crumble::lattice::bits::Lattice;
use crumble::lattice::deposit::{generation, generation_placed};
use crumble::lattice::io::{picture_cut, picture_deposited};
use crumble::offlattice::model::deposit::Deposit;
use crumble::offlattice::model::fragments::cut;

const WHITE: [u8; 3] = [255; 3];

fn lattice(width: u32, rows: u32, sites: &[(u32, u32)]) -> Lattice {
    let mut l = Lattice::new(width, rows);
    for &(x, y) in sites {
        l.set(x, y);
    }
    l
}

#[test]
fn lattice_generation_colours_each_fragment_where_it_landed() {
    // W = 8, mesh 4. A horizontal domino in cell 0 and a single site in cell 1: the cut
    // gives fragment 0 = the domino, fragment 1 = the single site (cells left to right).
    let old = lattice(8, 1, &[(0, 0), (1, 0), (5, 0)]);
    // Both dropped with their leftmost column at column 6: the domino lands on the floor
    // on columns 6 and 7 (row 0), the single site on top of it at (6, 1).
    let (placed, _) = generation_placed(&old, 4, &mut |_| 6);
    assert_eq!(placed.placements.as_deref(), Some(&[(6, 0), (6, 1)][..]));
    let (plain, _) = generation(&old, 4, &mut |_| 6);
    assert_eq!(placed.lattice, plain.lattice, "recording changes nothing");
    assert_eq!(plain.lattice, lattice(8, 2, &[(6, 0), (7, 0), (6, 1)]));
    let pic = picture_deposited(
        &placed.lattice,
        &old,
        4,
        4,
        placed.placements.as_ref().unwrap(),
    );
    assert_eq!((pic.width, pic.height), (8, 2));
    let (c0, c1) = (fragment_colour(0), fragment_colour(1));
    assert_ne!(c0, c1);
    // Rows from the top: row 1 of the lattice, then row 0. Mesh: columns 0 and 4, the
    // rows 0 (the floor row); drawn only on empty pixels.
    let g = MESH_GREY;
    let want = [
        [g, WHITE, WHITE, WHITE, g, WHITE, c1, WHITE],
        [g, g, g, g, g, g, c0, c0],
    ];
    for (y, row) in want.iter().enumerate() {
        for (x, &c) in row.iter().enumerate() {
            assert_eq!(pic.get(x as u32, y as u32), Some(c), "pixel ({x}, {y})");
        }
    }
}

#[test]
fn lattice_generation_zero_is_coloured_by_its_own_cut() {
    // Cell 0 holds the domino (0..=1, 0) and the single site (3, 0), two fragments; the
    // domino (4..=5, 0) touches (3, 0) but lies in cell 1: a third fragment.
    let l = lattice(8, 1, &[(0, 0), (1, 0), (3, 0), (4, 0), (5, 0)]);
    let pic = picture_cut(&l, 4);
    let (c0, c1, c2, g) = (
        fragment_colour(0),
        fragment_colour(1),
        fragment_colour(2),
        MESH_GREY,
    );
    let want = [c0, c0, g, c1, c2, c2, g, g];
    for (x, &c) in want.iter().enumerate() {
        assert_eq!(pic.get(x as u32, 0), Some(c), "pixel {x}");
    }
}

#[test]
fn offlattice_cut_names_each_discs_fragment() {
    // Mesh 10: A (5, 1) and B (7, 1) touch in cell 0; in cell 1, E (11, 1) is alone and
    // C (15, 1), D (17, 1) touch. Fragments: cell 0 first, then in cell 1 by lowest,
    // then leftmost disc: {A, B} = 0, {E} = 1, {C, D} = 2. Deposit order A, B, C, D, E.
    let mut d = Deposit::with_capacity(40.0, 1.0, 5);
    for x in [5.0, 7.0, 15.0, 17.0, 11.0] {
        d.insert(x, 1.0, 1.0);
    }
    let c = cut(&d, 10.0, CONTACT_TOL);
    assert_eq!(c.fragment_of, vec![0, 0, 2, 2, 1]);
    assert_eq!(c.fragments.len(), 3);
    // Each disc is in the list of the fragment it is said to be in.
    for (disc, &f) in d.discs().iter().zip(&c.fragment_of) {
        assert!(c.fragments[f as usize].contains(&(disc.x, disc.y, disc.r)));
    }
}

#[test]
fn lattice_picture_of_an_offset_mesh_colours_its_cut_and_draws_its_lines() {
    // W = 8, mesh 4 offset by (2, 1): cell columns [2, 6) and [6, 8) ∪ [0, 2) (wrapping),
    // cell rows [−3, 1) and [1, 5). Bottom row of cells: (3, 0) alone in the first cell
    // (fragment 0), (7, 0) and (0, 0) joined across the periodic side in the second
    // (fragment 1); next row: (4, 1) (fragment 2). Lines: columns 2 and 6, row 1.
    let l = lattice(8, 2, &[(7, 0), (0, 0), (3, 0), (4, 1)]);
    let mesh = crumble::lattice::fragments::CellMesh {
        size: 4,
        x0: 2,
        y0: 1,
    };
    let pic = picture_cut(&l, mesh);
    let (c0, c1, c2, g) = (
        fragment_colour(0),
        fragment_colour(1),
        fragment_colour(2),
        MESH_GREY,
    );
    let want = [
        [g, g, g, g, c2, g, g, g],
        [c1, WHITE, g, c0, WHITE, WHITE, g, c1],
    ];
    for (y, row) in want.iter().enumerate() {
        for (x, &c) in row.iter().enumerate() {
            assert_eq!(pic.get(x as u32, y as u32), Some(c), "pixel ({x}, {y})");
        }
    }
}
