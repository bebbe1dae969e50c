//! The candidates of a grid block, in three columns padded with infinity
//! (never within a threshold), and the squared distances from a query to
//! those of them within a threshold ([`Wide::within`]).

use crate::wide::{LANES, Wide};

/// The coordinates of a block's candidates, in three padded columns.
pub(crate) struct Candidates {
    xs: Vec<f32>,
    ys: Vec<f32>,
    zs: Vec<f32>,
    wide: Wide,
}

impl Candidates {
    /// An empty block, measured with AVX-512 when `vectorised` and this CPU
    /// has it.
    pub(crate) fn new(vectorised: bool) -> Self {
        Candidates {
            xs: Vec::new(),
            ys: Vec::new(),
            zs: Vec::new(),
            wide: Wide::new(vectorised),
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
        self.wide
            .within([&self.xs, &self.ys, &self.zs], query, threshold, near);
    }

    /// The loops these candidates are measured with.
    pub(crate) fn wide(&self) -> Wide {
        self.wide
    }
}
