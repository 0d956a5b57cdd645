//! The shard results' encoding: a flat run of little-endian 64-bit words, each number's exact
//! bits, with lengths before lists. Reading checks every length against what is left, so a torn
//! or foreign file fails to decode instead of allocating or panicking.

/// Writes words.
#[derive(Debug, Default)]
pub struct Words(pub Vec<u8>);

impl Words {
    /// One unsigned word.
    pub fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }

    /// A count or an index.
    pub fn usize(&mut self, v: usize) {
        self.u64(v as u64);
    }

    /// One number, its bits.
    pub fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }

    /// Numbers of a fixed count (no length).
    pub fn f64_array(&mut self, v: &[f64]) {
        for &x in v {
            self.f64(x);
        }
    }

    /// A list of numbers: its length, then the numbers.
    pub fn f64_list(&mut self, v: &[f64]) {
        self.usize(v.len());
        self.f64_array(v);
    }
}

/// Reads words; every read is `None` past the end.
#[derive(Debug)]
pub struct Reader<'a> {
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    /// A reader of `bytes` (`None` unless a whole number of words).
    pub fn new(bytes: &'a [u8]) -> Option<Self> {
        bytes.len().is_multiple_of(8).then_some(Self { bytes })
    }

    /// Whether every word has been read.
    pub fn is_empty(&self) -> bool {
        self.bytes.is_empty()
    }

    /// Words left.
    pub fn words_left(&self) -> usize {
        self.bytes.len() / 8
    }

    /// One unsigned word.
    pub fn u64(&mut self) -> Option<u64> {
        let (head, rest) = self.bytes.split_first_chunk::<8>()?;
        self.bytes = rest;
        Some(u64::from_le_bytes(*head))
    }

    /// A count or an index.
    pub fn usize(&mut self) -> Option<usize> {
        usize::try_from(self.u64()?).ok()
    }

    /// A length of a list whose items take at least `words_each` words: `None` if the rest of
    /// the file cannot hold it.
    pub fn len(&mut self, words_each: usize) -> Option<usize> {
        let n = self.usize()?;
        (n.checked_mul(words_each.max(1))? <= self.words_left()).then_some(n)
    }

    /// One number.
    pub fn f64(&mut self) -> Option<f64> {
        Some(f64::from_bits(self.u64()?))
    }

    /// `N` numbers.
    pub fn f64_array<const N: usize>(&mut self) -> Option<[f64; N]> {
        let mut out = [0.0; N];
        for x in &mut out {
            *x = self.f64()?;
        }
        Some(out)
    }

    /// A list of numbers written by [`Words::f64_list`].
    pub fn f64_list(&mut self) -> Option<Vec<f64>> {
        let n = self.len(1)?;
        (0..n).map(|_| self.f64()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_keeps_every_bit_and_a_torn_list_fails() {
        let mut w = Words::default();
        w.usize(3);
        w.f64(-0.0);
        w.f64_list(&[f64::NAN, 1e-300, f64::INFINITY]);
        let mut r = Reader::new(&w.0).expect("whole words");
        assert_eq!(r.usize(), Some(3));
        assert_eq!(r.f64().map(f64::to_bits), Some((-0.0f64).to_bits()));
        let list = r.f64_list().expect("the list");
        assert_eq!(list[0].to_bits(), f64::NAN.to_bits());
        assert_eq!(&list[1..], &[1e-300, f64::INFINITY]);
        assert!(r.is_empty());
        // A length that the rest cannot hold is refused, not allocated.
        let mut w = Words::default();
        w.usize(usize::MAX / 2);
        assert_eq!(Reader::new(&w.0).and_then(|mut r| r.f64_list()), None);
        assert!(Reader::new(&[0u8; 7]).is_none());
    }
}
