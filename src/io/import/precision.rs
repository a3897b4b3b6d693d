//! The printed precision of a file's numbers, observed while it is read.

/// The printed precision of a file's numbers: the most significant digits any number has
/// and the largest magnitude. A file written with `%.12g` prints most numbers with 12
/// digits (a few with fewer: trailing zeros dropped), a `%.6f` file has the most digits at
/// its largest numbers: either way the rounding of the largest number is
/// `0.5 · 10^(e − P + 1)` (e its decimal exponent, P the digits).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Precision {
    pub digits: u32,
    pub largest: f64,
}

impl Precision {
    /// Take note of one printed number (already parsed as `value`).
    pub fn observe(&mut self, text: &str, value: f64) {
        let mantissa = text.split(['e', 'E']).next().unwrap_or("");
        let digits: String = mantissa.chars().filter(|c| c.is_ascii_digit()).collect();
        let significant = digits.trim_start_matches('0').len() as u32;
        self.digits = self.digits.max(significant);
        if value.is_finite() {
            self.largest = self.largest.max(value.abs());
        }
    }

    /// Rounding of one number, in the file's units (0 when nothing was observed).
    pub fn rounding(&self) -> f64 {
        if self.digits == 0 || self.largest == 0.0 {
            return 0.0;
        }
        let e = self.largest.log10().floor();
        0.5 * 10f64.powf(e - self.digits as f64 + 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn precision_of_printed_numbers() {
        let mut p = Precision::default();
        for s in ["123.456789012", "0.5", "1e-3", "-4.20000000000e+02"] {
            p.observe(s, s.parse().unwrap());
        }
        assert_eq!(p.digits, 12);
        assert_eq!(p.largest, 420.0);
        // 420 printed with 12 digits: 420.000000000, last digit 1e-9, rounding 5e-10.
        assert!((p.rounding() - 5e-10).abs() < 1e-22, "{}", p.rounding());
    }
}
