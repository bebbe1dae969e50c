//! An RGB picture with a depth buffer: point splats, lines, text and PNG output.

use std::io::Write;

use noto_sans_mono_bitmap::{FontWeight, RasterHeight, get_raster, get_raster_width};

/// An RGB8 picture, row-major, top row first.
///
/// ```
/// let cloud = vitreous::synthetic::engine_parts(500, 1);
/// let view = vitreous::render::View::new("parts", &cloud);
/// let picture = vitreous::render::render_before_after(&view, &view, 320, 160);
/// assert_eq!((picture.width(), picture.height()), (320, 160));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Picture {
    width: usize,
    height: usize,
    pixels: Vec<[u8; 3]>,
    depth: Vec<f32>,
}

/// The background colour.
pub(crate) const BACKGROUND: [u8; 3] = [250, 250, 250];

impl Picture {
    /// A blank picture of `width` x `height` pixels.
    pub(crate) fn new(width: usize, height: usize) -> Self {
        Picture {
            width,
            height,
            pixels: vec![BACKGROUND; width * height],
            depth: vec![f32::INFINITY; width * height],
        }
    }

    /// Width in pixels.
    ///
    /// ```
    /// let cloud = vitreous::synthetic::engine_parts(100, 1);
    /// let picture = vitreous::render::render_before_after(&vitreous::render::View::new("in", &cloud), &vitreous::render::View::new("out", &cloud), 400, 200);
    /// assert_eq!((picture.width(), picture.height()), (400, 200));
    /// ```
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in pixels.
    ///
    /// ```
    /// let cloud = vitreous::synthetic::engine_parts(100, 1);
    /// let view = vitreous::render::View::new("cloud", &cloud);
    /// assert_eq!(vitreous::render::render_before_after(&view, &view, 300, 100).height(), 100);
    /// ```
    #[must_use]
    pub fn height(&self) -> usize {
        self.height
    }

    /// The colour at `(x, y)` (top-left origin).
    ///
    /// ```
    /// let cloud = vitreous::synthetic::engine_parts(100, 1);
    /// let view = vitreous::render::View::new("cloud", &cloud);
    /// let picture = vitreous::render::render_before_after(&view, &view, 300, 100);
    /// assert_eq!(picture.pixel(0, 99), [250, 250, 250]);
    /// ```
    #[must_use]
    pub fn pixel(&self, x: usize, y: usize) -> [u8; 3] {
        self.pixels[y * self.width + x]
    }

    /// Writes the picture as PNG.
    ///
    /// # Errors
    /// [`Error::Io`](crate::Error::Io) (path `<writer>`) when writing to `out`
    /// fails; [`Error::Render`](crate::Error::Render) when encoding does.
    ///
    /// ```
    /// let cloud = vitreous::synthetic::engine_parts(100, 1);
    /// let view = vitreous::render::View::new("cloud", &cloud);
    /// let mut png = Vec::new();
    /// vitreous::render::render_before_after(&view, &view, 200, 100).write_png(&mut png).unwrap();
    /// assert!(png.starts_with(b"\x89PNG"));
    /// ```
    pub fn write_png(&self, out: impl Write) -> crate::Result<()> {
        let mut encoder = png::Encoder::new(out, self.width as u32, self.height as u32);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(png_error)?;
        writer
            .write_image_data(self.pixels.as_flattened())
            .map_err(png_error)
    }

    /// Paints a `size` x `size` splat centred at `(x, y)` where it is nearer than what is there.
    pub(crate) fn splat(&mut self, x: f32, y: f32, depth: f32, size: usize, color: [u8; 3]) {
        let half = size as f32 / 2.0;
        let (left, top) = ((x - half).round(), (y - half).round());
        for dy in 0..size {
            for dx in 0..size {
                let (px, py) = (left + dx as f32, top + dy as f32);
                if px >= 0.0 && py >= 0.0 && (px as usize) < self.width && (py as usize) < self.height {
                    let at = py as usize * self.width + px as usize;
                    if depth < self.depth[at] {
                        self.depth[at] = depth;
                        self.pixels[at] = color;
                    }
                }
            }
        }
    }

    /// The triangle of `corners` (each `(x, y, depth)`) filled with `color`
    /// at the pixels whose centres it covers within `columns`, depth-tested
    /// with the depth interpolated across it.
    pub(crate) fn fill_triangle(&mut self, corners: [[f32; 3]; 3], columns: (usize, usize), color: [u8; 3]) {
        let [a, b, c] = corners;
        let area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        if area == 0.0 || !area.is_finite() {
            return;
        }
        // The pixel rows and columns of the bounding box, cut to the canvas.
        let span = |axis: usize, low: f32, high: f32| {
            let values = corners.map(|p| p[axis]);
            let least = values.into_iter().fold(f32::INFINITY, f32::min);
            let most = values.into_iter().fold(f32::NEG_INFINITY, f32::max);
            (least.floor().max(low), most.ceil().min(high))
        };
        let (low_x, high_x) = span(0, columns.0 as f32, columns.1 as f32);
        let (low_y, high_y) = span(1, 0.0, self.height as f32);
        let edge = |p: [f32; 3], q: [f32; 3], x: f32, y: f32| {
            (q[0] - p[0]) * (y - p[1]) - (q[1] - p[1]) * (x - p[0])
        };
        for py in low_y as usize..high_y.max(low_y) as usize {
            for px in low_x as usize..high_x.max(low_x) as usize {
                let (x, y) = (px as f32 + 0.5, py as f32 + 0.5);
                let weights = [
                    edge(b, c, x, y) / area,
                    edge(c, a, x, y) / area,
                    edge(a, b, x, y) / area,
                ];
                if weights.iter().all(|&w| w >= 0.0) {
                    let depth = weights[0] * a[2] + weights[1] * b[2] + weights[2] * c[2];
                    let at = py * self.width + px;
                    if depth < self.depth[at] {
                        self.depth[at] = depth;
                        self.pixels[at] = color;
                    }
                }
            }
        }
    }

    /// A line `width` pixels wide from `a` to `b` (each `(x, y, depth)`), depth-tested.
    pub(crate) fn line(&mut self, a: [f32; 3], b: [f32; 3], width: usize, color: [u8; 3]) {
        let steps = ((b[0] - a[0]).abs().max((b[1] - a[1]).abs()).ceil() as usize).clamp(1, 20_000);
        for step in 0..=steps {
            let t = step as f32 / steps as f32;
            let at = [0, 1, 2].map(|k| a[k] + (b[k] - a[k]) * t);
            self.splat(at[0], at[1], at[2] - 1e-3, width, color);
        }
    }

    /// `text` with its top-left corner at `(x, y)`, drawn over everything.
    pub(crate) fn text(&mut self, x: usize, y: usize, text: &str, bold: bool) {
        let weight = if bold {
            FontWeight::Bold
        } else {
            FontWeight::Regular
        };
        let advance = get_raster_width(weight, RasterHeight::Size20);
        for (index, character) in text.chars().enumerate() {
            let Some(glyph) = get_raster(character, weight, RasterHeight::Size20)
                .or_else(|| get_raster('?', weight, RasterHeight::Size20))
            else {
                continue;
            };
            for (row, intensities) in glyph.rows().enumerate() {
                for (column, &intensity) in intensities.iter().enumerate() {
                    let (px, py) = (x + index * advance + column, y + row);
                    if px < self.width && py < self.height && intensity > 0 {
                        let at = py * self.width + px;
                        let ink = f32::from(intensity) / 255.0;
                        self.pixels[at] = self.pixels[at].map(|c| (f32::from(c) * (1.0 - ink)).round() as u8);
                    }
                }
            }
        }
    }
}

/// The crate's error for a PNG encoder's: the writer's I/O errors as
/// [`Error::Io`](crate::Error::Io), the rest as
/// [`Error::Render`](crate::Error::Render).
fn png_error(error: png::EncodingError) -> crate::Error {
    match error {
        png::EncodingError::IoError(source) => crate::Error::Io {
            path: "<writer>".into(),
            source,
        },
        other => crate::Error::Render {
            source: Box::new(other),
        },
    }
}
