//! The bounds-checked reader under the replay format: every read says what it reads, so a short
//! file is an error naming the byte and the part it ends in; every count is checked against the
//! bytes left before anything is allocated.

use std::path::Path;

use super::format::ReplayError;

/// A position in a replay file's bytes.
pub(super) struct Reader<'a> {
    pub(super) bytes: &'a [u8],
    pub(super) pos: usize,
    pub(super) path: &'a Path,
}

impl<'a> Reader<'a> {
    pub(super) fn error(&self, offset: usize, what: String) -> ReplayError {
        ReplayError {
            path: self.path.to_path_buf(),
            offset,
            what,
        }
    }

    pub(super) fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], ReplayError> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.bytes.len());
        match end {
            Some(end) => {
                let s = &self.bytes[self.pos..end];
                self.pos = end;
                Ok(s)
            }
            None => Err(self.error(self.pos, format!("the file ends inside {what} (truncated)"))),
        }
    }

    pub(super) fn u32(&mut self, what: &str) -> Result<u32, ReplayError> {
        Ok(u32::from_le_bytes(
            self.take(4, what)?.try_into().expect("4 bytes"),
        ))
    }

    pub(super) fn u64(&mut self, what: &str) -> Result<u64, ReplayError> {
        Ok(u64::from_le_bytes(
            self.take(8, what)?.try_into().expect("8 bytes"),
        ))
    }

    pub(super) fn f64(&mut self, what: &str) -> Result<f64, ReplayError> {
        Ok(f64::from_le_bytes(
            self.take(8, what)?.try_into().expect("8 bytes"),
        ))
    }

    /// A record count, checked against the bytes left so a bad count cannot allocate wildly.
    pub(super) fn count(&mut self, what: &str, record_bytes: usize) -> Result<usize, ReplayError> {
        let at = self.pos;
        let n = self.u64(what)?;
        let left = (self.bytes.len() - self.pos) as u64;
        if n > left / record_bytes as u64 {
            return Err(self.error(at, format!("{what} {n} is larger than the file can hold")));
        }
        Ok(n as usize)
    }
}
