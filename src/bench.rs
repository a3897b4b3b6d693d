//! bench
pub fn offlattice(_quick: bool) -> String {
    todo!()
}
