//! 16-bit grey PNG depth images, the format RealSense, Azure Kinect and ROS
//! tools write: one unsigned step a pixel, big-endian, `0` for no
//! measurement, a depth scale giving the units of one step.

use std::io::{BufRead, BufReader, Seek, Write};
use std::path::Path;

use super::depth::{DepthImage, pixel_count};
use crate::error::{Error, Result};

/// The largest image read: 2^28 pixels (a 16384 x 16384 image), 512 MiB of
/// raw depths, so a hostile header cannot ask for more.
const MAX_PIXELS: usize = 1 << 28;

impl DepthImage {
    /// Reads a 16-bit single-channel PNG, each step times `depth_scale`
    /// (0.001 for millimetre files, to get metres).
    ///
    /// # Errors
    /// [`Error::Io`] when the file cannot be opened; [`Error::DepthImage`]
    /// when it is not a PNG of one 16-bit grey channel or has more than
    /// 2^28 pixels; `depth_scale` not finite and positive.
    ///
    /// ```
    /// let dir = tempfile::tempdir()?;
    /// let path = dir.path().join("depth.png");
    /// let image = vitreous::DepthImage::from_raw(2, 2, &[1000, 0, 2500, 65535], 0.001)?;
    /// image.write_png(&path, 0.001)?;
    /// assert_eq!(vitreous::DepthImage::read_png(&path, 0.001)?, image);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn read_png(path: impl AsRef<Path>, depth_scale: f64) -> Result<Self> {
        let path = path.as_ref();
        let file = std::fs::File::open(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::read_png_from(BufReader::new(file), depth_scale, &path.display().to_string())
    }

    /// Reads a 16-bit single-channel PNG from any buffered reader. See
    /// [`DepthImage::read_png`].
    ///
    /// # Errors
    /// As [`DepthImage::read_png`], the source named `source_name`.
    ///
    /// ```
    /// let image = vitreous::DepthImage::from_raw(3, 1, &[1, 2, 3], 1.0)?;
    /// let mut bytes = Vec::new();
    /// image.write_png_to(&mut bytes, 1.0)?;
    /// let back = vitreous::DepthImage::read_png_from(std::io::Cursor::new(bytes), 1.0, "<memory>")?;
    /// assert_eq!(back.depth(), &[1.0, 2.0, 3.0]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn read_png_from(reader: impl BufRead + Seek, depth_scale: f64, source_name: &str) -> Result<Self> {
        crate::check::positive("depth_scale", depth_scale)?;
        let fault = |message: String| Error::DepthImage {
            source_name: source_name.to_string(),
            message,
        };
        let mut decoder = png::Decoder::new(reader);
        decoder.set_transformations(png::Transformations::IDENTITY);
        let mut reader = decoder
            .read_info()
            .map_err(|error| fault(format!("not a readable PNG: {error}")))?;
        let info = reader.info();
        let (width, height) = (info.width as usize, info.height as usize);
        if (info.color_type, info.bit_depth) != (png::ColorType::Grayscale, png::BitDepth::Sixteen) {
            return Err(fault(format!(
                "must be a 16-bit grey PNG, got {:?} of {:?} bits",
                info.color_type, info.bit_depth
            )));
        }
        let pixels = pixel_count(width, height)?;
        if pixels > MAX_PIXELS {
            return Err(fault(format!(
                "has {width} x {height} pixels, more than {MAX_PIXELS}"
            )));
        }
        let mut bytes = vec![0u8; pixels * 2];
        reader
            .next_frame(&mut bytes)
            .map_err(|error| fault(format!("cannot be decoded: {error}")))?;
        let raw: Vec<u16> = bytes
            .chunks_exact(2)
            .map(|pair| u16::from_be_bytes([pair[0], pair[1]]))
            .collect();
        Self::from_raw(width, height, &raw, depth_scale)
    }

    /// Writes the depths as a 16-bit single-channel PNG of
    /// `round(depth / depth_scale)` steps; a pixel with no measurement
    /// (zero, negative, not finite) is written as 0.
    ///
    /// # Errors
    /// [`Error::Io`] when the file cannot be created; [`Error::DepthImage`]
    /// for a depth beyond 65535 steps; `depth_scale` not finite and
    /// positive.
    ///
    /// ```
    /// let dir = tempfile::tempdir()?;
    /// let image = vitreous::DepthImage::new(1, 1, vec![70.0])?;
    /// assert!(image.write_png(dir.path().join("far.png"), 0.001).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn write_png(&self, path: impl AsRef<Path>, depth_scale: f64) -> Result<()> {
        let path = path.as_ref();
        let io_error = |source| Error::Io {
            path: path.to_path_buf(),
            source,
        };
        let mut file = std::io::BufWriter::new(std::fs::File::create(path).map_err(io_error)?);
        self.write_png_to(&mut file, depth_scale)?;
        file.flush().map_err(io_error)
    }

    /// Writes the depths as a 16-bit PNG to any writer. See
    /// [`DepthImage::write_png`].
    ///
    /// # Errors
    /// As [`DepthImage::write_png`].
    ///
    /// ```
    /// let mut bytes = Vec::new();
    /// vitreous::DepthImage::new(1, 1, vec![1.0])?.write_png_to(&mut bytes, 0.001)?;
    /// assert!(bytes.starts_with(b"\x89PNG"));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn write_png_to(&self, out: impl Write, depth_scale: f64) -> Result<()> {
        crate::check::positive("depth_scale", depth_scale)?;
        let fault = |message: String| Error::DepthImage {
            source_name: "<writer>".to_string(),
            message,
        };
        let mut bytes = Vec::with_capacity(self.depth().len() * 2);
        for (pixel, &z) in self.depth().iter().enumerate() {
            let steps = if z > 0.0 && z.is_finite() {
                (f64::from(z) / depth_scale).round()
            } else {
                0.0
            };
            if steps > f64::from(u16::MAX) {
                return Err(fault(format!(
                    "pixel {pixel} has depth {z}, beyond 65535 steps of {depth_scale}"
                )));
            }
            bytes.extend_from_slice(&(steps as u16).to_be_bytes());
        }
        let too_large =
            |side: usize| u32::try_from(side).map_err(|_| fault(format!("side {side} exceeds PNG's limit")));
        let mut encoder = png::Encoder::new(out, too_large(self.width())?, too_large(self.height())?);
        encoder.set_color(png::ColorType::Grayscale);
        encoder.set_depth(png::BitDepth::Sixteen);
        let mut writer = encoder
            .write_header()
            .map_err(|error| fault(format!("cannot write: {error}")))?;
        writer
            .write_image_data(&bytes)
            .map_err(|error| fault(format!("cannot write: {error}")))?;
        writer
            .finish()
            .map_err(|error| fault(format!("cannot write: {error}")))
    }
}
