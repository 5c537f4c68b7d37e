//! Finds where a dotted key path sits in the scene text, for error messages.

use toml_edit::{Document, Item};

/// Line and column (1-based) of a byte offset.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

/// One step of a key path: a table key or an array index.
#[derive(Clone, Debug)]
pub enum Seg {
    Key(String),
    Index(usize),
}

pub fn path_string(path: &[Seg]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Seg::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// Byte offset of the deepest part of `path` present in the document: the key
/// itself when found, else its nearest ancestor.
pub fn offset_of(doc: &Document<String>, path: &[Seg]) -> Option<usize> {
    let mut best = None;
    step(doc.as_item(), path, &mut best);
    best
}

fn step(item: &Item, path: &[Seg], best: &mut Option<usize>) {
    let Some((seg, rest)) = path.split_first() else {
        return;
    };
    match seg {
        Seg::Key(k) => {
            let Some(t) = item.as_table_like() else {
                return;
            };
            if let Some((key, value)) = t.get_key_value(k) {
                *best = key.span().map(|s| s.start).or(*best);
                step(value, rest, best);
            }
        }
        Seg::Index(i) => match item {
            Item::ArrayOfTables(a) => {
                if let Some(t) = a.get(*i) {
                    *best = t.span().map(|s| s.start).or(*best);
                    if let Some((Seg::Key(k), rest)) = rest.split_first()
                        && let Some((key, value)) = t.get_key_value(k)
                    {
                        *best = key.span().map(|s| s.start).or(*best);
                        step(value, rest, best);
                    }
                }
            }
            Item::Value(v) => {
                if let Some(e) = v.as_array().and_then(|a| a.get(*i)) {
                    *best = e.span().map(|s| s.start).or(*best);
                }
            }
            _ => {}
        },
    }
}
