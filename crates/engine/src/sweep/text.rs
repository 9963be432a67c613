//! The plan file's text: a light lexer that knows where each field and list element is written,
//! and cuts inline base scenes out (they are read by the scene reader, with their own positions)
//! while keeping every other character at its line and column.

/// A 1-based line and column (in characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) struct Pos {
    pub line: usize,
    pub col: usize,
}

#[derive(Debug, Clone, PartialEq, Eq)]
enum Tok {
    /// An identifier followed by `:` (a field name).
    Field(String),
    Open,
    Close,
    Comma,
}

/// An inline base scene cut out of the plan: its text and where it starts.
#[derive(Debug, Clone)]
pub(super) struct InlineBase {
    pub text: String,
    pub start: Pos,
}

/// The lexed plan.
pub(super) struct PlanText {
    /// The text RON reads: inline bases replaced by `()` and blanks (newlines kept).
    pub blanked: String,
    chars: Vec<char>,
    pos: Vec<Pos>,
    /// (character index, token), in order; with the bracket depth before each.
    tokens: Vec<(usize, usize, Tok)>,
    /// The inline bases, in text order, by the character index of their `base` field.
    pub inline: Vec<(usize, InlineBase)>,
}

impl PlanText {
    pub(super) fn new(text: &str) -> Self {
        let first = lex(text);
        // Cut out inline bases: `base:` followed by anything but a string.
        let chars: Vec<char> = text.chars().collect();
        let mut blanked = chars.clone();
        let mut cuts = Vec::new();
        for &(i, depth, ref tok) in &first.tokens {
            if *tok != Tok::Field("base".to_string()) || !(depth == 1 || depth == 3) {
                continue;
            }
            let Some(colon) = (i..chars.len()).find(|&k| chars[k] == ':') else {
                continue;
            };
            let start = skip_trivia(&chars, colon + 1);
            if start >= chars.len() || chars[start] == '"' {
                continue;
            }
            // An optional struct name, then a bracketed group.
            let mut k = start;
            while k < chars.len() && (chars[k] == '_' || chars[k].is_alphanumeric()) {
                k += 1;
            }
            k = skip_trivia(&chars, k);
            if chars.get(k) != Some(&'(') {
                continue;
            }
            let end = matching_close(&chars, k);
            cuts.push((i, start, end));
        }
        let mut inline = Vec::new();
        for &(t, start, end) in &cuts {
            inline.push((
                t,
                InlineBase {
                    text: chars[start..end].iter().collect(),
                    start: first.pos[start],
                },
            ));
            // `()` and blanks, every newline kept: the rest of the text keeps its positions.
            for c in &mut blanked[start..end] {
                if *c != '\n' {
                    *c = ' ';
                }
            }
            blanked[start] = '(';
            if let Some(k) = (start + 1..end).find(|&k| blanked[k] != '\n') {
                blanked[k] = ')';
            }
        }
        let blanked: String = blanked.into_iter().collect();
        let second = lex(&blanked);
        Self {
            blanked,
            chars: second.chars,
            pos: second.pos,
            tokens: second.tokens,
            inline,
        }
    }

    /// The position of a character index.
    pub(super) fn at(&self, i: usize) -> Pos {
        self.pos[i.min(self.pos.len() - 1)]
    }

    /// The inline base scene written after the `base` field at character index `field`.
    pub(super) fn inline_base(&self, field: usize) -> Option<&InlineBase> {
        self.inline
            .iter()
            .find(|(k, _)| *k == field)
            .map(|(_, b)| b)
    }

    /// The `base` fields at the plan's top level (depth 1) and in blocks (depth 3), in text order:
    /// (their character index, their depth).
    pub(super) fn base_fields(&self) -> Vec<(usize, usize)> {
        self.tokens
            .iter()
            .filter(|(_, d, tok)| *tok == Tok::Field("base".to_string()) && (*d == 1 || *d == 3))
            .map(|(i, d, _)| (*i, *d))
            .collect()
    }

    /// Every `path:` field of a parameter, in text order: the index of the value after it.
    pub(super) fn parameter_paths(&self) -> Vec<usize> {
        self.tokens
            .iter()
            .filter(|(_, d, tok)| *tok == Tok::Field("path".to_string()) && (*d == 3 || *d == 5))
            .map(|(i, _, _)| self.value_after(*i))
            .collect()
    }

    /// The index of the value written after the field name at `i`.
    fn value_after(&self, i: usize) -> usize {
        let colon = (i..self.chars.len())
            .find(|&k| self.chars[k] == ':')
            .unwrap_or(i);
        skip_trivia(&self.chars, colon + 1)
    }

    /// Within the parameter whose `path` value is at `path_at`: the position of its form field
    /// `form` (`values`, `linear`, ...) and, with `element`, of that element of its list.
    pub(super) fn form_at(&self, path_at: usize, form: &str, element: Option<usize>) -> usize {
        // The parameter's own group: from its path to the close of its bracket.
        let Some(first) = self.tokens.iter().position(|(i, _, _)| *i >= path_at) else {
            return path_at;
        };
        let depth = self.tokens[first.saturating_sub(1)].1;
        let field = self.tokens[first..]
            .iter()
            .take_while(|(_, d, _)| *d >= depth)
            .find(|(_, d, tok)| *d == depth && *tok == Tok::Field(form.to_string()));
        let Some(&(fi, _, _)) = field else {
            return path_at;
        };
        let open = self.value_after(fi);
        let Some(k) = element else {
            return fi;
        };
        if self.chars.get(open) != Some(&'[') {
            return open;
        }
        // The k-th element: after k commas at the list's own depth.
        let Some(t0) = self.tokens.iter().position(|(i, _, _)| *i == open) else {
            return open;
        };
        let inner = self.tokens[t0].1 + 1;
        let mut commas = 0;
        let mut at = open + 1;
        for (i, d, tok) in &self.tokens[t0 + 1..] {
            if *d < inner || (*d == inner && *tok == Tok::Close) {
                break;
            }
            if commas == k {
                break;
            }
            if *d == inner && *tok == Tok::Comma {
                commas += 1;
                at = i + 1;
            }
        }
        skip_trivia(&self.chars, at)
    }

    /// The plan fields around position `p` (outermost first), for an error's field name.
    pub(super) fn fields_before(&self, p: Pos) -> String {
        let mut stack: Vec<Option<String>> = vec![None];
        for (i, _, tok) in &self.tokens {
            if self.pos[*i] >= p {
                break;
            }
            match tok {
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
        stack.into_iter().flatten().collect::<Vec<_>>().join(".")
    }
}

struct Lexed {
    chars: Vec<char>,
    pos: Vec<Pos>,
    tokens: Vec<(usize, usize, Tok)>,
}

fn lex(text: &str) -> Lexed {
    let ch: Vec<char> = text.chars().collect();
    let n = ch.len();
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
    let mut tokens = Vec::new();
    let mut depth = 0usize;
    let mut i = 0;
    while i < n {
        let c = ch[i];
        let start = i;
        match c {
            _ if c.is_whitespace() || (c == '/' && matches!(ch.get(i + 1), Some('/' | '*'))) => {
                i = skip_trivia(&ch, i).max(i + 1);
            }
            '"' => i = skip_string(&ch, i + 1),
            c if c == '_' || c.is_alphabetic() => {
                let mut j = i + 1;
                while j < n
                    && (ch[j] == '_' || ch[j] == '-' || ch[j] == '#' || ch[j].is_alphanumeric())
                {
                    j += 1;
                }
                let next = skip_trivia(&ch, j);
                if ch.get(next) == Some(&':') && ch.get(next + 1) != Some(&':') {
                    tokens.push((i, depth, Tok::Field(ch[i..j].iter().collect())));
                }
                i = j;
            }
            '(' | '[' | '{' => {
                tokens.push((i, depth, Tok::Open));
                depth += 1;
                i += 1;
            }
            ')' | ']' | '}' => {
                depth = depth.saturating_sub(1);
                tokens.push((i, depth, Tok::Close));
                i += 1;
            }
            ',' => {
                tokens.push((i, depth, Tok::Comma));
                i += 1;
            }
            _ => i += 1,
        }
        if i <= start {
            i = start + 1;
        }
    }
    Lexed {
        chars: ch,
        pos,
        tokens,
    }
}

/// Skips whitespace and comments from `i`; returns the next significant index (or the length).
fn skip_trivia(ch: &[char], mut i: usize) -> usize {
    let n = ch.len();
    while i < n {
        if ch[i].is_whitespace() {
            i += 1;
        } else if ch[i] == '/' && ch.get(i + 1) == Some(&'/') {
            while i < n && ch[i] != '\n' {
                i += 1;
            }
        } else if ch[i] == '/' && ch.get(i + 1) == Some(&'*') {
            let mut level = 0usize;
            while i < n {
                if ch[i] == '/' && ch.get(i + 1) == Some(&'*') {
                    level += 1;
                    i += 2;
                } else if ch[i] == '*' && ch.get(i + 1) == Some(&'/') {
                    level = level.saturating_sub(1);
                    i += 2;
                    if level == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else {
            break;
        }
    }
    i.min(n)
}

/// From just after an opening quote: the index after the closing quote.
fn skip_string(ch: &[char], mut i: usize) -> usize {
    while i < ch.len() {
        match ch[i] {
            '\\' => i += 2,
            '"' => return i + 1,
            _ => i += 1,
        }
    }
    ch.len()
}

/// From an opening bracket: the index after its matching close (or the end of the text).
fn matching_close(ch: &[char], open: usize) -> usize {
    let mut depth = 0usize;
    let mut i = open;
    while i < ch.len() {
        match ch[i] {
            '"' => {
                i = skip_string(ch, i + 1);
                continue;
            }
            '/' if matches!(ch.get(i + 1), Some('/' | '*')) => {
                i = skip_trivia(ch, i);
                continue;
            }
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => {
                depth = depth.saturating_sub(1);
                if depth == 0 {
                    return i + 1;
                }
            }
            _ => {}
        }
        i += 1;
    }
    ch.len()
}
