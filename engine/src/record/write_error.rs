//! Turns an HDF5 error into a message a user can act on.
//!
//! The library reports a failed write on its outermost frame as "can't write
//! data" and puts the operating system's reason ("No space left on device",
//! "Disk quota exceeded", ...) deep in its error stack; the reason is what the
//! user needs, so it leads the message.

/// The operating system's reason for the failure when the stack holds one, then
/// the library's own description.
pub fn describe(e: &hdf5::Error) -> String {
    let hdf5::Error::HDF5(stack) = e else {
        return e.to_string();
    };
    let Ok(frames) = stack.clone().expand() else {
        return e.to_string();
    };
    let reason = frames.iter().find_map(|f| os_reason(f.desc()));
    let top = frames
        .top()
        .map_or_else(|| e.to_string(), |f| f.description().to_owned());
    match reason {
        Some(reason) => format!("{reason} (HDF5: {top})"),
        None => e.to_string(),
    }
}

/// `error message = 'No space left on device'` in a driver frame, as
/// "no space left on device".
fn os_reason(desc: &str) -> Option<String> {
    const KEY: &str = "error message = '";
    let start = desc.find(KEY)? + KEY.len();
    let len = desc[start..].find('\'')?;
    let msg = &desc[start..start + len];
    let mut chars = msg.chars();
    let first = chars.next()?;
    Some(first.to_lowercase().chain(chars).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reason_is_taken_from_a_driver_frame() {
        let desc = "file write failed: time = Tue, filename = 'x.h5', file descriptor = 5, \
                    errno = 28, error message = 'No space left on device', buf = 0x1";
        assert_eq!(os_reason(desc).as_deref(), Some("no space left on device"));
        assert_eq!(os_reason("can't write data"), None);
    }
}
