//! MP4 movies of a rendered series, encoded by the `ffmpeg` program when it is
//! installed (it is not a dependency: without it the movie is skipped, and says so).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// What became of a requested movie.
#[derive(Debug, PartialEq)]
pub enum MovieOutcome {
    Written(PathBuf),
    /// `ffmpeg` was not found on PATH; nothing was written.
    NoEncoder,
}

#[derive(Debug, thiserror::Error)]
#[error("ffmpeg could not encode {path}: {message}")]
pub struct MovieError {
    pub path: PathBuf,
    pub message: String,
}

/// Encodes `dir/frame_00000.png`, ... into `dir/series.mp4` (H.264, yuv420p so
/// common players read it) at `fps` frames per second.
pub fn encode_series(dir: &Path, fps: f64) -> Result<MovieOutcome, MovieError> {
    let out = dir.join("series.mp4");
    let fps = if fps.is_finite() && fps > 0.0 {
        fps
    } else {
        10.0
    };
    let result = Command::new("ffmpeg")
        .args(["-y", "-loglevel", "error", "-framerate"])
        .arg(format!("{fps:.3}"))
        .arg("-i")
        .arg(dir.join("frame_%05d.png"))
        // H.264 in yuv420p needs even sizes.
        .args([
            "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2",
            "-pix_fmt",
            "yuv420p",
        ])
        .arg(&out)
        .stdin(Stdio::null())
        .output();
    match result {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(MovieOutcome::NoEncoder),
        Err(e) => Err(MovieError {
            path: out,
            message: e.to_string(),
        }),
        Ok(o) if !o.status.success() => Err(MovieError {
            path: out,
            message: String::from_utf8_lossy(&o.stderr).trim().to_owned(),
        }),
        Ok(_) => Ok(MovieOutcome::Written(out)),
    }
}
