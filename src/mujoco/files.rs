//! The files an MJCF model is read from, for its SHA-256: the file itself, every
//! `<include file>` (recursively; relative to the main file's folder, as MuJoCo resolves
//! them), and the asset files its `<mesh>`, `<texture>`, `<hfield>` and `<skin>` elements
//! name (relative to the compiler's `meshdir` or `texturedir`, else its `assetdir`, else the
//! main file's folder, as MuJoCo resolves them). An edited included file or mesh is then
//! another model.

use crate::error::{Error, Result};
use quick_xml::events::{BytesStart, Event};
use std::path::{Path, PathBuf};

/// Includes nested deeper than this are refused (MuJoCo refuses an include cycle).
const MAX_DEPTH: usize = 32;

/// What one pass over the model's XML found, in document order.
#[derive(Default)]
struct Found {
    /// The included files, resolved.
    includes: Vec<PathBuf>,
    /// Asset files as named: (kind of asset directory, file).
    assets: Vec<(AssetDir, String)>,
    /// The compiler's meshdir, texturedir and assetdir (the last one given).
    meshdir: Option<String>,
    texturedir: Option<String>,
    assetdir: Option<String>,
}

/// Which compiler directory an asset's file is relative to.
#[derive(Clone, Copy)]
enum AssetDir {
    Mesh,
    Texture,
}

/// The files MuJoCo reads for the MJCF `main`: `main` first, then its includes and asset
/// files in document order (each once).
pub fn model_files(main: &Path) -> Result<Vec<PathBuf>> {
    let folder = main.parent().unwrap_or(Path::new("")).to_path_buf();
    let mut found = Found::default();
    scan(main, &folder, &mut found, 0)?;
    let dir = |own: &Option<String>| {
        let d = own.as_ref().or(found.assetdir.as_ref());
        d.map_or(folder.clone(), |d| folder.join(d))
    };
    let (meshes, textures) = (dir(&found.meshdir), dir(&found.texturedir));
    let mut files = vec![main.to_path_buf()];
    files.extend(found.includes.iter().cloned());
    for (kind, file) in &found.assets {
        let base = match kind {
            AssetDir::Mesh => &meshes,
            AssetDir::Texture => &textures,
        };
        files.push(base.join(file));
    }
    let mut seen = std::collections::HashSet::new();
    files.retain(|f| seen.insert(f.clone()));
    Ok(files)
}

/// One file's elements into `found`, its includes scanned in place.
fn scan(file: &Path, folder: &Path, found: &mut Found, depth: usize) -> Result<()> {
    let refused = |message: String| Error::ModelXml {
        path: file.to_path_buf(),
        message,
    };
    if depth > MAX_DEPTH {
        return Err(refused(format!("includes nested deeper than {MAX_DEPTH}")));
    }
    let text = std::fs::read_to_string(file).map_err(crate::error::io(file))?;
    let mut reader = quick_xml::Reader::from_str(&text);
    loop {
        match reader.read_event() {
            Ok(Event::Start(e) | Event::Empty(e)) => element(&e, folder, found, depth)?,
            Ok(Event::Eof) => return Ok(()),
            Ok(_) => {}
            Err(e) => return Err(refused(e.to_string())),
        }
    }
}

/// An element: an include is scanned, an asset's file noted, the compiler's folders kept.
fn element(e: &BytesStart, folder: &Path, found: &mut Found, depth: usize) -> Result<()> {
    let attr = |name: &str| {
        e.try_get_attribute(name)
            .ok()
            .flatten()
            .and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()))
    };
    match e.name().as_ref() {
        b"include" => {
            if let Some(f) = attr("file") {
                let included = folder.join(f);
                found.includes.push(included.clone());
                scan(&included, folder, found, depth + 1)?;
            }
        }
        b"compiler" => {
            found.meshdir = attr("meshdir").or(found.meshdir.take());
            found.texturedir = attr("texturedir").or(found.texturedir.take());
            found.assetdir = attr("assetdir").or(found.assetdir.take());
        }
        b"mesh" | b"hfield" | b"skin" => {
            if let Some(f) = attr("file") {
                found.assets.push((AssetDir::Mesh, f));
            }
        }
        b"texture" => {
            // a texture's file, or its six cube faces
            let faces = [
                "file",
                "fileright",
                "fileleft",
                "fileup",
                "filedown",
                "filefront",
                "fileback",
            ];
            for f in faces.iter().filter_map(|a| attr(a)) {
                found.assets.push((AssetDir::Texture, f));
            }
        }
        _ => {}
    }
    Ok(())
}
