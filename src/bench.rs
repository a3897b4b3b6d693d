//! `crumble bench off-lattice`.
pub fn offlattice(_quick: bool) -> String {
    todo!()
}
