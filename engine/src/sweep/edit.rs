//! Scene keys set by dotted path (`frame.blocks_per_column`,
//! `events[0].at_s`, `ground_motion.x`) in the base scene's text, keeping the
//! rest of the text (and so the scene's line numbers) as it was.

use toml_edit::{DocumentMut, Item, Table, TableLike, Value};

pub use crate::scene::locate::Seg;
use crate::scene::locate::path_string;

/// The segments of a dotted path: keys separated by dots, array indices in
/// brackets; `None` for an empty key, an unclosed bracket or a bad index.
pub fn parse_path(text: &str) -> Option<Vec<Seg>> {
    let mut out = Vec::new();
    for part in text.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if key.is_empty() {
            return None;
        }
        out.push(Seg::Key(key.to_string()));
        while let Some(r) = rest.strip_prefix('[') {
            let end = r.find(']')?;
            out.push(Seg::Index(r[..end].parse().ok()?));
            rest = &r[end + 1..];
        }
        if !rest.is_empty() {
            return None;
        }
    }
    (!out.is_empty()).then_some(out)
}

/// The value as an editable TOML value (tables become inline tables).
pub fn to_edit(v: &toml::Value) -> Value {
    match v {
        toml::Value::String(s) => Value::from(s.as_str()),
        toml::Value::Integer(i) => Value::from(*i),
        toml::Value::Float(f) => Value::from(*f),
        toml::Value::Boolean(b) => Value::from(*b),
        // Scenes take no dates: kept as text, which the scene then refuses.
        toml::Value::Datetime(d) => Value::from(d.to_string()),
        toml::Value::Array(a) => Value::Array(a.iter().map(to_edit).collect()),
        toml::Value::Table(t) => {
            let mut it = toml_edit::InlineTable::new();
            for (k, v) in t {
                it.insert(k.as_str(), to_edit(v));
            }
            Value::InlineTable(it)
        }
    }
}

/// Sets `path` to `value` in the document, creating missing top-level
/// tables; an index must name an element that exists. Errors say which part
/// of the path is wrong.
pub fn set(doc: &mut DocumentMut, path: &[Seg], value: Value) -> Result<(), String> {
    set_table(doc.as_table_mut(), path, path, value, true)
}

/// Removes `table.key` when present.
pub fn remove(doc: &mut DocumentMut, table: &str, key: &str) {
    if let Some(t) = doc.get_mut(table).and_then(|t| t.as_table_like_mut()) {
        t.remove(key);
    }
}

fn set_table(
    t: &mut dyn TableLike,
    path: &[Seg],
    full: &[Seg],
    value: Value,
    create: bool,
) -> Result<(), String> {
    let Some((seg, rest)) = path.split_first() else {
        return Err("an empty key".into());
    };
    let Seg::Key(k) = seg else {
        return Err(format!("`{}` is a table, not an array", at(full, path)));
    };
    if rest.is_empty() {
        t.insert(k, Item::Value(value));
        return Ok(());
    }
    if t.get(k).is_none() {
        if !create {
            return Err(missing(full, rest));
        }
        let mut new = Table::new();
        new.set_implicit(true);
        t.insert(k, Item::Table(new));
    }
    let item = t.get_mut(k).ok_or_else(|| missing(full, rest))?;
    set_item(item, rest, full, value)
}

fn set_item(item: &mut Item, path: &[Seg], full: &[Seg], value: Value) -> Result<(), String> {
    match item {
        Item::Table(t) => set_table(t, path, full, value, false),
        Item::Value(v) => set_value(v, path, full, value),
        Item::ArrayOfTables(a) => {
            let (Some(Seg::Index(i)), rest) = (path.first(), &path[1..]) else {
                return Err(format!("`{}` is an array: give an index", at(full, path)));
            };
            let len = a.len();
            let t = a.get_mut(*i).ok_or_else(|| out_of(full, path, len))?;
            if rest.is_empty() {
                return Err(format!(
                    "`{}` is a table of an array of tables: set its keys, or the whole array",
                    at(full, &path[1..])
                ));
            }
            set_table(t, rest, full, value, false)
        }
        Item::None => Err(missing(full, path)),
    }
}

fn set_value(v: &mut Value, path: &[Seg], full: &[Seg], value: Value) -> Result<(), String> {
    let (seg, rest) = path.split_first().ok_or("an empty key")?;
    match (v, seg) {
        (Value::InlineTable(t), Seg::Key(_)) => set_table(t, path, full, value, false),
        (Value::Array(a), Seg::Index(i)) => {
            let len = a.len();
            let e = a.get_mut(*i).ok_or_else(|| out_of(full, path, len))?;
            if rest.is_empty() {
                *e = value;
                Ok(())
            } else {
                set_value(e, rest, full, value)
            }
        }
        _ => Err(format!(
            "`{}` is a value: it has no key or index `{}`",
            at(full, path),
            path_string(std::slice::from_ref(seg))
        )),
    }
}

/// The part of `full` before `rest`.
fn at(full: &[Seg], rest: &[Seg]) -> String {
    path_string(&full[..full.len() - rest.len()])
}

fn missing(full: &[Seg], rest: &[Seg]) -> String {
    let n = full.len() - rest.len() + 1;
    format!(
        "`{}` does not exist in the base scene",
        path_string(&full[..n.min(full.len())])
    )
}

fn out_of(full: &[Seg], path: &[Seg], len: usize) -> String {
    format!(
        "`{}` is past the end: the base scene has {len} element(s) there",
        path_string(&full[..=full.len() - path.len()])
    )
}
