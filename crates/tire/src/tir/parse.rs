//! The lexer and section reader: the text of a property file into the `KEY = value` entries the
//! model uses (comments stripped, duplicates refused), each read back as a checked number.

use std::collections::HashMap;

use super::TirError;
use super::fields::{FIELDS, OPTIONAL_FIELDS};
use super::model_keys::MODEL_KEYS;
use super::units::UNIT_KEYS;

/// A value constraint beyond "finite": these quantities divide something.
struct Constraint {
    key: &'static str,
    holds: fn(f64) -> bool,
    requirement: &'static str,
}

const CONSTRAINTS: &[Constraint] = &[
    Constraint {
        key: "FNOMIN",
        holds: |x| x > 0.0,
        requirement: "must be > 0",
    },
    Constraint {
        key: "UNLOADED_RADIUS",
        holds: |x| x > 0.0,
        requirement: "must be > 0",
    },
    Constraint {
        key: "LFZO",
        holds: |x| x > 0.0,
        requirement: "must be > 0",
    },
    Constraint {
        key: "PKY2",
        holds: |x| x != 0.0,
        requirement: "must not be 0",
    },
    Constraint {
        key: "PTY2",
        holds: |x| x != 0.0,
        requirement: "must not be 0",
    },
];

/// One `KEY = value` line.
pub(super) struct Entry<'a> {
    pub(super) line: usize,
    pub(super) value: &'a str,
}

/// Text before the first `$` or `!` that is not inside a quoted string.
fn strip_comment(line: &str) -> &str {
    let mut quote: Option<char> = None;
    for (i, ch) in line.char_indices() {
        match quote {
            Some(q) if ch == q => quote = None,
            Some(_) => {}
            None if ch == '\'' || ch == '"' => quote = Some(ch),
            None if ch == '$' || ch == '!' => return &line[..i],
            None => {}
        }
    }
    line
}

pub(super) fn parse_number(text: &str) -> Option<f64> {
    text.parse::<f64>().ok().or_else(|| {
        // Fortran-style exponents (1.0D-3) still show up in files exported by older tools.
        let fortran = text.replace(['D', 'd'], "e");
        if fortran != text {
            fortran.parse::<f64>().ok()
        } else {
            None
        }
    })
}

pub(super) struct Parsed<'a> {
    path: &'a str,
    pub(super) entries: HashMap<String, Entry<'a>>,
    /// The `[UNITS]` keys, read only inside `[UNITS]` (`MASS` is also the tire's mass in MF 6.x
    /// `[INERTIA]` sections).
    pub(super) units: HashMap<String, Entry<'a>>,
}

/// The text of a string value: the part inside its quotes, or the bare word.
pub(super) fn string_value(value: &str) -> &str {
    let v = value.trim();
    for q in ['\'', '"'] {
        if let Some(inner) = v.strip_prefix(q).and_then(|r| r.strip_suffix(q)) {
            return inner.trim();
        }
    }
    v
}

impl<'a> Parsed<'a> {
    pub(super) fn new(text: &'a str, path: &'a str) -> Result<Self, TirError> {
        let used: Vec<&str> = FIELDS
            .iter()
            .map(|f| f.key)
            .chain(OPTIONAL_FIELDS.iter().map(|f| f.key))
            .chain(MODEL_KEYS.iter().copied())
            .collect();
        let mut entries: HashMap<String, Entry<'a>> = HashMap::new();
        let mut units: HashMap<String, Entry<'a>> = HashMap::new();
        let mut section = String::new();
        for (index, raw) in text.lines().enumerate() {
            let line = strip_comment(raw).trim();
            // Coefficients are looked up wherever they are; the section only matters for
            // [UNITS]. Lines without '=' are table rows.
            if let Some(header) = line.strip_prefix('[') {
                section = header
                    .split(']')
                    .next()
                    .unwrap_or("")
                    .trim()
                    .to_ascii_uppercase();
                continue;
            }
            let Some((key, value)) = line.split_once('=') else {
                continue;
            };
            let key = key.trim().to_ascii_uppercase();
            let map = if section == "UNITS" {
                if !UNIT_KEYS.iter().any(|(k, _)| *k == key) {
                    continue;
                }
                &mut units
            } else if used.contains(&key.as_str()) {
                &mut entries
            } else {
                continue;
            };
            let entry = Entry {
                line: index + 1,
                value: value.trim(),
            };
            if let Some(first) = map.get(&key) {
                return Err(TirError::DuplicateKey {
                    path: path.to_owned(),
                    line: entry.line,
                    key,
                    first_line: first.line,
                });
            }
            map.insert(key, entry);
        }
        Ok(Self {
            path,
            entries,
            units,
        })
    }

    pub(super) fn unsupported(
        &self,
        key: &str,
        entry: &Entry<'_>,
        reason: &'static str,
        allowed: impl Into<String>,
    ) -> TirError {
        TirError::Unsupported {
            path: self.path.to_owned(),
            line: entry.line,
            key: key.to_owned(),
            found: entry.value.to_owned(),
            reason,
            allowed: allowed.into(),
        }
    }

    /// The number stored under `key`, with its line, or `None` when the key is absent.
    pub(super) fn number(&self, key: &str) -> Result<Option<(f64, usize)>, TirError> {
        let Some(entry) = self.entries.get(key) else {
            return Ok(None);
        };
        let value = parse_number(entry.value).ok_or_else(|| TirError::NotANumber {
            path: self.path.to_owned(),
            line: entry.line,
            key: key.to_owned(),
            found: entry.value.to_owned(),
        })?;
        if !value.is_finite() {
            return Err(TirError::NotFinite {
                path: self.path.to_owned(),
                line: entry.line,
                key: key.to_owned(),
                found: entry.value.to_owned(),
            });
        }
        if let Some(constraint) = CONSTRAINTS.iter().find(|c| c.key == key)
            && !(constraint.holds)(value)
        {
            return Err(TirError::InvalidValue {
                path: self.path.to_owned(),
                line: entry.line,
                key: key.to_owned(),
                value,
                requirement: constraint.requirement,
            });
        }
        Ok(Some((value, entry.line)))
    }
}
