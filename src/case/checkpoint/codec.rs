//! The checkpoint's encoding: little-endian fixed-width numbers, lengths before
//! sequences, a tag byte before an optional value. Decoding fails (never panics) on a
//! payload that ends early or holds an impossible value.

/// Appends values to a byte buffer.
#[derive(Default)]
pub struct Encoder {
    pub bytes: Vec<u8>,
}

impl Encoder {
    pub fn u64(&mut self, v: u64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    pub fn usize(&mut self, v: usize) {
        self.u64(v as u64);
    }

    /// Bit for bit: NaN payloads and signed zeros survive.
    pub fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }

    pub fn bool(&mut self, v: bool) {
        self.bytes.push(u8::from(v));
    }

    pub fn opt_f64(&mut self, v: Option<f64>) {
        self.option(v.as_ref(), |e, &x| e.f64(x));
    }

    pub fn f64s(&mut self, v: &[f64]) {
        self.usize(v.len());
        for &x in v {
            self.f64(x);
        }
    }

    pub fn str(&mut self, s: &str) {
        self.usize(s.len());
        self.bytes.extend_from_slice(s.as_bytes());
    }

    pub fn option<T>(&mut self, v: Option<&T>, put: impl FnOnce(&mut Self, &T)) {
        match v {
            None => self.bool(false),
            Some(x) => {
                self.bool(true);
                put(self, x);
            }
        }
    }

    pub fn seq<T>(&mut self, v: &[T], mut put: impl FnMut(&mut Self, &T)) {
        self.usize(v.len());
        for x in v {
            put(self, x);
        }
    }
}

/// Reads values in the order an [`Encoder`] wrote them.
pub struct Decoder<'a> {
    bytes: &'a [u8],
}

/// Why a payload could not be decoded.
pub type DecodeError = String;

impl<'a> Decoder<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes }
    }

    /// Whether every byte was read.
    pub fn is_done(&self) -> bool {
        self.bytes.is_empty()
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], DecodeError> {
        if self.bytes.len() < n {
            return Err(format!("ends {} bytes early", n - self.bytes.len()));
        }
        let (head, tail) = self.bytes.split_at(n);
        self.bytes = tail;
        Ok(head)
    }

    pub fn u64(&mut self) -> Result<u64, DecodeError> {
        let b = self.take(8)?;
        Ok(u64::from_le_bytes(b.try_into().expect("8 bytes")))
    }

    pub fn usize(&mut self) -> Result<usize, DecodeError> {
        let v = self.u64()?;
        usize::try_from(v).map_err(|_| format!("a count of {v} does not fit this machine"))
    }

    /// A length of a sequence whose items take at least `item` bytes each: one that the
    /// remaining bytes cannot hold is refused before anything is allocated.
    fn len(&mut self, item: usize) -> Result<usize, DecodeError> {
        let n = self.usize()?;
        if n.saturating_mul(item.max(1)) > self.bytes.len() {
            return Err(format!("a length of {n} exceeds what is left"));
        }
        Ok(n)
    }

    pub fn f64(&mut self) -> Result<f64, DecodeError> {
        self.u64().map(f64::from_bits)
    }

    pub fn bool(&mut self) -> Result<bool, DecodeError> {
        match self.take(1)?[0] {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(format!("{b} is not a flag")),
        }
    }

    pub fn opt_f64(&mut self) -> Result<Option<f64>, DecodeError> {
        self.option(Self::f64)
    }

    pub fn f64s(&mut self) -> Result<Vec<f64>, DecodeError> {
        let n = self.len(8)?;
        (0..n).map(|_| self.f64()).collect()
    }

    pub fn string(&mut self) -> Result<String, DecodeError> {
        let n = self.len(1)?;
        String::from_utf8(self.take(n)?.to_vec()).map_err(|_| "a text is not UTF-8".to_string())
    }

    pub fn option<T>(
        &mut self,
        get: impl FnOnce(&mut Self) -> Result<T, DecodeError>,
    ) -> Result<Option<T>, DecodeError> {
        if self.bool()? {
            get(self).map(Some)
        } else {
            Ok(None)
        }
    }

    /// A sequence whose items take at least `item` bytes each.
    pub fn seq<T>(
        &mut self,
        item: usize,
        mut get: impl FnMut(&mut Self) -> Result<T, DecodeError>,
    ) -> Result<Vec<T>, DecodeError> {
        let n = self.len(item)?;
        (0..n).map(|_| get(self)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_round_trip_bit_for_bit() {
        let mut e = Encoder::default();
        e.f64(-0.0);
        e.f64(f64::NAN);
        e.opt_f64(None);
        e.opt_f64(Some(1.5));
        e.f64s(&[1.0, 2.0]);
        e.str("σ0 ✓");
        e.bool(true);
        let mut d = Decoder::new(&e.bytes);
        assert_eq!(d.f64().unwrap().to_bits(), (-0.0f64).to_bits());
        assert!(d.f64().unwrap().is_nan());
        assert_eq!(d.opt_f64().unwrap(), None);
        assert_eq!(d.opt_f64().unwrap(), Some(1.5));
        assert_eq!(d.f64s().unwrap(), [1.0, 2.0]);
        assert_eq!(d.string().unwrap(), "σ0 ✓");
        assert!(d.bool().unwrap());
        assert!(d.is_done());
    }

    #[test]
    fn a_short_or_impossible_payload_is_an_error() {
        let mut e = Encoder::default();
        e.usize(1 << 40);
        assert!(Decoder::new(&e.bytes).f64s().unwrap_err().contains("exceeds"));
        assert!(Decoder::new(&[1, 2]).u64().unwrap_err().contains("early"));
        assert!(Decoder::new(&[7]).bool().unwrap_err().contains("flag"));
    }
}
