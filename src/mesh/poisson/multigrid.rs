//! The indicator function: `(GᵀG + S) χ = Gᵀ V` on the finest grid, with
//! `GᵀG` the 7-point Laplacian, `S` the screening and χ held at zero on the
//! grid's faces, solved by conjugate gradients preconditioned with one
//! multigrid cycle (a W-cycle at the finest levels, a V-cycle below).
//! Coarser levels halve the cells along every axis while they can
//! ([`Lattice::coarser`]); their operators are the Laplacian rescaled to
//! the finest grid's units plus the screening restricted to them, and the
//! coarsest is solved exactly ([`CoarsestSolve`]). Weighted (l1) Jacobi
//! smoothing, full-weighting restriction and trilinear prolongation: every
//! node's update reads only the previous sweep, so each sweep is parallel
//! over slabs and the same bytes on any thread count.

use super::coarsest::CoarsestSolve;
use super::domain::{Domain, Grid, Samples};
use super::field;
use super::lattice::Lattice;
use super::screening::Screening;
use super::smoothing::SmoothingDiagonal;
use crate::error::{Error, Result};
use crate::kernel::{fill, parallel};

/// Jacobi's damping, the smoothing optimum for the 7-point Laplacian.
const DAMPING: f32 = 6.0 / 7.0;

/// Sweeps before and after each coarse correction.
const SMOOTHING_SWEEPS: usize = 2;

/// The finest levels whose coarse correction is two cycles of the next
/// level (a W-cycle there): with the screening, one cycle corrects the
/// error near the samples poorly and the conjugate gradients need more
/// steps, while the next two levels cost an eighth and a sixty-fourth of
/// the finest, so visiting them twice costs less than the steps it saves.
/// Further down, the doubled visits would be spent on small levels'
/// passes.
const W_CYCLE_LEVELS: usize = 2;

/// The solve stops once the residual is this small relative to the
/// right-hand side: solving on to 1e-5 moves no vertex of the test
/// spheres and tori by more than a fiftieth of a cell.
const TOLERANCE: f64 = 1e-3;

/// And after this many conjugate-gradient steps in any case (eight to ten
/// reach the tolerance on scans).
const MAX_ITERATIONS: usize = 30;

/// One level of the hierarchy.
struct Level {
    lattice: Lattice,
    laplacian: f32,
    diagonal: SmoothingDiagonal,
    screening: Screening,
    x: Vec<f32>,
    b: Vec<f32>,
    scratch: Vec<f32>,
}

impl Level {
    fn new(lattice: Lattice, shift: u32, samples: &Samples, point_weight: f64) -> Level {
        let len = lattice.len();
        let laplacian = 1.0 / (1u32 << (2 * shift)) as f32;
        let screening = Screening::assemble(samples, shift, lattice, point_weight);
        let diagonal = SmoothingDiagonal::new(&screening, 6.0 * laplacian, DAMPING, lattice);
        Level {
            lattice,
            laplacian,
            diagonal,
            screening,
            x: zeroed(len),
            b: zeroed(len),
            scratch: zeroed(len),
        }
    }

    /// `scratch = b - A x` at the interior nodes, 0 on the faces.
    fn residual(&mut self) {
        let mut scratch = std::mem::take(&mut self.scratch);
        self.subtract_operator(&self.x, Some(&self.b), &mut scratch);
        self.scratch = scratch;
    }

    /// `out = rhs - A input` (`rhs` 0 when `None`) at the interior nodes, 0
    /// on the faces.
    fn subtract_operator(&self, input: &[f32], rhs: Option<&[f32]>, out: &mut [f32]) {
        match rhs {
            Some(rhs) => self.laplacian_into(input, out, |row, values| {
                for (value, r) in values.iter_mut().zip(&rhs[row..]) {
                    *value += r;
                }
            }),
            None => self.laplacian_into(input, out, |_, _| {}),
        }
        self.screening.subtract_product(input, out, None);
        clear_faces(out, self.lattice);
    }

    /// `out = -L input` at the interior nodes, 0 on the faces, with `L` the
    /// 7-point Laplacian, each row's interior then passed to `finish` with
    /// the node index of its first entry while it is in cache: one pass
    /// over the grid, a slab at a time, for every use of the operator.
    fn laplacian_into(&self, input: &[f32], out: &mut [f32], finish: impl Fn(usize, &mut [f32]) + Sync) {
        let [nx, ny, nz] = self.lattice.nodes;
        let plane = self.lattice.plane();
        let laplacian = self.laplacian;
        parallel::map_units_mut(out, plane, |k, slab| {
            if k == 0 || k == nz - 1 {
                slab.fill(0.0);
                return;
            }
            for j in 1..ny - 1 {
                let row = k * plane + j * nx;
                let centre = &input[row..row + nx];
                let [south, north, below, above] =
                    [row - nx, row + nx, row - plane, row + plane].map(|start| &input[start..start + nx]);
                let out = &mut slab[j * nx..(j + 1) * nx];
                for i in 1..nx - 1 {
                    let neighbours =
                        centre[i - 1] + centre[i + 1] + south[i] + north[i] + below[i] + above[i];
                    out[i] = -laplacian * (6.0 * centre[i] - neighbours);
                }
                finish(row + 1, &mut out[1..nx - 1]);
            }
        });
    }

    /// The first damped Jacobi sweep from `x = 0`, whose residual is `b`
    /// itself (zero on the faces): the same values as [`Level::smooth`]
    /// without applying the operator.
    fn smooth_from_zero(&mut self) {
        self.diagonal.scale_into(&self.b, &mut self.x);
    }

    /// One damped Jacobi sweep, `x + D (b - A x)` with `D` the damped
    /// inverse diagonal, in one pass over the grid into the scratch grid,
    /// which then becomes `x`: the screening, nonzero only near samples,
    /// subtracts its `D S x` after.
    fn smooth(&mut self) {
        let mut next = std::mem::take(&mut self.scratch);
        let (x, b, diagonal) = (&self.x, &self.b, &self.diagonal);
        self.laplacian_into(x, &mut next, |first, values| {
            diagonal.update_row(first, values, x, b)
        });
        self.screening
            .subtract_product(x, &mut next, Some(diagonal.block_values()));
        clear_faces(&mut next, self.lattice);
        self.scratch = std::mem::replace(&mut self.x, next);
    }
}

/// A grid of `len` zeros, written in parallel. The kernel maps a fresh
/// allocation's pages at their first write, a fault each, which costs
/// more than the write: here the faults are spread over the threads,
/// where the divergence's serial scatter would take them one at a time,
/// and a first pass that reads before writing would take two.
fn zeroed(len: usize) -> Vec<f32> {
    fill::zeroed_in_units(len, parallel::CHUNK_LEN, |_, _| ()).0
}

/// `Σ a b` in f64: eight running sums per chunk (so the additions
/// vectorise), added in order, then the chunks' sums in order.
fn dot(a: &[f32], b: &[f32]) -> f64 {
    parallel::map_chunks(a, |chunk, values| {
        let start = chunk * parallel::CHUNK_LEN;
        chunk_dot(values, &b[start..start + values.len()])
    })
    .iter()
    .sum()
}

/// One chunk's share of [`dot`].
fn chunk_dot(values: &[f32], others: &[f32]) -> f64 {
    let mut lanes = [0.0f64; 8];
    let (whole, rest) = (values.chunks_exact(8), others.chunks_exact(8));
    let (tail, other_tail) = (whole.remainder(), rest.remainder());
    for (x, y) in whole.zip(rest) {
        for lane in 0..8 {
            lanes[lane] += f64::from(x[lane]) * f64::from(y[lane]);
        }
    }
    let tail_sum: f64 = tail
        .iter()
        .zip(other_tail)
        .map(|(x, y)| f64::from(*x) * f64::from(*y))
        .sum();
    lanes.iter().sum::<f64>() + tail_sum
}

/// `target += scale * values`, returning the new `target`'s [`dot`] with
/// itself when `square` (each chunk summed while it is in cache).
fn add_scaled(target: &mut [f32], scale: f64, values: &[f32], square: bool) -> f64 {
    let scale = scale as f32;
    parallel::map_chunks_mut(target, |chunk, part| {
        let start = chunk * parallel::CHUNK_LEN;
        let end = start + part.len();
        for (t, v) in part.iter_mut().zip(&values[start..end]) {
            *t += scale * v;
        }
        if square { chunk_dot(part, part) } else { 0.0 }
    })
    .iter()
    .sum()
}

/// Zeroes the nodes on the grid's faces, where the screening's blocks of
/// border cells reach.
fn clear_faces(values: &mut [f32], lattice: Lattice) {
    let [nx, ny, nz] = lattice.nodes;
    let plane = lattice.plane();
    parallel::map_units_mut(values, plane, |k, slab| {
        if k == 0 || k == nz - 1 {
            slab.fill(0.0);
            return;
        }
        for j in 0..ny {
            slab[j * nx] = 0.0;
            slab[j * nx + nx - 1] = 0.0;
        }
        slab[..nx].fill(0.0);
        slab[plane - nx..].fill(0.0);
    });
}

/// The coarse right-hand side: the fine residual averaged with weights
/// 1, 1/2, 1/4, 1/8 (over 8) for the node itself, its face, edge and
/// corner neighbours. Each coarse row reads the nine fine rows around it,
/// adding the 27 terms of a node in z, y, x order.
fn restrict(fine: &[f32], fine_lattice: Lattice, coarse: &mut [f32], coarse_lattice: Lattice) {
    let (fine_row, fine_plane) = (fine_lattice.row(), fine_lattice.plane());
    let [nx, ny, nz] = coarse_lattice.nodes;
    let half = |d: usize| if d == 1 { 1.0f32 } else { 0.5 };
    parallel::map_units_mut(coarse, coarse_lattice.plane(), |k, slab| {
        slab.fill(0.0);
        if k == 0 || k == nz - 1 {
            return;
        }
        for j in 1..ny - 1 {
            let rows: [[&[f32]; 3]; 3] = std::array::from_fn(|dz| {
                std::array::from_fn(|dy| {
                    let start = (2 * k + dz - 1) * fine_plane + (2 * j + dy - 1) * fine_row;
                    &fine[start..start + fine_row]
                })
            });
            let out = &mut slab[j * nx..(j + 1) * nx];
            for (i, value) in out.iter_mut().enumerate().take(nx - 1).skip(1) {
                let mut sum = 0.0;
                for (dz, plane_rows) in rows.iter().enumerate() {
                    for (dy, row) in plane_rows.iter().enumerate() {
                        let weight = half(dz) * half(dy);
                        let x = 2 * i;
                        sum += weight * 0.5 * row[x - 1];
                        sum += weight * row[x];
                        sum += weight * 0.5 * row[x + 1];
                    }
                }
                *value = sum / 8.0;
            }
        }
    });
}

/// `fine += P coarse`, `P` trilinear interpolation: per fine row, the up
/// to four coarse rows it lies between, then along the row.
fn prolong_add(coarse: &[f32], coarse_lattice: Lattice, fine: &mut [f32], fine_lattice: Lattice) {
    let (coarse_row, plane) = (coarse_lattice.row(), coarse_lattice.plane());
    let (fine_row, fine_plane) = (fine_lattice.row(), fine_lattice.plane());
    let parents = |i: usize| -> [(usize, f32); 2] {
        if i.is_multiple_of(2) {
            [(i / 2, 1.0), (i / 2, 0.0)]
        } else {
            [(i / 2, 0.5), (i / 2 + 1, 0.5)]
        }
    };
    parallel::map_units_mut(fine, fine_plane, |k, slab| {
        let mut row = vec![0.0f32; coarse_row];
        for j in 0..fine_lattice.nodes[1] {
            row.fill(0.0);
            for (pk, wk) in parents(k) {
                for (pj, wj) in parents(j) {
                    let weight = wk * wj;
                    if weight != 0.0 {
                        let start = pk * plane + pj * coarse_row;
                        for (r, c) in row.iter_mut().zip(&coarse[start..start + coarse_row]) {
                            *r += weight * c;
                        }
                    }
                }
            }
            let out = &mut slab[j * fine_row..(j + 1) * fine_row];
            for (i, value) in out.iter_mut().enumerate() {
                *value += if i.is_multiple_of(2) {
                    row[i / 2]
                } else {
                    0.5 * (row[i / 2] + row[i / 2 + 1])
                };
            }
        }
    });
}

/// One cycle from `levels[0]` down, which is level `depth` of the
/// hierarchy, from `x = 0` or on from its current `x`: a V-cycle, but for
/// the first [`W_CYCLE_LEVELS`] levels, whose coarse correction is two
/// cycles of the next level. The last level is solved by `coarsest`;
/// a cycle there on from its `x` finds it solved already (the W-cycle's
/// second visit, with the same `b`), so keeps it.
fn cycle(levels: &mut [Level], coarsest: &CoarsestSolve, depth: usize, from_zero: bool) {
    let (level, coarser) = levels.split_first_mut().expect("a cycle needs a level");
    let Some(next) = coarser.first_mut() else {
        if from_zero {
            coarsest.solve(&level.b, &mut level.x);
        }
        return;
    };
    if from_zero {
        level.smooth_from_zero();
    } else {
        level.smooth();
    }
    for _ in 1..SMOOTHING_SWEEPS {
        level.smooth();
    }
    level.residual();
    restrict(&level.scratch, level.lattice, &mut next.b, next.lattice);
    cycle(coarser, coarsest, depth + 1, true);
    if depth < W_CYCLE_LEVELS {
        cycle(coarser, coarsest, depth + 1, false);
    }
    let next = &coarser[0];
    prolong_add(&next.x, next.lattice, &mut level.x, level.lattice);
    for _ in 0..SMOOTHING_SWEEPS {
        level.smooth();
    }
}

/// χ at every node of the domain's grid, by conjugate gradients
/// preconditioned with one [`cycle`] (symmetric: as many sweeps before as
/// after, restriction the transpose of prolongation over 8), from zero.
pub(super) fn solve(domain: &Domain, samples: &Samples, point_weight: f64) -> Result<Grid> {
    let lattice = domain.lattice();
    let mut levels: Vec<Level> = std::iter::successors(Some(lattice), |l| l.coarser())
        .zip(0..)
        .map(|(level, shift)| Level::new(level, shift, samples, point_weight))
        .collect();
    let last = levels.last().expect("the finest level is always built");
    let coarsest = CoarsestSolve::new(last.lattice, last.laplacian, &last.screening).ok_or_else(|| {
        Error::Degenerate {
            operation: "Poisson reconstruction",
            reason: "the coarsest grid's operator lost its positive definiteness to rounding".to_string(),
        }
    })?;
    // The finest level's `b` holds the residual and its `x` the
    // preconditioned residual, so the solve needs only two more grids.
    field::add_divergence(samples, lattice, &mut levels[0].b);
    clear_faces(&mut levels[0].b, lattice);
    let rhs_norm = dot(&levels[0].b, &levels[0].b).sqrt();
    let mut x = zeroed(levels[0].b.len());
    if rhs_norm == 0.0 {
        return Ok(Grid { lattice, values: x });
    }
    let precondition = |levels: &mut [Level]| {
        cycle(levels, &coarsest, 0, true);
        dot(&levels[0].b, &levels[0].x)
    };
    let mut rz = precondition(&mut levels);
    let mut direction = parallel::map_collect(&levels[0].x, |value| *value);
    for _ in 0..MAX_ITERATIONS {
        // The operator's product goes into the finest level's scratch,
        // which the next cycle overwrites only after the product is used:
        // one grid fewer to allocate and touch.
        let mut product = std::mem::take(&mut levels[0].scratch);
        levels[0].subtract_operator(&direction, None, &mut product);
        let curvature = -dot(&direction, &product);
        if curvature <= 0.0 {
            break;
        }
        let step = rz / curvature;
        add_scaled(&mut x, step, &direction, false);
        let residual = add_scaled(&mut levels[0].b, step, &product, true);
        levels[0].scratch = product;
        if residual.sqrt() < TOLERANCE * rhs_norm {
            break;
        }
        let rz_next = precondition(&mut levels);
        let beta = (rz_next / rz) as f32;
        rz = rz_next;
        let z = &levels[0].x;
        parallel::map_chunks_mut(&mut direction, |chunk, part| {
            let start = chunk * parallel::CHUNK_LEN;
            let end = start + part.len();
            for (d, zv) in part.iter_mut().zip(&z[start..end]) {
                *d = zv + beta * *d;
            }
        });
    }
    Ok(Grid { lattice, values: x })
}
