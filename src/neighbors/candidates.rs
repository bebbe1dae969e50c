//! The candidates of a grid block: the points of its runs of the grid's
//! coordinate columns, copied into three contiguous columns of their own
//! (padded past their end with [`LANES`] infinities, never within a
//! threshold) once per block, so that every query of the block measures one
//! run with one trip count rather than a run per row; and the squared
//! distances from a query to those of them within a threshold
//! ([`Wide::within`]).

use std::ops::Range;

use crate::neighbors::wide::{LANES, Wide};

/// A block's candidates, packed into three padded columns.
pub(crate) struct Candidates<'a> {
    grid_columns: [&'a [f32]; 3],
    columns: [Vec<f32>; 3],
    count: usize,
    wide: Wide,
}

impl<'a> Candidates<'a> {
    /// No candidates yet, to be taken from the grid's `columns`, measured
    /// with AVX-512 where this CPU has it.
    pub(crate) fn new(grid_columns: [&'a [f32]; 3]) -> Self {
        Candidates {
            grid_columns,
            columns: Default::default(),
            count: 0,
            wide: Wide::new(true),
        }
    }

    /// Forgets the candidates.
    pub(crate) fn clear(&mut self) {
        for column in &mut self.columns {
            column.clear();
        }
        self.count = 0;
    }

    /// How many candidates there are.
    pub(crate) fn len(&self) -> usize {
        self.count
    }

    /// Adds the points at these positions of the grid's columns (before
    /// [`Candidates::seal`]).
    pub(crate) fn add(&mut self, run: Range<usize>) {
        self.count += run.len();
        for (column, grid_column) in self.columns.iter_mut().zip(self.grid_columns) {
            column.extend_from_slice(&grid_column[run.clone()]);
        }
    }

    /// Pads the columns once every run is added.
    pub(crate) fn seal(&mut self) {
        for column in &mut self.columns {
            column.extend_from_slice(&[f32::INFINITY; LANES]);
        }
    }

    /// The squared distances from `query` to the candidates that are
    /// `<= threshold`, in candidate order, at the front of `near`; returns
    /// how many (see [`Wide::within`]).
    #[inline(always)]
    pub(crate) fn within(&self, query: [f32; 3], threshold: f32, near: &mut Vec<f32>) -> usize {
        let columns = self.columns.each_ref().map(Vec::as_slice);
        self.wide.within(columns, self.count, query, threshold, near)
    }

    /// The loops these candidates are measured with.
    pub(crate) fn wide(&self) -> Wide {
        self.wide
    }
}
