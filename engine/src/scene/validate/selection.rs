//! Selections of blocks (`select = { … }`) in loads and events.

use super::*;

pub(super) fn selection(c: &Checker, s: &RawSelect, p: &[Seg]) -> R<Selection> {
    let sub = |k: &str| {
        let mut v = p.to_vec();
        v.push(Seg::Key(k.into()));
        v
    };
    let kind = match &s.kind {
        None => None,
        Some(k) => Some(
            MemberKind::ALL
                .into_iter()
                .find(|m| m.name() == k)
                .ok_or_else(|| {
                    c.err(
                        &sub("kind"),
                        format!(
                            "unknown member kind `{k}`: use column, beam, joint, slab or foundation"
                        ),
                    )
                })?,
        ),
    };
    let storeys = match (s.storey, &s.storeys) {
        (Some(_), Some(_)) => {
            return Err(c.err(&sub("storeys"), "give `storey` or `storeys`, not both"));
        }
        (Some(st), None) => Some(vec![st]),
        (None, Some(v)) => Some(v.clone()),
        (None, None) => None,
    };
    let end = match s.end.as_deref() {
        None => None,
        Some("bottom" | "start") => Some(MemberEnd::Bottom),
        Some("top" | "end") => Some(MemberEnd::Top),
        Some(other) => {
            return Err(c.err(
                &sub("end"),
                format!("unknown end `{other}`: use \"bottom\" or \"top\""),
            ));
        }
    };
    let sel = Selection {
        kind,
        storeys,
        grid: s.grid,
        line_x: s.line_x,
        line_y: s.line_y,
        blocks: s.blocks.clone(),
        end,
        origin: c.origin(p),
    };
    if sel.kind.is_none()
        && sel.storeys.is_none()
        && sel.grid.is_none()
        && sel.line_x.is_none()
        && sel.line_y.is_none()
        && sel.blocks.is_none()
    {
        return Err(c.err(
            p,
            "an empty selection would select every block; name a kind, storey, grid line or blocks",
        ));
    }
    Ok(sel)
}
