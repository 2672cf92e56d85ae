//! A tiny built-in bitmap font for labelling contact-sheet tiles ("t = 12.5 ms").
//!
//! Glyphs are 5 × 7 pixels (the classic HD44780 character-LCD shapes), scaled by a whole
//! factor, white on a dark backing box so they read over sky, wall and ground alike. Only what
//! a time label needs is included: digits, `.`, `-`, `=`, `/`, `t`, `m`, `s`, `x` and space; any other
//! character draws as a hollow box, so a missing glyph shows instead of vanishing.

use image::{Rgba, RgbaImage};

/// Glyph width in font pixels.
pub const GLYPH_W: u32 = 5;
/// Glyph height in font pixels.
pub const GLYPH_H: u32 = 7;

/// The rows of `c`, top first, bit 4 the leftmost pixel.
fn glyph(c: char) -> [u8; 7] {
    match c {
        '0' => [0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E],
        '1' => [0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E],
        '2' => [0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F],
        '3' => [0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E],
        '4' => [0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02],
        '5' => [0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E],
        '6' => [0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E],
        '7' => [0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08],
        '8' => [0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E],
        '9' => [0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C],
        '.' => [0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C],
        '-' => [0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00],
        '=' => [0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00],
        't' => [0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06],
        'm' => [0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11],
        's' => [0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E],
        'x' => [0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11],
        '/' => [0x01, 0x01, 0x02, 0x04, 0x08, 0x10, 0x10],
        ' ' => [0x00; 7],
        _ => [0x1F, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1F],
    }
}

/// Size in pixels of `text` drawn at `scale` by [`draw`], backing box included.
pub fn size(text: &str, scale: u32) -> [u32; 2] {
    let n = text.chars().count() as u32;
    let s = scale.max(1);
    [(n * (GLYPH_W + 1) + 3) * s, (GLYPH_H + 4) * s]
}

/// Draws `text` with its backing box's top-left corner at (`x`, `y`), each font pixel a
/// `scale` × `scale` square; what falls outside `image` is clipped.
pub fn draw(image: &mut RgbaImage, x: u32, y: u32, text: &str, scale: u32) {
    let s = scale.max(1);
    let [w, h] = size(text, s);
    let mut put = |px: u32, py: u32, color: Rgba<u8>, blend: bool| {
        if px < image.width() && py < image.height() {
            let p = image.get_pixel_mut(px, py);
            if blend {
                // 70 % black over the picture: the box darkens, the scene still shows.
                for k in 0..3 {
                    p.0[k] = (u16::from(p.0[k]) * 3 / 10) as u8;
                }
            } else {
                *p = color;
            }
        }
    };
    for py in y..y + h {
        for px in x..x + w {
            put(px, py, Rgba([0, 0, 0, 255]), true);
        }
    }
    let white = Rgba([255, 255, 255, 255]);
    for (i, c) in text.chars().enumerate() {
        let gx = x + (2 + i as u32 * (GLYPH_W + 1)) * s;
        let gy = y + 2 * s;
        for (row, bits) in glyph(c).iter().enumerate() {
            for col in 0..GLYPH_W {
                if bits & (0x10 >> col) != 0 {
                    for dy in 0..s {
                        for dx in 0..s {
                            put(gx + col * s + dx, gy + row as u32 * s + dy, white, false);
                        }
                    }
                }
            }
        }
    }
}

/// The label of a frame at `t` seconds: milliseconds with one decimal, `t = 12.5 ms`.
pub fn time_label(t: f32) -> String {
    format!("t = {:.1} ms", t * 1e3)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_label_character_has_its_own_glyph() {
        let chars = "0123456789.-=tms";
        let unknown = glyph('?');
        for (i, a) in chars.chars().enumerate() {
            assert_ne!(glyph(a), unknown, "{a} has a glyph");
            for b in chars.chars().skip(i + 1) {
                assert_ne!(glyph(a), glyph(b), "{a} and {b} differ");
            }
        }
    }

    #[test]
    fn a_label_draws_white_text_on_a_dark_box_and_clips() {
        let mut img = RgbaImage::from_pixel(100, 30, Rgba([200, 200, 200, 255]));
        let text = time_label(0.0125);
        assert_eq!(text, "t = 12.5 ms");
        draw(&mut img, 2, 2, &text, 1);
        let [w, h] = size(&text, 1);
        let white = img.pixels().filter(|p| p.0 == [255, 255, 255, 255]).count();
        assert!(white > 40, "{white} white pixels");
        // The box darkened the background under it, and nothing outside it changed.
        assert_eq!(img.get_pixel(2, 2).0, [60, 60, 60, 255]);
        assert_eq!(img.get_pixel(2 + w, 2 + h).0, [200, 200, 200, 255]);
        // Off the image's edge: clipped, no panic.
        draw(&mut img, 95, 25, &text, 3);
    }
}
