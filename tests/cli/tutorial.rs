//! docs/tutorial.md, run as written: its ```toml FILE blocks are appended to
//! FILE in an empty folder, in order, and its ```sh blocks run there with
//! `rubble` on PATH, so the tutorial cannot drift from the program.

use std::path::Path;
use std::process::Command;

/// A fenced block of the tutorial: its info string and its text.
struct Block {
    info: String,
    text: String,
    line: usize,
}

fn blocks(markdown: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut open: Option<Block> = None;
    for (k, line) in markdown.lines().enumerate() {
        match (&mut open, line.strip_prefix("```")) {
            (None, Some(info)) => {
                open = Some(Block {
                    info: info.trim().to_string(),
                    text: String::new(),
                    line: k + 1,
                })
            }
            (Some(_), Some(_)) => out.push(open.take().unwrap()),
            (Some(b), None) => {
                b.text.push_str(line);
                b.text.push('\n');
            }
            (None, None) => {}
        }
    }
    assert!(open.is_none(), "unclosed fenced block");
    out
}

#[test]
fn tutorial_runs_as_written() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = std::fs::read_to_string(root.join("docs/tutorial.md")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let bin = Path::new(env!("CARGO_BIN_EXE_rubble")).parent().unwrap();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let (mut files, mut commands) = (0, 0);
    for b in blocks(&doc) {
        let mut words = b.info.split_whitespace();
        match (words.next(), words.next()) {
            (Some("toml"), Some(file)) => {
                use std::io::Write as _;
                let mut f = std::fs::OpenOptions::new()
                    .create(true)
                    .append(true)
                    .open(dir.path().join(file))
                    .unwrap();
                f.write_all(b.text.as_bytes()).unwrap();
                files += 1;
            }
            (Some("sh"), _) => {
                let res = Command::new("bash")
                    .args(["-euo", "pipefail", "-c", &b.text])
                    .current_dir(dir.path())
                    .env("PATH", &path)
                    .output()
                    .unwrap();
                assert!(
                    res.status.success(),
                    "docs/tutorial.md line {}:\n{}\nstdout:\n{}\nstderr:\n{}",
                    b.line,
                    b.text,
                    String::from_utf8_lossy(&res.stdout),
                    String::from_utf8_lossy(&res.stderr)
                );
                commands += 1;
            }
            _ => {}
        }
    }
    assert!(
        files >= 3 && commands >= 5,
        "{files} scene blocks, {commands} command blocks"
    );
}
