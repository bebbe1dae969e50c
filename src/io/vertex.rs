//! Which vertex properties are positions, normals and colours, and the
//! buffers the payload readers decode them into.

use nalgebra::{Point3, Vector3};

use super::error::{PlyError, PlyErrorKind, PlyResult};
use super::header::{Element, PropertyKind};
use super::scalar::Scalar;
use crate::cloud::buffers::{CloudBuffers, CloudSlots};

/// The vertex properties that make up a point (indices into the element's
/// property list) and their types.
#[derive(Debug, Clone)]
pub(crate) struct VertexLayout {
    pub(crate) position: [(usize, Scalar); 3],
    pub(crate) normal: Option<[(usize, Scalar); 3]>,
    pub(crate) color: Option<[(usize, Scalar); 3]>,
}

impl VertexLayout {
    /// Finds `x y z`, `nx ny nz` and `red green blue` (or `diffuse_red ...`);
    /// normals and colours are read only when all three are present.
    ///
    /// # Errors
    /// A missing coordinate, or a role property declared as a list.
    pub(crate) fn new(element: &Element) -> PlyResult<Self> {
        let find = |names: [&str; 3]| -> PlyResult<Option<[(usize, Scalar); 3]>> {
            let mut found = [(0, Scalar::U8); 3];
            for (slot, name) in found.iter_mut().zip(names) {
                let Some(index) = element.properties.iter().position(|p| p.name == name) else {
                    return Ok(None);
                };
                match element.properties[index].kind {
                    PropertyKind::Scalar(scalar) => *slot = (index, scalar),
                    PropertyKind::List { .. } => {
                        return Err(PlyError::new(
                            PlyErrorKind::MissingProperty,
                            format!("element '{}': property '{name}' is a list", element.name),
                        )
                        .in_element(&element.name)
                        .at_property(name));
                    }
                }
            }
            Ok(Some(found))
        };
        let position = find(["x", "y", "z"])?.ok_or_else(|| {
            let missing: Vec<_> = ["x", "y", "z"]
                .into_iter()
                .filter(|name| !element.properties.iter().any(|p| p.name == *name))
                .collect();
            PlyError::new(
                PlyErrorKind::MissingProperty,
                format!(
                    "element '{}' has no property {}",
                    element.name,
                    missing.join(", ")
                ),
            )
            .in_element(&element.name)
            .at_property(missing[0])
        })?;
        let color = match find(["red", "green", "blue"])? {
            Some(color) => Some(color),
            None => find(["diffuse_red", "diffuse_green", "diffuse_blue"])?,
        };
        Ok(VertexLayout {
            position,
            normal: find(["nx", "ny", "nz"])?,
            color,
        })
    }

    /// Empty buffers for `count` points with the attributes this layout has.
    pub(crate) fn buffers(&self, count: usize) -> CloudBuffers {
        CloudBuffers::new(count, self.normal.is_some(), self.color.is_some())
    }

    /// Stores point `row` of `slots`, reading property `i` as `value(i)`.
    #[inline]
    pub(crate) fn store(&self, slots: &mut CloudSlots<'_>, row: usize, value: impl Fn(usize) -> f64) {
        let [x, y, z] = self.position.map(|(index, _)| value(index) as f32);
        slots.positions[row] = Point3::new(x, y, z);
        if let (Some(normals), Some(normal)) = (slots.normals.as_deref_mut(), self.normal) {
            let [x, y, z] = normal.map(|(index, _)| value(index) as f32);
            normals[row] = Vector3::new(x, y, z);
        }
        if let (Some(colors), Some(color)) = (slots.colors.as_deref_mut(), self.color) {
            colors[row] = color.map(|(index, scalar)| color_channel(value(index), scalar));
        }
    }
}

/// Something that yields every row's value of one property, column-wise.
pub(crate) trait ColumnSource {
    /// Calls `put(row, value)` for each row's value of property `index`,
    /// declared with type `scalar`.
    fn for_each_value(&self, index: usize, scalar: Scalar, put: impl FnMut(usize, f64));
}

impl VertexLayout {
    /// Stores every row of `slots` from `source`, one attribute column at a time.
    pub(crate) fn store_columns(&self, slots: &mut CloudSlots<'_>, source: &impl ColumnSource) {
        for (axis, &(index, scalar)) in self.position.iter().enumerate() {
            source.for_each_value(index, scalar, |row, value| {
                slots.positions[row][axis] = value as f32
            });
        }
        if let (Some(normals), Some(normal)) = (slots.normals.as_deref_mut(), self.normal) {
            for (axis, (index, scalar)) in normal.into_iter().enumerate() {
                source.for_each_value(index, scalar, |row, value| normals[row][axis] = value as f32);
            }
        }
        if let (Some(colors), Some(color)) = (slots.colors.as_deref_mut(), self.color) {
            for (channel, (index, scalar)) in color.into_iter().enumerate() {
                source.for_each_value(index, scalar, |row, value| {
                    colors[row][channel] = color_channel(value, scalar)
                });
            }
        }
    }
}

/// One colour channel as a byte: `uchar` as is; floats in [0, 1] scaled by
/// 255; `ushort` (16-bit colour) scaled by 255/65535; other integer types
/// clamped to 0..=255. Every result is rounded and clamped.
fn color_channel(value: f64, scalar: Scalar) -> u8 {
    let scaled = match scalar {
        Scalar::F32 | Scalar::F64 => value * 255.0,
        Scalar::U16 => value / 257.0,
        _ => value,
    };
    // Clamped to [0, 255], adding one half and truncating rounds half up;
    // NaN stays NaN through the clamp and casts to 0.
    (scaled.clamp(0.0, 255.0) + 0.5) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colour_channels_scale_by_type() {
        assert_eq!(color_channel(200.0, Scalar::U8), 200);
        assert_eq!(color_channel(0.5, Scalar::F32), 128);
        assert_eq!(color_channel(2.0, Scalar::F64), 255);
        assert_eq!(color_channel(65535.0, Scalar::U16), 255);
        assert_eq!(color_channel(-5.0, Scalar::I8), 0);
        assert_eq!(color_channel(f64::NAN, Scalar::F32), 0);
    }
}
