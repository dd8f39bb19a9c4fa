//! The controller file's little-endian primitives: a writer that counts past the end of its
//! buffer (so one pass sizes and writes a file) and a reader that refuses to read past it.

use nalgebra::{SMatrix, SVector};

use super::LoadError;
use crate::tuner::{TunerTable, MAX_SETS};

pub(crate) struct Writer<'a> {
    pub(crate) buf: &'a mut [u8],
    pub(crate) at: usize,
}

impl Writer<'_> {
    pub(crate) fn bytes(&mut self, b: &[u8]) {
        // Past the end only counts: the caller compares `at` with the buffer's length.
        if let Some(dst) = self.buf.get_mut(self.at..self.at + b.len()) {
            dst.copy_from_slice(b);
        }
        self.at += b.len();
    }
    pub(crate) fn u8(&mut self, v: u8) {
        self.bytes(&[v]);
    }
    pub(crate) fn u16(&mut self, v: u16) {
        self.bytes(&v.to_le_bytes());
    }
    pub(crate) fn u32(&mut self, v: u32) {
        self.bytes(&v.to_le_bytes());
    }
    /// A count or an index (all < 2^32 by the crate's maxima).
    pub(crate) fn index(&mut self, v: usize) {
        #[allow(clippy::cast_possible_truncation)]
        self.u32(v as u32);
    }
    pub(crate) fn f64(&mut self, v: f64) {
        self.bytes(&v.to_bits().to_le_bytes());
    }
    pub(crate) fn opt(&mut self, v: Option<f64>) {
        self.u8(u8::from(v.is_some()));
        self.f64(v.unwrap_or(0.0));
    }
    pub(crate) fn vec<const NC: usize>(&mut self, v: &SVector<f64, NC>) {
        for x in v.iter() {
            self.f64(*x);
        }
    }
    /// Row by row.
    pub(crate) fn mat<const NC: usize>(&mut self, m: &SMatrix<f64, NC, NC>) {
        for i in 0..NC {
            for j in 0..NC {
                self.f64(m[(i, j)]);
            }
        }
    }
}

pub(crate) struct Reader<'a> {
    pub(crate) buf: &'a [u8],
    pub(crate) at: usize,
}

pub(crate) type Load<T> = Result<T, LoadError>;

impl Reader<'_> {
    fn take<const K: usize>(&mut self) -> Load<[u8; K]> {
        let end = self.at + K;
        let b = self.buf.get(self.at..end).ok_or(LoadError::Truncated { len: self.buf.len(), need: end })?;
        let mut out = [0u8; K];
        out.copy_from_slice(b);
        self.at = end;
        Ok(out)
    }
    pub(crate) fn u8(&mut self) -> Load<u8> {
        Ok(self.take::<1>()?[0])
    }
    pub(crate) fn u16(&mut self) -> Load<u16> {
        Ok(u16::from_le_bytes(self.take()?))
    }
    pub(crate) fn u32(&mut self) -> Load<u32> {
        Ok(u32::from_le_bytes(self.take()?))
    }
    /// A count or index of at most `max` (refused beyond, naming `field`).
    pub(crate) fn index(&mut self, field: &'static str, max: usize) -> Load<usize> {
        let v = self.u32()?;
        let n = v as usize;
        if n > max {
            return Err(LoadError::Invalid { field, value: u64::from(v) });
        }
        Ok(n)
    }
    pub(crate) fn f64(&mut self) -> Load<f64> {
        Ok(f64::from_bits(u64::from_le_bytes(self.take()?)))
    }
    pub(crate) fn flag(&mut self, field: &'static str) -> Load<bool> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            v => Err(LoadError::Invalid { field, value: u64::from(v) }),
        }
    }
    pub(crate) fn opt(&mut self, field: &'static str) -> Load<Option<f64>> {
        let has = self.flag(field)?;
        let v = self.f64()?;
        Ok(has.then_some(v))
    }
    pub(crate) fn vec<const NC: usize>(&mut self) -> Load<SVector<f64, NC>> {
        let mut v = SVector::<f64, NC>::zeros();
        for x in v.iter_mut() {
            *x = self.f64()?;
        }
        Ok(v)
    }
    pub(crate) fn mat<const NC: usize>(&mut self) -> Load<SMatrix<f64, NC, NC>> {
        let mut m = SMatrix::<f64, NC, NC>::zeros();
        for i in 0..NC {
            for j in 0..NC {
                m[(i, j)] = self.f64()?;
            }
        }
        Ok(m)
    }
    pub(crate) fn table(&mut self, field: &'static str) -> Load<TunerTable> {
        let n = self.u32()? as usize;
        if n == 0 || n > MAX_SETS {
            return Err(LoadError::Invalid { field, value: n as u64 });
        }
        let universe = [self.f64()?, self.f64()?];
        let mut sets = [[0.0; 3]; MAX_SETS];
        for t in sets.iter_mut().take(n) {
            for v in t.iter_mut() {
                *v = self.f64()?;
            }
        }
        Ok(TunerTable { sets, n, universe })
    }
}
