//! The candidates of a grid block, and the squared distances from a query to
//! those of them within a threshold.
//!
//! With AVX-512 (found at run time), sixteen distances are measured, compared
//! and packed to the front of the output at a time with the `vcompressps`
//! instruction, through `pulp`'s safe wrappers; elsewhere a branch-free
//! scalar loop does the same. Both compute `(dx² + dy²) + dz²` in f32 with a
//! separate multiply and add and keep candidate order, so their output is the
//! same bytes.

/// Candidates handled at a time; the coordinate buffers are padded to a
/// multiple of it with infinity, which is never within a threshold.
const LANES: usize = 16;

/// The coordinates of a block's candidates, in three padded columns.
pub(crate) struct Candidates {
    xs: Vec<f32>,
    ys: Vec<f32>,
    zs: Vec<f32>,
    #[cfg(target_arch = "x86_64")]
    avx512: Option<pulp::x86::V4>,
}

impl Candidates {
    /// An empty block, measured with AVX-512 when `vectorised` and this CPU
    /// has it.
    pub(crate) fn new(vectorised: bool) -> Self {
        Candidates {
            xs: Vec::new(),
            ys: Vec::new(),
            zs: Vec::new(),
            #[cfg(target_arch = "x86_64")]
            avx512: pulp::x86::V4::try_new().filter(|_| vectorised),
        }
    }

    /// Forgets the candidates.
    pub(crate) fn clear(&mut self) {
        self.xs.clear();
        self.ys.clear();
        self.zs.clear();
    }

    /// Adds the candidates with these coordinates (three equal lengths).
    pub(crate) fn extend(&mut self, xs: &[f32], ys: &[f32], zs: &[f32]) {
        self.xs.extend_from_slice(xs);
        self.ys.extend_from_slice(ys);
        self.zs.extend_from_slice(zs);
    }

    /// Pads the columns once every candidate has been added.
    pub(crate) fn seal(&mut self) {
        let padded = self.xs.len().next_multiple_of(LANES);
        for column in [&mut self.xs, &mut self.ys, &mut self.zs] {
            column.resize(padded, f32::INFINITY);
        }
    }

    /// The squared distances from `query` to the candidates that are
    /// `<= threshold`, in candidate order, into `near`.
    #[inline(always)]
    pub(crate) fn within(&self, query: [f32; 3], threshold: f32, near: &mut Vec<f32>) {
        near.clear();
        near.resize(self.xs.len(), 0.0);
        #[cfg(target_arch = "x86_64")]
        if let Some(avx512) = self.avx512 {
            let kept = self.within_avx512(avx512, query, threshold, near);
            near.truncate(kept);
            return;
        }
        let mut kept = 0;
        for ((&x, &y), &z) in self.xs.iter().zip(&self.ys).zip(&self.zs) {
            let dx = x - query[0];
            let dy = y - query[1];
            let dz = z - query[2];
            let squared = dx * dx + dy * dy + dz * dz;
            near[kept] = squared;
            kept += usize::from(squared <= threshold);
        }
        near.truncate(kept);
    }

    /// [`Candidates::within`] sixteen at a time; returns how many it kept
    /// at the front of `near` (as long as the padded columns).
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn within_avx512(
        &self,
        avx512: pulp::x86::V4,
        query: [f32; 3],
        threshold: f32,
        near: &mut [f32],
    ) -> usize {
        use pulp::f32x16;
        use std::arch::x86_64::__m512;

        let load = |column: &[f32], at: usize| -> f32x16 {
            let lanes: [f32; LANES] = column[at..at + LANES].try_into().expect("a padded column");
            pulp::cast(lanes)
        };
        let [qx, qy, qz] = query.map(|value| avx512.splat_f32x16(value));
        let limit = avx512.splat_f32x16(threshold);
        let mut kept = 0;
        for at in (0..self.xs.len()).step_by(LANES) {
            let dx = avx512.sub_f32x16(load(&self.xs, at), qx);
            let dy = avx512.sub_f32x16(load(&self.ys, at), qy);
            let dz = avx512.sub_f32x16(load(&self.zs, at), qz);
            let squared = avx512.add_f32x16(
                avx512.add_f32x16(avx512.mul_f32x16(dx, dx), avx512.mul_f32x16(dy, dy)),
                avx512.mul_f32x16(dz, dz),
            );
            let inside = avx512.cmp_le_f32x16(squared, limit).0;
            let packed: __m512 = avx512
                .avx512f
                ._mm512_maskz_compress_ps(inside, pulp::cast(squared));
            let packed: [f32; LANES] = pulp::cast(packed);
            near[kept..kept + LANES].copy_from_slice(&packed);
            kept += inside.count_ones() as usize;
        }
        kept
    }
}
