//! A light RON lexer: enough to know which field a position lies in, where each field is written,
//! and to rewrite bare dashed driveline kinds into raw identifiers; and the mapping of RON's and
//! the validator's errors onto those positions.

use std::borrow::Cow;
use std::path::Path;

use super::driveline::{DRIVELINE_FIELD, TAG, old_path};
use super::hints::{dashed_kinds, enum_what, hint_for_code, hint_for_path};
use super::load::{FILE_FIELD, SceneError};
use super::validate::FieldError;

/// A 1-based line and column (in characters), as RON reports them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Pos {
    line: usize,
    col: usize,
}

#[derive(Debug, Clone, PartialEq, Eq)]
enum Tok {
    /// An identifier followed by `:`, i.e. a struct field name.
    Field(String),
    Open,
    Close,
    /// Ends a field's value: until the next field name, no field is current.
    Comma,
}

/// Where a field is written: its dotted path and the position of its name.
#[derive(Debug, Clone)]
struct FieldAt {
    path: String,
    pos: Pos,
}

pub(super) struct Lexed<'a> {
    /// The text given to RON: the original, with bare dashed kinds made raw identifiers.
    pub(super) rewritten: Cow<'a, str>,
    /// For each `r#` inserted: its position in the rewritten text.
    inserted: Vec<Pos>,
    /// Structural tokens with their positions in the original text.
    tokens: Vec<(Pos, Tok)>,
    fields: Vec<FieldAt>,
    /// The original characters and the position of each (plus one for the end).
    chars: Vec<char>,
    pos: Vec<Pos>,
}

fn is_ident_start(c: char) -> bool {
    c == '_' || c.is_alphabetic()
}

fn is_ident_continue(c: char) -> bool {
    c == '_' || c.is_alphanumeric()
}

fn is_raw_ident_char(c: char) -> bool {
    matches!(c, '.' | '+' | '-') || is_ident_continue(c)
}

impl<'a> Lexed<'a> {
    pub(super) fn new(text: &'a str) -> Self {
        let ch: Vec<char> = text.chars().collect();
        let n = ch.len();
        let at = |i: usize| ch.get(i).copied().unwrap_or('\0');
        // Position of every character (and of the end).
        let mut pos = Vec::with_capacity(n + 1);
        let (mut line, mut col) = (1, 1);
        for &c in &ch {
            pos.push(Pos { line, col });
            if c == '\n' {
                line += 1;
                col = 1;
            } else {
                col += 1;
            }
        }
        pos.push(Pos { line, col });

        let skip_trivia = |i: usize| skip_trivia(&ch, i);
        let dashed: Vec<Vec<char>> = dashed_kinds().map(|k| k.chars().collect()).collect();

        let mut tokens = Vec::new();
        let mut rewrite_at = Vec::new();
        let mut i = 0;
        while i < n {
            let c = ch[i];
            let start = i;
            if c.is_whitespace() || (c == '/' && matches!(at(i + 1), '/' | '*')) {
                i = skip_trivia(i);
                if i == start {
                    i += 1;
                }
                continue;
            }
            match c {
                '"' => i = skip_string(&ch, i + 1),
                'b' if at(i + 1) == '"' => i = skip_string(&ch, i + 2),
                'r' | 'b' if raw_string_start(&ch, i).is_some() => {
                    i = raw_string_start(&ch, i)
                        .map_or(n, |(q, hashes)| skip_raw_string(&ch, q + 1, hashes));
                }
                '\'' => i = skip_char_literal(&ch, i),
                'r' if at(i + 1) == '#' && is_raw_ident_char(at(i + 2)) => {
                    let mut j = i + 2;
                    while j < n && is_raw_ident_char(ch[j]) {
                        j += 1;
                    }
                    let name: String = ch[i + 2..j].iter().collect();
                    i = j;
                    Self::ident(&mut tokens, &ch, pos[start], name, skip_trivia(j));
                }
                c if is_ident_start(c) => {
                    let dashed = dashed.iter().find(|k| {
                        ch.get(i..i + k.len()) == Some(&k[..])
                            && !is_raw_ident_char(at(i + k.len()))
                    });
                    let mut j = i + 1;
                    if let Some(k) = dashed {
                        rewrite_at.push(i);
                        j = i + k.len();
                    } else {
                        while j < n && is_ident_continue(ch[j]) {
                            j += 1;
                        }
                    }
                    let name: String = ch[i..j].iter().collect();
                    i = j;
                    Self::ident(&mut tokens, &ch, pos[start], name, skip_trivia(j));
                }
                c if c.is_ascii_digit() => {
                    let mut j = i + 1;
                    while j < n
                        && (is_ident_continue(ch[j])
                            || ch[j] == '.'
                            || (matches!(ch[j], '+' | '-') && matches!(ch[j - 1], 'e' | 'E')))
                    {
                        j += 1;
                    }
                    i = j;
                }
                '(' | '[' | '{' => {
                    tokens.push((pos[i], Tok::Open));
                    i += 1;
                }
                ')' | ']' | '}' => {
                    tokens.push((pos[i], Tok::Close));
                    i += 1;
                }
                ',' => {
                    tokens.push((pos[i], Tok::Comma));
                    i += 1;
                }
                _ => i += 1,
            }
            // Never stall, whatever the input.
            if i <= start {
                i = start + 1;
            }
        }

        let (rewritten, inserted) = if rewrite_at.is_empty() {
            (Cow::Borrowed(text), Vec::new())
        } else {
            let mut out = String::with_capacity(text.len() + 2 * rewrite_at.len());
            let mut inserted = Vec::with_capacity(rewrite_at.len());
            let mut shift_line = 0;
            let mut shift = 0;
            let mut next = rewrite_at.iter().peekable();
            for (k, &c) in ch.iter().enumerate() {
                if next.peek() == Some(&&k) {
                    next.next();
                    let p = pos[k];
                    if p.line != shift_line {
                        shift_line = p.line;
                        shift = 0;
                    }
                    inserted.push(Pos {
                        line: p.line,
                        col: p.col + shift,
                    });
                    shift += 2;
                    out.push_str("r#");
                }
                out.push(c);
            }
            (Cow::Owned(out), inserted)
        };

        let fields = field_paths(&tokens);
        Self {
            rewritten,
            inserted,
            tokens,
            fields,
            chars: ch,
            pos,
        }
    }

    /// The dotted paths of every field written in the text, in order (`vehicle.suspension`,
    /// `vehicle.suspension.spring_npm`, ...).
    pub(super) fn written_paths(&self) -> impl Iterator<Item = &str> {
        self.fields.iter().map(|f| f.path.as_str())
    }

    /// The text's characters, and the index of the first character of the field written at
    /// `path` (its name), if it is written.
    pub(super) fn field_start(&self, path: &str) -> (&[char], Option<usize>) {
        let at = self.fields.iter().find(|f| f.path == path).map(|f| {
            let i = self.pos.partition_point(|q| *q < f.pos);
            i.min(self.chars.len())
        });
        (&self.chars, at)
    }

    fn ident(tokens: &mut Vec<(Pos, Tok)>, ch: &[char], p: Pos, name: String, next: usize) {
        if ch.get(next) == Some(&':') && ch.get(next + 1) != Some(&':') {
            tokens.push((p, Tok::Field(name)));
        }
    }

    /// Maps a position in the rewritten text back to the original text.
    fn original(&self, p: Pos) -> Pos {
        let mut col = p.col;
        for ins in self.inserted.iter().filter(|q| q.line == p.line) {
            if p.col >= ins.col + 2 {
                col -= 2;
            } else if p.col > ins.col {
                col -= p.col - ins.col;
            }
        }
        Pos { line: p.line, col }
    }

    /// RON sometimes reports the position before the whitespace that precedes the offending
    /// token: moves to the token, unless only trivia follow (then the end is as good as any).
    fn significant(&self, p: Pos) -> Pos {
        let i = self.pos.partition_point(|q| *q < p);
        if i >= self.chars.len() {
            return p;
        }
        let j = skip_trivia(&self.chars, i);
        if j < self.chars.len() { self.pos[j] } else { p }
    }

    /// The stack of current field names (one per open bracket) just before `p`.
    fn stack_before(&self, p: Pos) -> Vec<Option<String>> {
        let mut stack: Vec<Option<String>> = vec![None];
        for (q, t) in &self.tokens {
            if *q >= p {
                break;
            }
            match t {
                Tok::Open => stack.push(None),
                Tok::Close => {
                    if stack.len() > 1 {
                        stack.pop();
                    }
                }
                Tok::Field(f) => {
                    if let Some(top) = stack.last_mut() {
                        *top = Some(f.clone());
                    }
                }
                Tok::Comma => {
                    if let Some(top) = stack.last_mut() {
                        *top = None;
                    }
                }
            }
        }
        stack
    }

    pub(super) fn ron_error(&self, e: &ron::error::SpannedError, path: &Path) -> SceneError {
        use ron::Error as E;
        let p = self.significant(self.original(Pos {
            line: e.span.start.line,
            col: e.span.start.col,
        }));
        let stack = self.stack_before(p);
        let join = |frames: &[Option<String>], last: Option<&str>| -> String {
            let mut parts: Vec<&str> = frames.iter().flatten().map(String::as_str).collect();
            parts.extend(last);
            parts.join(".")
        };
        let parent = &stack[..stack.len().saturating_sub(1)];
        let current = join(&stack, None);
        let (field, message, allowed) = match &e.code {
            E::NoSuchStructField {
                expected, found, ..
            } => {
                // A driveline variant's struct does not list the tag beside its fields.
                let tag = (join(parent, None) == DRIVELINE_FIELD && !expected.contains(&TAG))
                    .then_some(TAG);
                (
                    join(parent, Some(found)),
                    format!("unknown field `{found}`"),
                    tag.into_iter()
                        .chain(expected.iter().copied())
                        .collect::<Vec<_>>()
                        .join(", "),
                )
            }
            E::MissingStructField { field, .. } => (
                join(parent, Some(field)),
                format!("missing field `{field}` (this struct has no defaults)"),
                String::new(),
            ),
            E::DuplicateStructField { field, .. } => (
                join(parent, Some(field)),
                format!("field `{field}` is given twice"),
                "each field once".to_string(),
            ),
            E::NoSuchEnumVariant {
                expected,
                found,
                outer,
            } => {
                let what = enum_what(outer.as_deref());
                (
                    current,
                    format!("unknown {what} `{found}`"),
                    expected.join(", "),
                )
            }
            code => {
                let allowed = hint_for_path(&current, code)
                    .unwrap_or_else(|| hint_for_code(code, current.is_empty()));
                (current, code.to_string(), allowed)
            }
        };
        SceneError {
            path: path.to_path_buf(),
            line: p.line,
            column: p.col,
            field: if field.is_empty() {
                FILE_FIELD.to_string()
            } else {
                field
            },
            message,
            allowed,
        }
    }

    /// Places a semantic error at the field's name in the text; a field not in the text (a default)
    /// is placed at its nearest written ancestor, or 1:1.
    pub(super) fn field_error(&self, e: FieldError, path: &Path) -> SceneError {
        // A field of a list's element (`surface.regions[2].x_m`) is the element's occurrence of
        // the field's plain path: the elements' fields are written in order.
        let (plain, element) = element_field(&e.field);
        let found = self
            .fields
            .iter()
            .filter(|f| f.path == plain)
            .nth(element)
            .or_else(|| {
                // A driveline written in the old form: the field is where its old name is.
                let old = old_path(&plain)?;
                self.fields.iter().find(|f| f.path == old)
            });
        let (pos, default) = match found {
            Some(f) => (f.pos, false),
            None => {
                let mut anc = plain.as_str();
                let mut pos = Pos { line: 1, col: 1 };
                while let Some((head, _)) = anc.rsplit_once('.') {
                    anc = head;
                    let old = old_path(anc);
                    if let Some(f) = self
                        .fields
                        .iter()
                        .find(|f| f.path == anc || old.as_deref() == Some(f.path.as_str()))
                    {
                        pos = f.pos;
                        break;
                    }
                }
                (pos, true)
            }
        };
        SceneError {
            path: path.to_path_buf(),
            line: pos.line,
            column: pos.col,
            field: e.field,
            message: if default {
                format!("{} (default)", e.message)
            } else {
                e.message
            },
            allowed: e.allowed,
        }
    }
}

/// A field path with one list index in it (`surface.regions[2].x_m`) as its plain dotted path
/// (`surface.regions.x_m`) and the index (2); a path without one is itself, at index 0.
fn element_field(field: &str) -> (String, usize) {
    let Some((head, rest)) = field.split_once('[') else {
        return (field.to_string(), 0);
    };
    let Some((index, tail)) = rest.split_once(']') else {
        return (field.to_string(), 0);
    };
    match index.parse() {
        Ok(k) => (format!("{head}{tail}"), k),
        Err(_) => (field.to_string(), 0),
    }
}

/// Every field name token with its full dotted path.
fn field_paths(tokens: &[(Pos, Tok)]) -> Vec<FieldAt> {
    let mut out = Vec::new();
    let mut stack: Vec<Option<String>> = vec![None];
    for (p, t) in tokens {
        match t {
            Tok::Open => stack.push(None),
            Tok::Close => {
                if stack.len() > 1 {
                    stack.pop();
                }
            }
            Tok::Comma => {}
            Tok::Field(f) => {
                if let Some(top) = stack.last_mut() {
                    *top = Some(f.clone());
                }
                let path = stack
                    .iter()
                    .flatten()
                    .map(String::as_str)
                    .collect::<Vec<_>>()
                    .join(".");
                out.push(FieldAt { path, pos: *p });
            }
        }
    }
    out
}

/// Skips whitespace and comments from `i`; returns the next significant index (or the length).
pub(super) fn skip_trivia(ch: &[char], mut i: usize) -> usize {
    let n = ch.len();
    loop {
        if i >= n {
            return n;
        }
        let c = ch[i];
        let next = ch.get(i + 1).copied();
        if c.is_whitespace() {
            i += 1;
        } else if c == '/' && next == Some('/') {
            while i < n && ch[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            i = skip_block_comment(ch, i);
        } else {
            return i;
        }
    }
}

fn skip_block_comment(ch: &[char], mut i: usize) -> usize {
    let n = ch.len();
    let mut level = 0usize;
    while i < n {
        if ch[i] == '/' && ch.get(i + 1) == Some(&'*') {
            level += 1;
            i += 2;
        } else if ch[i] == '*' && ch.get(i + 1) == Some(&'/') {
            level = level.saturating_sub(1);
            i += 2;
            if level == 0 {
                return i;
            }
        } else {
            i += 1;
        }
    }
    n
}

/// From just after the opening quote: returns the index after the closing quote.
pub(super) fn skip_string(ch: &[char], mut i: usize) -> usize {
    while i < ch.len() {
        match ch[i] {
            '\\' => i += 2,
            '"' => return i + 1,
            _ => i += 1,
        }
    }
    ch.len()
}

/// `r"`, `r#"`, `br##"` ...: the index of the opening quote and the number of hashes.
fn raw_string_start(ch: &[char], i: usize) -> Option<(usize, usize)> {
    let mut j = i;
    if ch.get(j) == Some(&'b') {
        j += 1;
    }
    if ch.get(j) != Some(&'r') {
        return None;
    }
    j += 1;
    let mut hashes = 0;
    while ch.get(j) == Some(&'#') {
        hashes += 1;
        j += 1;
    }
    (ch.get(j) == Some(&'"')).then_some((j, hashes))
}

fn skip_raw_string(ch: &[char], mut i: usize, hashes: usize) -> usize {
    while i < ch.len() {
        if ch[i] == '"' && (1..=hashes).all(|k| ch.get(i + k) == Some(&'#')) {
            return i + 1 + hashes;
        }
        i += 1;
    }
    ch.len()
}

fn skip_char_literal(ch: &[char], i: usize) -> usize {
    // 'x' or '\n' or '\u{..}': up to the next quote, within a short distance.
    let mut j = i + 1;
    if ch.get(j) == Some(&'\\') {
        j += 2;
    } else {
        j += 1;
    }
    while j < ch.len() && j < i + 12 {
        if ch[j] == '\'' {
            return j + 1;
        }
        j += 1;
    }
    i + 1
}
