//! `cargo xtask render [DIR]... [--out DIR] [--scale S]`: every SVG in `docs/figures/` (and in
//! each given directory) rasterized to PNG with resvg, with the system's fonts, so that a
//! person can look at the figures quickly (an image viewer, a pull-request comment). The PNGs
//! go to `target/render/<directory name>/<figure>.png`; nothing under version control is
//! written.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use resvg::{tiny_skia, usvg};

/// Arguments of `cargo xtask render`.
#[derive(Debug, clap::Args)]
pub(crate) struct RenderArgs {
    /// Directories whose `*.svg` files are rendered, besides docs/figures (for example
    /// target/reproduce, or the --out of `mecanum simulate --plot`).
    #[arg(value_name = "DIR")]
    dirs: Vec<PathBuf>,
    /// Where the PNGs go (default: target/render under the workspace root).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Pixels per nominal SVG pixel (2: sharp on a high-density screen).
    #[arg(long, default_value_t = 2.0)]
    scale: f32,
}

/// The `*.svg` files directly in `dir`, sorted by name.
fn svg_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let entries = std::fs::read_dir(dir)
        .with_context(|| format!("reading the directory {}", dir.display()))?;
    let mut files = Vec::new();
    for entry in entries {
        let path = entry
            .with_context(|| format!("reading the directory {}", dir.display()))?
            .path();
        if path.extension().is_some_and(|e| e == "svg") {
            files.push(path);
        }
    }
    files.sort();
    Ok(files)
}

/// `svg` (the file's text) as PNG bytes at `scale` pixels per nominal pixel.
fn rasterize(svg: &[u8], scale: f32, fonts: &usvg::Options<'_>, name: &Path) -> Result<Vec<u8>> {
    let tree = usvg::Tree::from_data(svg, fonts)
        .with_context(|| format!("{}: not a valid SVG", name.display()))?;
    let size = tree.size();
    // Sizes of this project's figures are a few hundred pixels: the products fit in u32.
    let (w, h) = (
        (size.width() * scale).ceil() as u32,
        (size.height() * scale).ceil() as u32,
    );
    let Some(mut pixmap) = tiny_skia::Pixmap::new(w, h) else {
        bail!("{}: cannot render at {w} × {h} pixels", name.display());
    };
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .with_context(|| format!("{}: encoding the PNG", name.display()))
}

/// Sans-serif families tried for the figures' generic `sans-serif`, in order: usvg maps it to
/// Arial, which a Linux machine seldom has (text would then be left out).
const SANS_SERIF: [&str; 5] = [
    "DejaVu Sans",
    "Liberation Sans",
    "Noto Sans",
    "Arial",
    "Helvetica",
];

/// Loads the system's fonts and maps `sans-serif` to the first of [`SANS_SERIF`] installed.
fn load_fonts(options: &mut usvg::Options<'_>) {
    let fonts = options.fontdb_mut();
    fonts.load_system_fonts();
    let installed = |family: &str| {
        fonts
            .faces()
            .any(|face| face.families.iter().any(|(name, _)| name == family))
    };
    if let Some(family) = SANS_SERIF.into_iter().find(|f| installed(f)) {
        fonts.set_sans_serif_family(family);
    } else {
        eprintln!(
            "warning: none of {SANS_SERIF:?} is installed: text may be missing from the PNGs"
        );
    }
}

/// Runs `cargo xtask render`.
pub(crate) fn render(args: &RenderArgs, root: &Path) -> Result<()> {
    if !(args.scale.is_finite() && args.scale > 0.0 && args.scale <= 8.0) {
        bail!("--scale {}: expected a number in (0, 8]", args.scale);
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| root.join("target").join("render"));
    let mut options = usvg::Options::default();
    load_fonts(&mut options);
    let dirs = std::iter::once(root.join("docs").join("figures")).chain(args.dirs.iter().cloned());
    let mut rendered = 0;
    for dir in dirs {
        let files = svg_files(&dir)?;
        if files.is_empty() {
            bail!("{}: no .svg file to render", dir.display());
        }
        let sub = dir
            .file_name()
            .map_or_else(|| PathBuf::from("figures"), PathBuf::from);
        let target = out.join(sub);
        std::fs::create_dir_all(&target)
            .with_context(|| format!("creating {}", target.display()))?;
        for file in files {
            let svg =
                std::fs::read(&file).with_context(|| format!("reading {}", file.display()))?;
            let png = rasterize(&svg, args.scale, &options, &file)?;
            let stem = file.file_stem().unwrap_or_default();
            let png_path = target.join(stem).with_extension("png");
            mecanum_output::write_atomically(&png_path, &png)
                .with_context(|| format!("writing {}", png_path.display()))?;
            println!("{} -> {}", file.display(), png_path.display());
            rendered += 1;
        }
    }
    println!("rendered {rendered} figures into {}", out.display());
    Ok(())
}
