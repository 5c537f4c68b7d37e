//! Tells a scene file from the other files rubble reads, so that a recording
//! or a binary given where a scene is expected gets a message saying so rather
//! than a UTF-8 decoding error.

/// The 8-byte signature at the start of every HDF5 file (a recording).
pub const HDF5_SIGNATURE: &[u8; 8] = b"\x89HDF\r\n\x1a\n";

/// The text of a scene file, or why these bytes are not one.
pub fn scene_text(bytes: Vec<u8>) -> Result<String, String> {
    if bytes.starts_with(HDF5_SIGNATURE) {
        return Err("this is an HDF5 file (a recording?), not a scene: \
             a scene is a TOML text file; open recordings with `rubble inspect` or `rubble view`"
            .into());
    }
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "not a text file (invalid UTF-8 at byte {}): a scene is a TOML text file",
            e.utf8_error().valid_up_to()
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_recording_or_binary_is_named_as_such() {
        let mut h5 = HDF5_SIGNATURE.to_vec();
        h5.extend([0, 0, 0]);
        assert!(scene_text(h5).unwrap_err().contains("HDF5 file"));
        let e = scene_text(vec![b'a', 0xff, b'b']).unwrap_err();
        assert!(e.contains("invalid UTF-8 at byte 1"), "{e}");
        assert_eq!(scene_text(b"[scene]".to_vec()).unwrap(), "[scene]");
    }
}
