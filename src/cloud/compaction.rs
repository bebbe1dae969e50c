//! Order-keeping selection of the points that pass a test, in two passes: the
//! first (vectorised) judges every point of each work unit, counting its
//! survivors and checking that every position is finite; the second copies
//! the survivors without branching straight into their place in the output,
//! whose size is then known. No buffer of survivors, no join.

use nalgebra::Point3;

use crate::cloud::PointCloud;
use crate::error::Result;
use crate::kernel::fill::{self, Piece};
use crate::kernel::finite::{first_non_finite, is_finite};
use crate::kernel::parallel::{self, CHUNK_LEN};
use crate::kernel::simd::{self, Kernel};

/// Survivors staged on the stack before they are copied out.
const STAGE_LEN: usize = 256;

/// Which points a selection keeps: cheap and branch-free, so that a block of
/// tests vectorises. Implementations mark [`PointTest::keep`] `#[inline(always)]`.
pub(crate) trait PointTest: Sync {
    /// Whether `point` is kept.
    fn keep(&self, point: &Point3<f32>) -> bool;
}

/// The sorted indices of the points `test` keeps.
///
/// # Errors
/// [`Error::NonFinitePoint`](crate::Error::NonFinitePoint) for the first NaN or
/// infinite position, found in the judging pass.
pub(crate) fn kept_indices<T: PointTest>(positions: &[Point3<f32>], test: &T) -> Result<Vec<usize>> {
    Ok(write_kept(positions, &verdicts(positions, test)?, &Index))
}

/// The number of points `test` keeps.
///
/// # Errors
/// As [`kept_indices`].
pub(crate) fn kept_count<T: PointTest>(positions: &[Point3<f32>], test: &T) -> Result<usize> {
    let counts = parallel::map_chunks(positions, |chunk_index, chunk| {
        let (count, all_finite) = simd::dispatch(CountChunk { test, chunk });
        finite_or_first_bad(chunk_index, chunk, all_finite).map(|()| count)
    });
    Ok(first_non_finite(positions, counts)?.into_iter().sum())
}

/// `Ok` when every position is finite.
///
/// # Errors
/// As [`kept_indices`].
pub(crate) fn check_finite(positions: &[Point3<f32>]) -> Result<()> {
    kept_count(positions, &KeepNone).map(|_| ())
}

/// The points `test` keeps, in input order, with all attributes.
///
/// # Errors
/// As [`kept_indices`].
pub(crate) fn kept_cloud<T: PointTest>(cloud: &PointCloud, test: &T) -> Result<PointCloud> {
    let positions = cloud.positions();
    let verdicts = verdicts(positions, test)?;
    let kept_positions = write_kept(positions, &verdicts, &Position);
    let normals = cloud
        .normals()
        .map(|normals| write_kept(positions, &verdicts, &Attribute(normals)));
    let colors = cloud
        .colors()
        .map(|colors| write_kept(positions, &verdicts, &Attribute(colors)));
    PointCloud::from_parts(kept_positions, normals, colors)
}

/// One work unit's verdicts: whether each of its points is kept.
struct Verdicts {
    kept: usize,
    flags: Vec<bool>,
}

/// Each work unit's verdicts.
fn verdicts<T: PointTest>(positions: &[Point3<f32>], test: &T) -> Result<Vec<Verdicts>> {
    let verdicts = parallel::map_chunks(positions, |chunk_index, chunk| {
        let (verdicts, all_finite) = simd::dispatch(JudgeChunk { test, chunk });
        finite_or_first_bad(chunk_index, chunk, all_finite).map(|()| verdicts)
    });
    first_non_finite(positions, verdicts)
}

/// `Ok` for a work unit found all finite, else the index of its first
/// non-finite point (looked for on this error path only).
fn finite_or_first_bad(
    chunk_index: usize,
    chunk: &[Point3<f32>],
    all_finite: bool,
) -> std::result::Result<(), usize> {
    if all_finite {
        return Ok(());
    }
    let offset = chunk.iter().position(|p| !is_finite(p));
    Err(chunk_index * CHUNK_LEN + offset.expect("a non-finite point was seen"))
}

/// `value` of every point kept by `verdicts`, in input order.
fn write_kept<V: KeptValue>(positions: &[Point3<f32>], verdicts: &[Verdicts], value: &V) -> Vec<V::Value> {
    let counts: Vec<usize> = verdicts.iter().map(|v| v.kept).collect();
    fill::fill_pieces(&counts, |chunk_index, piece| {
        let start = chunk_index * CHUNK_LEN;
        let chunk = &positions[start..(start + CHUNK_LEN).min(positions.len())];
        let flags = &verdicts[chunk_index].flags;
        simd::dispatch(WriteChunk {
            value,
            chunk,
            flags,
            start,
            piece,
        });
    })
}

/// What a selection outputs for each kept point.
trait KeptValue: Sync {
    /// The output element.
    type Value: Copy + Send + bytemuck::Zeroable;

    /// The output for the point at `index`, which is `point`.
    fn value(&self, index: usize, point: &Point3<f32>) -> Self::Value;
}

/// The point's index.
struct Index;

impl KeptValue for Index {
    type Value = usize;

    #[inline(always)]
    fn value(&self, index: usize, _point: &Point3<f32>) -> usize {
        index
    }
}

/// The point itself.
struct Position;

impl KeptValue for Position {
    type Value = Point3<f32>;

    #[inline(always)]
    fn value(&self, _index: usize, point: &Point3<f32>) -> Point3<f32> {
        *point
    }
}

/// The point's entry in an attribute as long as the positions.
struct Attribute<'a, A>(&'a [A]);

impl<A: Copy + Send + Sync + bytemuck::Zeroable> KeptValue for Attribute<'_, A> {
    type Value = A;

    #[inline(always)]
    fn value(&self, index: usize, _point: &Point3<f32>) -> A {
        self.0[index]
    }
}

/// Keeps nothing: a finiteness check on its own.
struct KeepNone;

impl PointTest for KeepNone {
    #[inline(always)]
    fn keep(&self, _point: &Point3<f32>) -> bool {
        false
    }
}

/// Counts a work unit's kept points and checks them all finite.
struct CountChunk<'a, T> {
    test: &'a T,
    chunk: &'a [Point3<f32>],
}

impl<T: PointTest> Kernel for CountChunk<'_, T> {
    type Output = (usize, bool);

    #[inline(always)]
    fn run(self) -> (usize, bool) {
        let mut count = 0;
        let mut all_finite = true;
        for point in self.chunk {
            all_finite &= is_finite(point);
            count += usize::from(self.test.keep(point));
        }
        (count, all_finite)
    }
}

/// Judges a work unit's points and checks them all finite.
struct JudgeChunk<'a, T> {
    test: &'a T,
    chunk: &'a [Point3<f32>],
}

impl<T: PointTest> Kernel for JudgeChunk<'_, T> {
    type Output = (Verdicts, bool);

    #[inline(always)]
    fn run(self) -> (Verdicts, bool) {
        let mut flags = vec![false; self.chunk.len()];
        let mut kept = 0;
        let mut all_finite = true;
        for (flag, point) in flags.iter_mut().zip(self.chunk) {
            all_finite &= is_finite(point);
            *flag = self.test.keep(point);
            kept += usize::from(*flag);
        }
        (Verdicts { kept, flags }, all_finite)
    }
}

/// Writes a work unit's kept values into its piece of the output.
struct WriteChunk<'a, 'p, V: KeptValue> {
    value: &'a V,
    chunk: &'a [Point3<f32>],
    flags: &'a [bool],
    start: usize,
    piece: &'a mut Piece<'p, V::Value>,
}

impl<V: KeptValue> Kernel for WriteChunk<'_, '_, V> {
    type Output = ();

    #[inline(always)]
    fn run(self) {
        let mut staged = [<V::Value as bytemuck::Zeroable>::zeroed(); STAGE_LEN];
        for (stage_index, (points, flags)) in self
            .chunk
            .chunks(STAGE_LEN)
            .zip(self.flags.chunks(STAGE_LEN))
            .enumerate()
        {
            let stage_start = self.start + stage_index * STAGE_LEN;
            let mut filled = 0;
            for (offset, (point, &flag)) in points.iter().zip(flags).enumerate() {
                // `filled <= offset < STAGE_LEN`; the `%` tells the compiler so.
                staged[filled % STAGE_LEN] = self.value.value(stage_start + offset, point);
                filled += usize::from(flag);
            }
            self.piece.extend_from_slice(&staged[..filled]);
        }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use super::*;

    /// The kept points of `positions` by a plain loop.
    fn reference_indices(positions: &[Point3<f32>], test: &impl PointTest) -> Vec<usize> {
        (0..positions.len())
            .filter(|&i| test.keep(&positions[i]))
            .collect()
    }

    /// Keeps points whose x is a multiple of three.
    struct EveryThird;

    impl PointTest for EveryThird {
        fn keep(&self, point: &Point3<f32>) -> bool {
            (point.x as usize).is_multiple_of(3)
        }
    }

    #[test]
    fn selection_spans_many_work_units_and_stages() {
        let n = CHUNK_LEN * 3 + STAGE_LEN + 17;
        let positions: Vec<_> = (0..n).map(|i| Point3::new(i as f32, 0.0, 0.0)).collect();
        let kept = kept_indices(&positions, &EveryThird).unwrap();
        assert_eq!(kept, reference_indices(&positions, &EveryThird));
        assert_eq!(kept_count(&positions, &EveryThird).unwrap(), kept.len());
        let normals: Vec<_> = (0..n).map(|i| Vector3::new(0.0, i as f32, 0.0)).collect();
        let cloud = PointCloud::new(positions).with_normals(normals).unwrap();
        let selected = kept_cloud(&cloud, &EveryThird).unwrap();
        assert!(
            selected
                .normals()
                .unwrap()
                .iter()
                .zip(&kept)
                .all(|(m, &i)| m.y == i as f32)
        );
    }

    #[test]
    fn first_non_finite_point_is_found_whatever_its_stage() {
        let mut positions = vec![Point3::new(1.0f32, 2.0, 3.0); CHUNK_LEN * 2];
        positions[CHUNK_LEN + STAGE_LEN + 3].z = f32::NAN;
        positions[CHUNK_LEN + STAGE_LEN + 9].x = f32::INFINITY;
        let error = check_finite(&positions).unwrap_err();
        assert!(
            matches!(error, crate::Error::NonFinitePoint { index, .. } if index == CHUNK_LEN + STAGE_LEN + 3)
        );
    }
}
