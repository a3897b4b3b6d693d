//! The little-endian encoding of a checkpoint ([`crate::run::checkpoint`]): integers and
//! f64 bits little-endian (an f64 is kept as its bits, so that a resumed run computes
//! with exactly the numbers an uninterrupted one had), strings as a u64 length and UTF-8,
//! sequences as a u64 length and their items. The container, the models' states and the
//! observable tables' rows ([`crate::run::observables`]) all write through it.

pub struct Writer(pub Vec<u8>);

impl Writer {
    pub fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    pub fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    pub fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    pub fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }
    pub fn str(&mut self, s: &str) {
        self.u64(s.len() as u64);
        self.0.extend_from_slice(s.as_bytes());
    }
    /// A sequence: its length (u64), then its items.
    pub fn u32s(&mut self, v: &[u32]) {
        self.u64(v.len() as u64);
        v.iter().for_each(|&x| self.u32(x));
    }
    pub fn u64s(&mut self, v: &[u64]) {
        self.u64(v.len() as u64);
        v.iter().for_each(|&x| self.u64(x));
    }
    pub fn f64s(&mut self, v: &[f64]) {
        self.u64(v.len() as u64);
        v.iter().for_each(|&x| self.f64(x));
    }
}

pub struct Reader<'a> {
    b: &'a [u8],
    /// The next byte to read.
    pub at: usize,
}

impl Reader<'_> {
    pub fn take(&mut self, n: u64) -> Result<&[u8], String> {
        let n = usize::try_from(n).map_err(|_| "length out of range".to_string())?;
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.b.len())
            .ok_or_else(|| format!("truncated at byte {}", self.at))?;
        let s = &self.b[self.at..end];
        self.at = end;
        Ok(s)
    }
    pub fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    pub fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().unwrap()))
    }
    pub fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
    pub fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_bits(self.u64()?))
    }
    pub fn str(&mut self) -> Result<String, String> {
        let n = self.u64()?;
        String::from_utf8(self.take(n)?.to_vec()).map_err(|_| "a string is not UTF-8".into())
    }
    /// A count of items of `size` bytes each, checked against the bytes left.
    pub fn count(&mut self, size: u64) -> Result<usize, String> {
        let n = self.u64()?;
        if n.saturating_mul(size) > (self.b.len() - self.at) as u64 {
            return Err(format!("count {n} beyond the end of the file"));
        }
        Ok(n as usize)
    }
    /// A sequence written by `Writer::u32s` (likewise `u64s`, `f64s`).
    pub fn u32s(&mut self) -> Result<Vec<u32>, String> {
        let n = self.count(4)?;
        (0..n).map(|_| self.u32()).collect()
    }
    pub fn u64s(&mut self) -> Result<Vec<u64>, String> {
        let n = self.count(8)?;
        (0..n).map(|_| self.u64()).collect()
    }
    pub fn f64s(&mut self) -> Result<Vec<f64>, String> {
        let n = self.count(8)?;
        (0..n).map(|_| self.f64()).collect()
    }
}

impl<'a> Reader<'a> {
    /// A reader of `b` from byte `at`.
    pub fn new(b: &'a [u8], at: usize) -> Reader<'a> {
        Reader { b, at }
    }
}
