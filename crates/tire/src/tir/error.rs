//! The errors of reading a property file, each naming the file, line and key.

use super::probe::PROBE_LOAD_FACTORS;

/// A property file that cannot be used. Messages read `path:line: key KEY: ...`.
#[derive(Debug, thiserror::Error)]
pub enum TirError {
    /// The file could not be read.
    #[error("{path}: cannot read the file: {source}")]
    Io {
        /// The file's path as shown in messages.
        path: String,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A required key (see the module docs) is absent.
    #[error("{path}: missing required key {key}")]
    MissingKey {
        /// The file's path as shown in messages.
        path: String,
        /// The missing key, upper case.
        key: String,
    },
    /// A value does not parse as a number.
    #[error("{path}:{line}: key {key}: expected a number, found '{found}'")]
    NotANumber {
        /// The file's path as shown in messages.
        path: String,
        /// 1-based line number of the key.
        line: usize,
        /// The key, upper case.
        key: String,
        /// The value text as written (comment stripped).
        found: String,
    },
    /// A value parses but is infinite or NaN.
    #[error("{path}:{line}: key {key}: expected a finite number, found '{found}'")]
    NotFinite {
        /// The file's path as shown in messages.
        path: String,
        /// 1-based line number of the key.
        line: usize,
        /// The key, upper case.
        key: String,
        /// The value text as written (comment stripped).
        found: String,
    },
    /// A value the model divides by breaks its constraint (`FNOMIN`, `UNLOADED_RADIUS`, `LFZO`
    /// must be > 0; `PKY2`, `PTY2` must not be 0).
    #[error("{path}:{line}: key {key}: {requirement}, found {value}")]
    InvalidValue {
        /// The file's path as shown in messages.
        path: String,
        /// 1-based line number of the key.
        line: usize,
        /// The key, upper case.
        key: String,
        /// The value found.
        value: f64,
        /// The constraint in words, e.g. "must be > 0".
        requirement: &'static str,
    },
    /// A value the reader understands but does not take: an MF version it does not implement, a
    /// unit it does not convert, an unknown tire side.
    #[error("{path}:{line}: key {key}: {reason}: {found} (allowed: {allowed})")]
    Unsupported {
        /// The file's path as shown in messages.
        path: String,
        /// 1-based line number of the key.
        line: usize,
        /// The key, upper case.
        key: String,
        /// The value as written (comment stripped).
        found: String,
        /// Why it is refused, e.g. "MF-Tyre 6.1 is not implemented (this model is MF 5.2)".
        reason: &'static str,
        /// What the key may be.
        allowed: String,
    },
    /// The text has none of the keys an MF-Tyre property file must have.
    #[error(
        "{path}: not an MF-Tyre property file (.tir): none of its required keys (FNOMIN, \
         UNLOADED_RADIUS, PCX1, PDY1, ...) is there"
    )]
    NotATirFile {
        /// The file's path as shown in messages.
        path: String,
    },
    /// The values parse and are each finite, but together make the Magic Formula non-finite
    /// somewhere in the tire's operating range (e.g. `PKX3 = 4294967296`: `exp(PKX3 dfz)`
    /// overflows), which would put a NaN into the car's state at the first tick.
    #[error(
        "{path}:{line}: key {key}: {value} makes the Magic Formula non-finite ({at}; allowed: \
         coefficients whose forces are finite for loads of {lo} to {hi} x FNOMIN, slip ratios \
         -1 to 1, slip angles -0.5 to 0.5 rad and camber -0.1 to 0.1 rad)",
        lo = PROBE_LOAD_FACTORS[0],
        hi = PROBE_LOAD_FACTORS[PROBE_LOAD_FACTORS.len() - 1]
    )]
    NonFiniteModel {
        /// The file's path as shown in messages.
        path: String,
        /// 1-based line number of the key (0 when no single key is to blame).
        line: usize,
        /// The key whose neutral value (0, or 1 for a scaling factor) makes the forces finite
        /// again, upper case; `<coefficients>` when no single key does.
        key: String,
        /// The key's value.
        value: f64,
        /// Where the forces went non-finite, in words.
        at: String,
    },
    /// A key the model uses appears twice (which one was meant is unknowable).
    #[error("{path}:{line}: key {key} is defined again (first on line {first_line})")]
    DuplicateKey {
        /// The file's path as shown in messages.
        path: String,
        /// 1-based line number of the second definition.
        line: usize,
        /// The key, upper case.
        key: String,
        /// 1-based line number of the first definition.
        first_line: usize,
    },
}
