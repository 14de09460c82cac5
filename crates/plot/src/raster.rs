//! The bitmap backend with its text drawn right.
//!
//! plotters' ab_glyph text drops each glyph's left side bearing: every glyph is drawn at the
//! start of its advance, so a narrow one (`1`, `i`, `.`) leaves a gap after it ("pot1 0"). This
//! wrapper hands everything to `BitMapBackend` but the text, which it draws from the same
//! embedded font with the bearing kept, combining marks placed on their letters (see
//! [`layout`]) and each line's lowercase centred in the box plotters measured for it, as the
//! SVG has it; the measured boxes are plotters' own, so layouts do not move.

use ab_glyph::{point, Font, FontRef, GlyphId, Point, PxScaleFactor, ScaleFont};
use plotters::prelude::*;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind};
use std::sync::OnceLock;

pub(crate) struct Raster<'a> {
    inner: BitMapBackend<'a>,
}

impl<'a> Raster<'a> {
    pub(crate) fn new(inner: BitMapBackend<'a>) -> Self {
        Raster { inner }
    }
}

fn font() -> Option<&'static FontRef<'static>> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(crate::font::FONT_BYTES).ok()).as_ref()
}

type Result<E> = std::result::Result<(), DrawingErrorKind<E>>;

impl<'a> DrawingBackend for Raster<'a> {
    type ErrorType = <BitMapBackend<'a> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }
    fn ensure_prepared(&mut self) -> Result<Self::ErrorType> {
        self.inner.ensure_prepared()
    }
    fn present(&mut self) -> Result<Self::ErrorType> {
        self.inner.present()
    }
    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Result<Self::ErrorType> {
        self.inner.draw_pixel(point, color)
    }
    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<Self::ErrorType> {
        self.inner.draw_line(from, to, style)
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<Self::ErrorType> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<Self::ErrorType> {
        self.inner.draw_path(path, style)
    }
    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<Self::ErrorType> {
        self.inner.draw_circle(center, radius, style, fill)
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<Self::ErrorType> {
        self.inner.fill_polygon(vert, style)
    }
    fn blit_bitmap(&mut self, pos: BackendCoord, size: (u32, u32), src: &[u8]) -> Result<Self::ErrorType> {
        self.inner.blit_bitmap(pos, size, src)
    }

    fn draw_text<T: BackendTextStyle>(&mut self, text: &str, style: &T, pos: BackendCoord) -> Result<Self::ErrorType> {
        let Some(font) = font() else { return self.inner.draw_text(text, style, pos) };
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        // The box and the anchor as plotters computes them, so text stands where it measured.
        let ((min_x, min_y), (max_x, max_y)) =
            style.layout_box(text).map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let (width, height) = (max_x - min_x, max_y - min_y);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Right => -width,
            HPos::Center => -width / 2,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => -height / 2,
            VPos::Bottom => -height,
        };
        let size = style.size() as f32;
        let scaled = font.as_scaled(size);
        // The lowercase centred in the box plotters measured, on a whole pixel, as the SVG
        // backend centres it (`dy="0.5ex"`); its Top and Bottom anchors come within a few
        // hundredths of the size of the same line. plotters' own drawing puts the baseline
        // `size / 2` down, a ninth of the size above the SVG's: a title's tall letters then
        // touch the top of the figure, and a mark lifted over them (θ̇) falls off it.
        let baseline = (height as f32 / 2.0 - x_height(font, scaled.scale_factor(), size) / 2.0).round();
        let (w, h) = self.get_size();
        let trans = style.transform();
        for (id, at) in layout(font, size, text) {
            let glyph = id.with_scale_and_position(scaled.scale(), point(at.x, baseline + at.y));
            let Some(outline) = scaled.outline_glyph(glyph) else { continue };
            let rect = outline.px_bounds();
            let (gx, gy) = (rect.min.x as i32, rect.min.y as i32);
            let mut pixels = Vec::new();
            outline.draw(|x, y, coverage| pixels.push((x as i32 + gx, y as i32 + gy, coverage)));
            for (x, y, coverage) in pixels {
                let (x, y) = trans.transform(x + dx - min_x, y + dy - min_y);
                let (x, y) = (pos.0 + x, pos.1 + y);
                if x >= 0 && x < w as i32 && y >= 0 && y < h as i32 {
                    let c = BackendColor { alpha: color.alpha * coverage.min(1.0) as f64, rgb: color.rgb };
                    self.inner.draw_pixel((x, y), c)?;
                }
            }
        }
        Ok(())
    }
}

/// Whether `c` is a combining mark, drawn on the glyph before it (the Combining Diacritical
/// Marks blocks, their Extended and Supplement blocks, those for symbols and the half marks).
pub(crate) fn is_mark(c: char) -> bool {
    matches!(c, '\u{300}'..='\u{36F}' | '\u{1AB0}'..='\u{1AFF}' | '\u{1DC0}'..='\u{1DFF}' | '\u{20D0}'..='\u{20FF}' | '\u{FE20}'..='\u{FE2F}')
}

/// A glyph's ink in pixels about its pen position on the baseline, y down.
#[derive(Clone, Copy, Debug)]
struct Ink {
    left: f32,
    right: f32,
    top: f32,
    bottom: f32,
}

fn ink(font: &FontRef<'_>, id: GlyphId, scale: PxScaleFactor) -> Option<Ink> {
    // ab_glyph's unscaled bounds run from the top (`min.y`, the largest y) to the bottom.
    let b = font.outline(id)?.bounds;
    Some(Ink {
        left: b.min.x * scale.horizontal,
        right: b.max.x * scale.horizontal,
        top: -b.min.y * scale.vertical,
        bottom: -b.max.y * scale.vertical,
    })
}

/// The top of the lowercase (the x-height) in pixels over the baseline, y down (negative).
fn x_height(font: &FontRef<'_>, scale: PxScaleFactor, size: f32) -> f32 {
    ink(font, font.glyph_id('x'), scale).map_or(-size / 2.0, |i| i.top)
}

/// The least room between a mark and a base it was moved clear of, in pixels.
const MARK_GAP: f32 = 1.0;

/// The glyphs of `text` at `size` px and where each one's pen stands, in pixels from the start
/// of the baseline, y down.
///
/// Base glyphs follow one another by their advances (kerned base to base), as plotters
/// measures the text, so the line is as wide as its box. A combining mark has no advance and an
/// outline the font places over (or under) a lowercase letter of x-height just before it,
/// which is all the font offers without its OpenType mark positioning (plotters and ab_glyph do
/// no shaping). Left there, the dot of θ̇ or |θ̇| lies inside the θ's top and is not seen. So
/// a mark is centred on its base's ink and, where the base reaches into it (over θ, |,
/// capitals; under ψ, p), moved clear of it by the font's own gap (at least [`MARK_GAP`]);
/// marks on one base stack. Over an x-height letter a mark stays where the font puts it, as in
/// a precomposed letter (ẋ). A mark across the base (a stroke) is only centred. Marks stand
/// on whole pixels, so a dot a pixel or two across is inked, not smeared faint over four.
fn layout(font: &FontRef<'_>, size: f32, text: &str) -> Vec<(GlyphId, Point)> {
    let scaled = font.as_scaled(size);
    let scale = scaled.scale_factor();
    let x_height = x_height(font, scale, size);
    // The base's ink as placed (x from the start of the line), with the marks on it so far.
    let mut cluster: Option<Ink> = None;
    let mut prev_base = None;
    let mut x_shift = 0f32;
    let mut out = Vec::with_capacity(text.len());
    for c in text.chars() {
        let id = font.glyph_id(c);
        let mut at = point(x_shift, 0.0);
        match (is_mark(c), cluster.as_mut(), ink(font, id, scale)) {
            (true, Some(base), Some(m)) => {
                let centre = (base.left + base.right) / 2.0 - (m.left + m.right) / 2.0;
                at.x = (centre + m.left).round() - m.left;
                if m.bottom <= x_height / 2.0 {
                    // Above: where the font puts it unless the base (or a mark on it) reaches
                    // into it; then the font's gap over the x-height, over the base's top.
                    // Its bottom on a pixel's edge: the nearest, or, moved, the one above so the
                    // gap stays.
                    at.y = if base.top < m.bottom {
                        let gap = (x_height - m.bottom).max(MARK_GAP);
                        (base.top - gap).floor() - m.bottom
                    } else {
                        m.bottom.round() - m.bottom
                    };
                    base.top = base.top.min(m.top + at.y);
                } else if m.top >= x_height / 2.0 {
                    // Below: likewise, under the base's bottom by the font's gap under the
                    // baseline.
                    at.y = if base.bottom > m.top {
                        let gap = m.top.max(MARK_GAP);
                        (base.bottom + gap).ceil() - m.top
                    } else {
                        m.top.round() - m.top
                    };
                    base.bottom = base.bottom.max(m.bottom + at.y);
                }
            }
            (true, _, _) => {}
            (false, _, glyph_ink) => {
                if let Some(p) = prev_base {
                    x_shift += scaled.kern(p, id);
                    at.x = x_shift;
                }
                prev_base = Some(id);
                let advance = scaled.h_advance(id);
                // A base with no ink (a space) holds its marks over its advance at x-height.
                let i = glyph_ink.unwrap_or(Ink { left: 0.0, right: advance, top: x_height, bottom: 0.0 });
                cluster = Some(Ink { left: i.left + at.x, right: i.right + at.x, ..i });
            }
        }
        out.push((id, at));
        x_shift += scaled.h_advance(id);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const SIZE: f32 = 13.0;

    fn font() -> FontRef<'static> {
        FontRef::try_from_slice(crate::font::FONT_BYTES).unwrap()
    }

    /// Each glyph's ink as laid out, in pixels from the start of the baseline, y down.
    fn inks(text: &str) -> Vec<Ink> {
        let font = font();
        let scale = font.as_scaled(SIZE).scale_factor();
        layout(&font, SIZE, text)
            .into_iter()
            .map(|(id, at)| {
                let i = ink(&font, id, scale).unwrap_or(Ink { left: 0.0, right: 0.0, top: 0.0, bottom: 0.0 });
                Ink { left: i.left + at.x, right: i.right + at.x, top: i.top + at.y, bottom: i.bottom + at.y }
            })
            .collect()
    }

    fn centre(i: &Ink) -> f32 {
        (i.left + i.right) / 2.0
    }

    #[test]
    fn marks_take_no_room_so_the_letters_stand_where_plotters_measured_them() {
        let font = font();
        let bare: Vec<Point> = layout(&font, SIZE, "|θ| / 10 deg/s").into_iter().map(|g| g.1).collect();
        let marked: Vec<Point> = layout(&font, SIZE, "|θ\u{307}| / 10 deg/s")
            .into_iter()
            .enumerate()
            .filter(|&(k, _)| k != 2)
            .map(|g| g.1 .1)
            .collect();
        assert_eq!(bare, marked);
    }

    #[test]
    fn a_dot_over_a_tall_letter_is_lifted_clear_of_it_and_centred() {
        for text in ["θ\u{307}", "|θ\u{307}|", "P\u{307}", "T\u{307}"] {
            let i = inks(text);
            let k = text.chars().position(|c| c == '\u{307}').unwrap();
            let (base, dot) = (&i[k - 1], &i[k]);
            assert!(dot.bottom <= base.top - MARK_GAP, "{text:?}: {dot:?} over {base:?}");
            assert!(dot.bottom >= base.top - MARK_GAP - 1.0, "{text:?}: {dot:?} floats over {base:?}");
            assert!((centre(dot) - centre(base)).abs() <= 0.5, "{text:?}: {dot:?} over {base:?}");
        }
    }

    #[test]
    fn a_dot_over_an_x_height_letter_stays_where_the_font_puts_it() {
        for text in ["x\u{307}", "ψ\u{307}"] {
            let font = font();
            let (_, at) = layout(&font, SIZE, text)[1];
            let base = &inks(text)[0];
            assert!(at.y.abs() <= 0.5, "{text:?} moved by {at:?}");
            assert!((centre(&inks(text)[1]) - centre(base)).abs() <= 0.5, "{text:?}");
        }
    }

    #[test]
    fn marks_on_one_letter_stack_and_marks_below_clear_a_descender() {
        let i = inks("θ\u{307}\u{307}");
        assert!(i[2].bottom <= i[1].top - MARK_GAP, "{:?}", i);
        let i = inks("ψ\u{323}");
        assert!(i[1].top >= i[0].bottom + MARK_GAP, "{:?}", i);
        // A mark with no letter before it is drawn where the font puts it.
        let font = font();
        assert_eq!(layout(&font, SIZE, "\u{307}x")[0].1, point(0.0, 0.0));
    }
}
