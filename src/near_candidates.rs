//! The candidates of a grid block: runs of the grid's coordinate columns
//! (padded past their end with [`LANES`](crate::wide::LANES) infinities, never within a
//! threshold), measured in place, and the squared distances from a query to
//! those of them within a threshold ([`Wide::within`]).

use std::ops::Range;

use crate::wide::Wide;

/// A block's candidates: runs of positions in three padded columns.
pub(crate) struct Candidates<'a> {
    columns: [&'a [f32]; 3],
    runs: Vec<Range<usize>>,
    count: usize,
    wide: Wide,
}

impl<'a> Candidates<'a> {
    /// No candidates yet from `columns` (equal lengths, the last [`LANES`](crate::wide::LANES)
    /// values padding), measured with AVX-512 where this CPU has it.
    pub(crate) fn new(columns: [&'a [f32]; 3]) -> Self {
        Candidates {
            columns,
            runs: Vec::new(),
            count: 0,
            wide: Wide::new(true),
        }
    }

    /// Forgets the candidates.
    pub(crate) fn clear(&mut self) {
        self.runs.clear();
        self.count = 0;
    }

    /// How many candidates there are.
    pub(crate) fn len(&self) -> usize {
        self.count
    }

    /// Adds the candidates at these positions of the columns (before the
    /// padding).
    pub(crate) fn add(&mut self, run: Range<usize>) {
        if !run.is_empty() {
            self.count += run.len();
            self.runs.push(run);
        }
    }

    /// The squared distances from `query` to the candidates that are
    /// `<= threshold`, in candidate order, at the front of `near`; returns
    /// how many (see [`Wide::within`]).
    #[inline(always)]
    pub(crate) fn within(&self, query: [f32; 3], threshold: f32, near: &mut Vec<f32>) -> usize {
        self.wide
            .within(self.columns, &self.runs, self.count, query, threshold, near)
    }

    /// The loops these candidates are measured with.
    pub(crate) fn wide(&self) -> Wide {
        self.wide
    }
}
