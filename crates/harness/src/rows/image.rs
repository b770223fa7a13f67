//! Error images: the encoded PNGs and the rows of `images.csv`.

use serde::{Deserialize, Serialize};

/// One encoded image.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    /// The case.
    pub case: String,
    /// The surface.
    pub surface: String,
    /// The camera.
    pub camera: String,
    /// File stem under `images/`.
    pub file: String,
    /// Its title.
    pub title: String,
    /// The PNG.
    pub png: Vec<u8>,
}

/// A row of `images.csv` (the PNGs themselves are `images/<file>.png`).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ImageRow {
    /// The case.
    pub case: String,
    /// The surface.
    pub surface: String,
    /// The camera.
    pub camera: String,
    /// The PNG's file under `images/`.
    pub file: String,
    /// Its title.
    pub title: String,
}

pub(crate) const IMAGE_COLUMNS: [&str; 5] = ["case", "surface", "camera", "file", "title"];

impl From<&Image> for ImageRow {
    fn from(i: &Image) -> ImageRow {
        ImageRow {
            case: i.case.clone(),
            surface: i.surface.clone(),
            camera: i.camera.clone(),
            file: i.file.clone(),
            title: i.title.clone(),
        }
    }
}

/// A file stem from names: letters, digits and `._-@=` kept, anything else `_`, at most
/// 150 characters (the names themselves stay as they are in the CSV files).
pub fn file_stem(s: &str) -> String {
    let mut out: String = s.chars().take(150).map(|c| if c.is_ascii_alphanumeric() || "._-@=".contains(c) { c } else { '_' }).collect();
    while out.contains("..") {
        out = out.replace("..", "_.");
    }
    if out.starts_with('.') || out.is_empty() {
        out.insert(0, '_');
    }
    out
}
