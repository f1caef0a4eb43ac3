//! A figure's layout: member pictures (the maps `grainbox run` writes) tiled in rows
//! under a title, each in a frame with its caption above it.

use std::path::{Path, PathBuf};

use plotters::prelude::*;
use serde::Serialize;

use crate::cli::CliError;
use crate::cli::plot::{FG, GRID, MUTED, drawing, render, save, text};

/// Height of the title strip, px.
const TITLE_H: u32 = 64;
/// Height of a caption above a tile, px.
const CAPTION_H: u32 = 26;
/// Space between tiles and around them, px.
const GUTTER: u32 = 14;
/// Colour of the tiles' frames; the layout test looks for it.
pub const FRAME: RGBColor = GRID;

/// One panel of a figure: a picture and its caption.
pub struct Tile {
    /// The picture (PNG).
    pub image: PathBuf,
    /// One line above it.
    pub caption: String,
}

/// Where a tile went: its frame's rectangle in the figure, px, and its caption.
#[derive(Clone, Debug, Serialize)]
pub struct Placed {
    /// Left edge, px.
    pub x: u32,
    /// Top edge, px.
    pub y: u32,
    /// Width, px.
    pub w: u32,
    /// Height, px.
    pub h: u32,
    /// The caption.
    pub caption: String,
}

/// Tiles `tiles` in rows of `cols` under `title` (and `subtitle`, muted) and writes the
/// figure to `path`; returns where each tile went. Every cell of the grid has the size of
/// the largest picture; a picture sits at its cell's top left.
pub fn compose(
    path: &Path,
    title: &str,
    subtitle: &str,
    tiles: &[Tile],
    cols: usize,
) -> Result<Vec<Placed>, CliError> {
    let images = tiles
        .iter()
        .map(|t| {
            image::open(&t.image)
                .map(|i| i.to_rgb8())
                .map_err(|e| CliError::Io(format!("cannot read {}: {e}", t.image.display())))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let cols = cols.max(1);
    let rows = tiles.len().div_ceil(cols).max(1);
    let cw = images
        .iter()
        .map(image::RgbImage::width)
        .max()
        .unwrap_or(200)
        + 2;
    let ch = images
        .iter()
        .map(image::RgbImage::height)
        .max()
        .unwrap_or(200)
        + 2;
    let w = GUTTER + cols as u32 * (cw + GUTTER);
    let h = TITLE_H + rows as u32 * (CAPTION_H + ch + GUTTER);
    let placed: Vec<Placed> = tiles
        .iter()
        .enumerate()
        .map(|(k, t)| {
            let (r, c) = ((k / cols) as u32, (k % cols) as u32);
            Placed {
                x: GUTTER + c * (cw + GUTTER),
                y: TITLE_H + r * (CAPTION_H + ch + GUTTER) + CAPTION_H,
                w: images[k].width() + 2,
                h: images[k].height() + 2,
                caption: t.caption.clone(),
            }
        })
        .collect();
    let mut img = render((w, h), |root| {
        root.draw_text(title, &text(22, FG), (GUTTER as i32, 12))
            .map_err(drawing)?;
        root.draw_text(subtitle, &text(14, MUTED), (GUTTER as i32, 40))
            .map_err(drawing)?;
        for p in &placed {
            root.draw_text(
                &p.caption,
                &text(16, FG),
                (p.x as i32, (p.y - CAPTION_H + 4) as i32),
            )
            .map_err(drawing)?;
            root.draw(&Rectangle::new(
                [
                    (p.x as i32, p.y as i32),
                    ((p.x + p.w - 1) as i32, (p.y + p.h - 1) as i32),
                ],
                FRAME.stroke_width(1),
            ))
            .map_err(drawing)?;
        }
        Ok(())
    })?;
    for (p, tile) in placed.iter().zip(&images) {
        image::imageops::replace(&mut img, tile, i64::from(p.x + 1), i64::from(p.y + 1));
    }
    save(path, &img)?;
    Ok(placed)
}
