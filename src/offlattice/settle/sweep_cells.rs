//! A large fragment's discs grouped by the grid cell their centre lies in, each group
//! bounded by one circle about its centre, so that a sweep can pass over a whole group
//! whose swept region lies above every deposited disc with one test of the deposit's column
//! tops, instead of one search per disc. Most of a large fragment is far above the deposit
//! at any moment of its settling: only its lower edge and the side that turns down can meet
//! anything.
//!
//! The grouping only decides which discs are searched, never what a search finds: a group
//! is passed over only when every one of its discs' own searches would have found no
//! deposited disc at all (`Deposit::is_clear_from`), so a search returns the same bits with
//! or without it (tested against brute force in
//! `tests/oracles/offlattice_pivot_sweep_brute_force.rs`).

/// Fragments of at least this many discs are searched group by group. A group of a cell
/// of [`CELL_SIDE`] holds about 30 discs of a loose packing, so below a few groups nothing
/// is passed over; between 64 and a few hundred discs the gain is below the run-to-run
/// noise of wall times here (±10 %), at l = 160 the cycles run 2.5× faster
/// (results/grouped_searches/). The threshold sets only the cost, never the result.
pub const CELL_DISCS: usize = 64;

/// Side (mean radii) of the grid cells: a group's bounding circle widens every box its
/// test covers by about 0.7 × this, so smaller cells are passed over more often, but each
/// test then covers fewer discs. At l = 160 (2×10^5 discs, one thread) the cycles took
/// 1.46 s at side 3, 1.10 at 6 and 0.97–1.02 from 10 to 24 (each turn grouping anew).
/// Any positive value gives the same contacts.
pub const CELL_SIDE: f64 = 16.0;

/// One group: an anchor disc, the radius about its centre that reaches every member
/// disc's edge, and the members' range in [`Groups::members`]. Both are rigid: they hold
/// at every pose of the fragment, so a fragment's groups are made once per settling.
#[derive(Clone, Copy, Debug)]
pub struct Group {
    /// The member whose centre is the group's centre.
    pub anchor: usize,
    /// The largest distance from the anchor's centre to a point of a member disc
    /// (infinite if a member is not finite: such a group is never passed over).
    pub reach: f64,
    pub start: usize,
    pub end: usize,
}

/// A fragment's discs (indices into its discs), listed group by group, and the groups.
#[derive(Clone, Debug, Default)]
pub struct Groups {
    pub members: Vec<usize>,
    pub groups: Vec<Group>,
}

impl Groups {
    /// The groups of the discs `world` on a grid of cells of side `side`.
    pub fn of(world: &[(f64, f64, f64)], side: f64) -> Groups {
        let key = |v: f64| (v / side).floor() as i64; // NaN: 0; its group is unbounded
        let order = by_cell(world.iter().map(|&(x, y, _)| (key(x), key(y))).collect());
        let members: Vec<usize> = order.iter().map(|&(_, _, k)| k).collect();
        let mut groups = Vec::new();
        let mut start = 0;
        while start < order.len() {
            let cell = (order[start].0, order[start].1);
            let mut end = start;
            while end < order.len() && (order[end].0, order[end].1) == cell {
                end += 1;
            }
            groups.push(bound(world, &members[start..end], start, end));
            start = end;
        }
        Groups { members, groups }
    }

    /// The groups of a fragment's discs (in its body frame: the groups are rigid, so any
    /// frame serves) if it has at least [`CELL_DISCS`], else none.
    pub fn of_fragment(frag: &crate::offlattice::settle::Fragment) -> Option<Groups> {
        (frag.discs.len() >= CELL_DISCS).then(|| Groups::of(&frag.discs, CELL_SIDE))
    }

    /// The centre (x, y) of group `g` at the pose whose disc positions are `world`.
    #[inline]
    pub fn centre(g: &Group, world: &[(f64, f64, f64)]) -> (f64, f64) {
        let (x, y, _) = world[g.anchor];
        (x, y)
    }
}

/// The discs' indices k with their cells `keys[k]`, ordered by (cell x, cell y, k): a
/// counting sort over the cells of the keys' bounding box, or a comparison sort when that
/// box holds far more cells than there are discs (a fragment spread thin, or a broken
/// position far from the rest).
fn by_cell(keys: Vec<(i64, i64)>) -> Vec<(i64, i64, usize)> {
    let n = keys.len();
    let (mut x0, mut x1, mut y0, mut y1) = (i64::MAX, i64::MIN, i64::MAX, i64::MIN);
    for &(kx, ky) in &keys {
        x0 = x0.min(kx);
        x1 = x1.max(kx);
        y0 = y0.min(ky);
        y1 = y1.max(ky);
    }
    let span = |a: i64, b: i64| (b as i128 - a as i128 + 1).max(0) as u128;
    let cells = span(x0, x1) * span(y0, y1);
    if n == 0 || cells > (4 * n + 64) as u128 {
        let mut order: Vec<(i64, i64, usize)> = keys
            .iter()
            .enumerate()
            .map(|(k, &(kx, ky))| (kx, ky, k))
            .collect();
        order.sort_unstable();
        return order;
    }
    let ny = span(y0, y1) as usize;
    let cell = |(kx, ky): (i64, i64)| (kx - x0) as usize * ny + (ky - y0) as usize;
    let mut start = vec![0usize; cells as usize + 1];
    for &k in &keys {
        start[cell(k) + 1] += 1;
    }
    for c in 0..cells as usize {
        start[c + 1] += start[c];
    }
    let mut order = vec![(0, 0, 0); n];
    for (k, &key) in keys.iter().enumerate() {
        let c = cell(key);
        order[start[c]] = (key.0, key.1, k);
        start[c] += 1;
    }
    order
}

/// The group of `members`: anchored on the member nearest the middle of their centres'
/// bounding box, which keeps the reach near half the cell's diagonal.
fn bound(world: &[(f64, f64, f64)], members: &[usize], start: usize, end: usize) -> Group {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    let mut finite = true;
    for &k in members {
        let (x, y, r) = world[k];
        finite &= x.is_finite() && y.is_finite() && r.is_finite();
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let (mx, my) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let d2 = |k: usize, (cx, cy): (f64, f64)| (world[k].0 - cx).powi(2) + (world[k].1 - cy).powi(2);
    let anchor = members
        .iter()
        .copied()
        .min_by(|&a, &b| d2(a, (mx, my)).total_cmp(&d2(b, (mx, my))))
        .expect("a group has a member");
    let reach = if finite {
        let c = (world[anchor].0, world[anchor].1);
        members
            .iter()
            .map(|&k| d2(k, c).sqrt() + world[k].2)
            .fold(0.0, f64::max)
            * (1.0 + REACH_SLACK)
    } else {
        f64::INFINITY
    };
    Group {
        anchor,
        reach,
        start,
        end,
    }
}

/// Relative widening of a group's reach. The reach is measured at the pose the groups are
/// made in and used at every later pose, where each distance differs by the roundings of
/// the rigid motion (ulps of the coordinates, about 1e-13 radii here); a member's own
/// search box is a few roundings too. 1e-9 of a reach of at least a disc's radius is
/// thousands of times that, and far below any gap that matters.
const REACH_SLACK: f64 = 1e-9;

#[cfg(test)]
mod tests {
    use super::*;

    fn spiral(n: usize) -> Vec<(f64, f64, f64)> {
        (0..n)
            .map(|k| {
                let t = k as f64;
                (
                    13.0 * (t * 0.37).sin() * t.sqrt(),
                    0.7 * t,
                    0.5 + 0.05 * (t * 1.3).cos(),
                )
            })
            .collect()
    }

    #[test]
    fn every_disc_is_in_one_group_and_within_its_reach_at_any_pose() {
        let world = spiral(500);
        let g = Groups::of(&world, CELL_SIDE);
        let mut seen = g.members.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..world.len()).collect::<Vec<_>>(), "each disc once");
        // The same body turned and moved far: the reach still holds.
        let (s, c) = 2.1f64.sin_cos();
        let moved: Vec<_> = world
            .iter()
            .map(|&(x, y, r)| (1234.5 + c * x - s * y, 987.6 + s * x + c * y, r))
            .collect();
        for w in [&world, &moved] {
            for grp in &g.groups {
                let (cx, cy) = Groups::centre(grp, w);
                for &k in &g.members[grp.start..grp.end] {
                    let (x, y, r) = w[k];
                    let far = ((x - cx).powi(2) + (y - cy).powi(2)).sqrt() + r;
                    assert!(far <= grp.reach, "a member reaches past its group");
                    // Members share a grid cell: no farther apart than its diagonal.
                    assert!(far <= CELL_SIDE * std::f64::consts::SQRT_2 + r);
                }
            }
        }
    }

    #[test]
    fn the_counting_sort_orders_as_a_comparison_sort() {
        let mut rng = crate::core::rng::Rng::new(3, 0);
        for spread in [3.0, 20.0, 1e6] {
            let keys: Vec<(i64, i64)> = (0..300)
                .map(|_| {
                    let v = |rng: &mut crate::core::rng::Rng| {
                        (spread * (rng.uniform() - 0.5)).floor() as i64
                    };
                    (v(&mut rng), v(&mut rng))
                })
                .collect();
            let mut want: Vec<_> = keys
                .iter()
                .enumerate()
                .map(|(k, &(a, b))| (a, b, k))
                .collect();
            want.sort_unstable();
            assert_eq!(by_cell(keys), want, "spread {spread}");
        }
        assert!(by_cell(Vec::new()).is_empty());
    }

    #[test]
    fn a_group_with_a_broken_disc_is_never_bounded() {
        let world = vec![(1.0, 1.0, 0.5), (f64::NAN, 1.0, 0.5), (2.0, 1.0, 0.5)];
        let g = Groups::of(&world, CELL_SIDE);
        assert!(g
            .groups
            .iter()
            .any(|grp| grp.reach == f64::INFINITY && g.members[grp.start..grp.end].contains(&1)));
    }
}
