//! One PNG to look at: the reference and every mode in the top row, every mode's error
//! against the reference (after the fit) below it, in a diverging colour scale: red where
//! the mode is darker than the reference (too much occlusion), blue where it is lighter,
//! white where they agree. Pixels the reference does not cover are grey.

use std::path::Path;

use image::{Rgb, RgbImage};

use crate::error::Result;

/// The error that saturates the colour scale.
pub const ERROR_SCALE: f32 = 0.25;

/// One column of the panel: a title, the image, and its fitted error (None: the reference).
pub struct Column<'a> {
    pub title: String,
    pub ao: &'a [f32],
    pub error: Option<Vec<f32>>,
}

const GREY: Rgb<u8> = Rgb([96, 96, 96]);
const LABEL: u32 = 14;

fn grey(v: f32) -> Rgb<u8> {
    let g = (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    Rgb([g, g, g])
}

/// Signed error to colour: blue (lighter) through white to red (darker).
pub fn diverging(e: f32) -> Rgb<u8> {
    let t = (e / ERROR_SCALE).clamp(-1.0, 1.0);
    let fade = |a: f32| (255.0 * (1.0 - a.abs())).round() as u8;
    if t < 0.0 {
        Rgb([255, fade(t), fade(t)])
    } else {
        Rgb([fade(t), fade(t), 255])
    }
}

fn text(img: &mut RgbImage, (x0, y0): (u32, u32), s: &str) {
    for (i, ch) in s.chars().enumerate() {
        let Some(glyph) = font8x8::legacy::BASIC_LEGACY.get(ch as usize) else { continue };
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..8 {
                let (x, y) = (x0 + i as u32 * 8 + col, y0 + row as u32);
                if bits >> col & 1 == 1 && x < img.width() && y < img.height() {
                    img.put_pixel(x, y, Rgb([255, 255, 255]));
                }
            }
        }
    }
}

/// Writes the panel of `columns` (each `width` x `height`) to `path`.
pub fn write(path: &Path, (width, height): (u32, u32), covered: &[bool], columns: &[Column]) -> Result<()> {
    let rows = 2;
    let mut img = RgbImage::from_pixel(width * columns.len() as u32, rows * (height + LABEL), Rgb([24, 24, 24]));
    for (c, column) in columns.iter().enumerate() {
        let x0 = c as u32 * width;
        text(&mut img, (x0 + 4, 3), &column.title);
        let error_title = match &column.error {
            Some(_) => format!("error, fitted (+-{ERROR_SCALE})"),
            None => "red: darker, blue: lighter".to_string(),
        };
        text(&mut img, (x0 + 4, height + LABEL + 3), &error_title);
        for y in 0..height {
            for x in 0..width {
                let i = (y * width + x) as usize;
                img.put_pixel(x0 + x, LABEL + y, if covered[i] { grey(column.ao[i]) } else { GREY });
                let e = match &column.error {
                    Some(e) if covered[i] => diverging(e[i]),
                    Some(_) => GREY,
                    // Under the reference: the colour scale itself.
                    None => diverging((x as f32 / width.max(2) as f32 * 2.0 - 1.0) * -ERROR_SCALE),
                };
                img.put_pixel(x0 + x, 2 * LABEL + height + y, e);
            }
        }
    }
    crate::output::save_png(&img, path)
}
