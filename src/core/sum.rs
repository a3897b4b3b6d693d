//! Sums of f64 that print as counts do: std's `Sum for f64` starts from −0.0 (the IEEE
//! identity of addition), so a sum over nothing is −0.0 and prints `-0` in a table or
//! `-0.0` in JSON. A total of no runs or no generations is 0: [`sum`] starts from +0.0.
//! For a non-empty sequence the two agree bit for bit (−0.0 + x = +0.0 + x = x for every
//! x but x = −0.0, whose sum starting from +0.0 is +0.0).

/// The sum of `values`, 0 (never −0) when there are none.
pub fn sum(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(0.0, |a, b| a + b)
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_sum_over_nothing_is_positive_zero() {
        let s = super::sum(std::iter::empty());
        assert_eq!(s.to_bits(), 0.0f64.to_bits());
        assert_eq!(format!("{s:.0}"), "0");
        assert_eq!(super::sum([1.5, -0.5]), 1.0);
    }
}
