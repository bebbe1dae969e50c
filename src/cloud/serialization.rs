//! `serde` for [`PointCloud`] and [`Plane`] (feature `serde`): deserialised
//! values pass the same checks as the constructors, so the invariants hold.

use nalgebra::{Point3, Vector3};

use crate::cloud::PointCloud;
use crate::error::Error;
use crate::plane::Plane;

/// A `PointCloud` as serialised, before its lengths are checked.
#[derive(serde::Deserialize)]
pub(crate) struct CloudFields {
    positions: Vec<Point3<f32>>,
    normals: Option<Vec<Vector3<f32>>>,
    colors: Option<Vec<[u8; 3]>>,
}

impl TryFrom<CloudFields> for PointCloud {
    type Error = Error;

    fn try_from(fields: CloudFields) -> Result<Self, Error> {
        PointCloud::from_parts(fields.positions, fields.normals, fields.colors)
    }
}

impl TryFrom<[f64; 4]> for Plane {
    type Error = Error;

    fn try_from(coefficients: [f64; 4]) -> Result<Self, Error> {
        Plane::from_coefficients(coefficients)
    }
}

impl From<Plane> for [f64; 4] {
    fn from(plane: Plane) -> Self {
        plane.coefficients()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clouds_and_planes_round_trip_and_are_checked() {
        let cloud = crate::synthetic::engine_parts(50, 1);
        let text = serde_json::to_string(&cloud).unwrap();
        assert_eq!(serde_json::from_str::<PointCloud>(&text).unwrap(), cloud);
        let bad = r#"{"positions": [[0, 0, 0]], "normals": null, "colors": [[1, 2, 3], [4, 5, 6]]}"#;
        let error = serde_json::from_str::<PointCloud>(bad).unwrap_err().to_string();
        assert!(
            error.contains("colors has 2 entries but the cloud has 1 positions"),
            "{error}"
        );
        let plane = Plane::from_coefficients([0.0, 0.0, 2.0, -4.0]).unwrap();
        assert_eq!(serde_json::to_string(&plane).unwrap(), "[0.0,0.0,1.0,-2.0]");
        assert!(serde_json::from_str::<Plane>("[0, 0, 0, 1]").is_err());
    }
}
