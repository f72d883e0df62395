//! Finds the line and column of the value at a JSON path in the raw text, so
//! that domain errors point at the file like parse errors do. A small
//! scanner over already-valid JSON: it never fails, it returns `None` when the
//! path is not present (e.g. a defaulted field).

use crate::error::{JsonPath, PathStep};

/// 1-based (line, column) of the value at `path` in `text`.
pub fn locate(text: &str, path: &JsonPath) -> Option<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut pos = skip_ws(bytes, 0);
    for step in &path.0 {
        pos = match step {
            PathStep::Key(k) => find_key(bytes, pos, k)?,
            PathStep::Index(i) => find_index(bytes, pos, *i)?,
        };
    }
    Some(line_col(text, pos))
}

fn line_col(text: &str, pos: usize) -> (usize, usize) {
    let before = &text[..pos];
    let line = before.matches('\n').count() + 1;
    let column = before.rfind('\n').map_or(pos, |nl| pos - nl - 1) + 1;
    (line, column)
}

fn skip_ws(b: &[u8], mut i: usize) -> usize {
    while i < b.len() && b[i].is_ascii_whitespace() {
        i += 1;
    }
    i
}

/// End (exclusive) of the string starting at the quote at `i`.
fn skip_string(b: &[u8], mut i: usize) -> usize {
    i += 1;
    while i < b.len() {
        match b[i] {
            b'\\' => i += 2,
            b'"' => return i + 1,
            _ => i += 1,
        }
    }
    i
}

/// End (exclusive) of the value starting at `i`.
fn skip_value(b: &[u8], i: usize) -> usize {
    match b.get(i) {
        Some(b'"') => skip_string(b, i),
        Some(b'{') | Some(b'[') => {
            let mut depth = 0usize;
            let mut j = i;
            while j < b.len() {
                match b[j] {
                    b'"' => {
                        j = skip_string(b, j);
                        continue;
                    }
                    b'{' | b'[' => depth += 1,
                    b'}' | b']' => {
                        depth -= 1;
                        if depth == 0 {
                            return j + 1;
                        }
                    }
                    _ => {}
                }
                j += 1;
            }
            j
        }
        _ => {
            let mut j = i;
            while j < b.len() && !matches!(b[j], b',' | b'}' | b']') && !b[j].is_ascii_whitespace()
            {
                j += 1;
            }
            j
        }
    }
}

fn find_key(b: &[u8], obj: usize, key: &str) -> Option<usize> {
    if b.get(obj) != Some(&b'{') {
        return None;
    }
    let mut i = skip_ws(b, obj + 1);
    while i < b.len() && b[i] == b'"' {
        let end = skip_string(b, i);
        let name = std::str::from_utf8(&b[i + 1..end - 1]).ok()?;
        i = skip_ws(b, end);
        if b.get(i) != Some(&b':') {
            return None;
        }
        let value = skip_ws(b, i + 1);
        if name == key {
            return Some(value);
        }
        i = skip_ws(b, skip_value(b, value));
        if b.get(i) == Some(&b',') {
            i = skip_ws(b, i + 1);
        }
    }
    None
}

fn find_index(b: &[u8], arr: usize, index: usize) -> Option<usize> {
    if b.get(arr) != Some(&b'[') {
        return None;
    }
    let mut i = skip_ws(b, arr + 1);
    for n in 0.. {
        if i >= b.len() || b[i] == b']' {
            return None;
        }
        if n == index {
            return Some(i);
        }
        i = skip_ws(b, skip_value(b, i));
        if b.get(i) == Some(&b',') {
            i = skip_ws(b, i + 1);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_nested_values() {
        let text = "{\n  \"a\": [1, {\"b\": \"x,]\"}, 3],\n  \"c\": {\"d\": -2.5}\n}";
        let p = JsonPath::default().key("c").key("d");
        assert_eq!(locate(text, &p), Some((3, 14)));
        let p = JsonPath::default().key("a").index(2);
        assert_eq!(locate(text, &p), Some((2, 26)));
        let p = JsonPath::default().key("a").index(1).key("b");
        assert_eq!(locate(text, &p), Some((2, 18)));
        assert_eq!(locate(text, &JsonPath::default().key("zz")), None);
        assert_eq!(locate(text, &JsonPath::default().key("a").index(7)), None);
    }
}
