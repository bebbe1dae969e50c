//! The batch queries of [`NeighborIndex`]: every point's neighbours at
//! once, as lists or handed one point at a time to a closure. The queries
//! run over runs of grid positions in parallel (neighbouring queries share
//! their cells in cache) and their answers go back in input order, so the
//! same bytes come out for any thread count.

use std::ops::Range;

use crate::error::{Error, Result};
use crate::kernel::parallel;
use crate::neighbors::grid::NeighborGrid;
use crate::neighbors::index::{MAX_BLOCK_RADIUS, NeighborIndex, radius_span};
use crate::neighbors::lists::{Neighbor, NeighborLists, QuerySelf, TaskLists};
use crate::neighbors::ranking::{Layer, Scratch};

/// Grid positions per parallel task of a batch query.
const QUERIES_PER_TASK: usize = 4096;

/// Which neighbours of each point a batch query gathers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Neighborhood {
    /// The `k` nearest.
    Nearest(usize),
    /// Every point within `radius` (inclusive), only the nearest
    /// `max_neighbors` of them when given (the hybrid search).
    Within {
        radius: f64,
        max_neighbors: Option<usize>,
    },
}

/// A [`Neighborhood`] checked and ready to search: a radius of many cells
/// is searched on a coarser grid of whole cells, whose blocks span a few
/// cells again.
enum Search<'g> {
    Nearest(usize),
    Within {
        layer: Layer<'g>,
        radius: f64,
        max_neighbors: Option<usize>,
    },
}

impl<'a> NeighborIndex<'a> {
    /// The `k` nearest neighbours of every point of the cloud, in input
    /// order, each list nearest first (ties by index); `query_self` says
    /// whether a point counts as its own neighbour.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `k` when it is 0 or more than the
    /// points available (one fewer with [`QuerySelf::Excluded`]).
    ///
    /// ```
    /// use vitreous::{NeighborIndex, QuerySelf};
    ///
    /// let scene = vitreous::synthetic::tabletop_cans(5_000, 1);
    /// let lists = NeighborIndex::new(&scene)?.k_nearest_of_each(8, QuerySelf::Excluded)?;
    /// assert!(lists.of(10).iter().all(|n| n.index != 10));
    /// assert!(lists.of(10).windows(2).all(|w| w[0].squared_distance <= w[1].squared_distance));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn k_nearest_of_each(&self, k: usize, query_self: QuerySelf) -> Result<NeighborLists> {
        self.lists_of_each(Neighborhood::Nearest(k), query_self)
    }

    /// Every point within `radius` (inclusive) of every point of the cloud,
    /// in input order, each list nearest first (ties by index); with
    /// `max_neighbors`, only the nearest that many of them (the hybrid
    /// search). `query_self` says whether a point counts as its own
    /// neighbour.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `radius` unless it is finite and
    /// `> 0`, or `max_neighbors` when it is `Some(0)`.
    ///
    /// ```
    /// use vitreous::{NeighborIndex, QuerySelf};
    ///
    /// let scene = vitreous::synthetic::tabletop_cans(5_000, 1);
    /// let index = NeighborIndex::new(&scene)?;
    /// let all = index.within_radius_of_each(10.0, None, QuerySelf::Included)?;
    /// let hybrid = index.within_radius_of_each(10.0, Some(5), QuerySelf::Included)?;
    /// assert_eq!(hybrid.of(7), &all.of(7)[..all.of(7).len().min(5)]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn within_radius_of_each(
        &self,
        radius: f64,
        max_neighbors: Option<usize>,
        query_self: QuerySelf,
    ) -> Result<NeighborLists> {
        self.lists_of_each(
            Neighborhood::Within {
                radius,
                max_neighbors,
            },
            query_self,
        )
    }

    /// `visit(index, neighbours)` for every point of the cloud with its
    /// `neighborhood` (nearest first, ties by index; `query_self` says
    /// whether a point counts as its own neighbour), the values in input
    /// order: what a per-point computation needs without a list per point.
    ///
    /// # Errors
    /// As [`NeighborIndex::k_nearest_of_each`] and
    /// [`NeighborIndex::within_radius_of_each`].
    pub(crate) fn map_each<R, F>(
        &self,
        neighborhood: Neighborhood,
        query_self: QuerySelf,
        visit: F,
    ) -> Result<Vec<R>>
    where
        R: Copy + Default + Send,
        F: Fn(usize, &[Neighbor]) -> R + Sync + Send,
    {
        self.map_each_where(neighborhood, query_self, |_| true, visit)
    }

    /// [`NeighborIndex::map_each`] for the points `wanted` holds, in input
    /// order with `R::default()` for the others, whose search is skipped.
    ///
    /// # Errors
    /// As [`NeighborIndex::map_each`].
    pub(crate) fn map_each_where<R, W, F>(
        &self,
        neighborhood: Neighborhood,
        query_self: QuerySelf,
        wanted: W,
        visit: F,
    ) -> Result<Vec<R>>
    where
        R: Copy + Default + Send,
        W: Fn(usize) -> bool + Sync + Send,
        F: Fn(usize, &[Neighbor]) -> R + Sync + Send,
    {
        let ids = self.grid.ids();
        let answers = self.in_grid_order(neighborhood, query_self, |task, search| {
            let mut values = Vec::with_capacity(task.len());
            let wanted_here = |position: usize| wanted(ids[position] as usize);
            self.visit_task(task, search, query_self, wanted_here, |position, found| {
                values.push(found.map_or_else(R::default, |found| visit(ids[position] as usize, found)));
            });
            values
        })?;
        let mut values = vec![R::default(); self.len()];
        for (position, value) in answers.into_iter().flatten().enumerate() {
            values[ids[position] as usize] = value;
        }
        Ok(values)
    }

    /// The lists of [`NeighborIndex::k_nearest_of_each`] and
    /// [`NeighborIndex::within_radius_of_each`].
    fn lists_of_each(&self, neighborhood: Neighborhood, query_self: QuerySelf) -> Result<NeighborLists> {
        let found = self.in_grid_order(neighborhood, query_self, |task, search| {
            let expected = match neighborhood {
                Neighborhood::Nearest(k) => task.len() * k,
                Neighborhood::Within { .. } => 0,
            };
            let mut lists = TaskLists::with_capacity(task.len(), expected);
            self.visit_task(
                task,
                search,
                query_self,
                |_| true,
                |_, found| {
                    lists.push(found.unwrap_or_default());
                },
            );
            lists
        })?;
        Ok(NeighborLists::from_tasks(self.grid.ids(), found))
    }

    /// Checks `neighborhood`, prepares its search and runs `answer` over
    /// consecutive runs of grid positions in parallel, answers in grid order.
    fn in_grid_order<T: Send>(
        &self,
        neighborhood: Neighborhood,
        query_self: QuerySelf,
        answer: impl Fn(Range<usize>, &Search<'_>) -> T + Sync + Send,
    ) -> Result<Vec<T>> {
        let coarse: Option<NeighborGrid>;
        let search = match neighborhood {
            Neighborhood::Nearest(k) => {
                let available = match query_self {
                    QuerySelf::Included => self.len(),
                    QuerySelf::Excluded => self.len() - 1,
                };
                self.check_k(k, available)?;
                Search::Nearest(k)
            }
            Neighborhood::Within {
                radius,
                max_neighbors,
            } => {
                crate::check::positive("radius", radius)?;
                if max_neighbors == Some(0) {
                    return Err(Error::parameter("max_neighbors", "must be > 0, got 0"));
                }
                let span = radius_span(&self.grid, radius);
                coarse = (span > MAX_BLOCK_RADIUS).then(|| self.grid.coarsened(span.div_ceil(2)));
                let layer = match &coarse {
                    Some(coarse) => Layer {
                        grid: coarse,
                        through: Some(self.grid.ids()),
                    },
                    None => Layer::fine(&self.grid),
                };
                Search::Within {
                    layer,
                    radius,
                    max_neighbors,
                }
            }
        };
        let tasks = parallel::ranges(self.len(), QUERIES_PER_TASK);
        Ok(parallel::map_parts(tasks, |_, task| answer(task, &search)))
    }

    /// `visit(position, neighbours)` for each grid position of `task`, the
    /// neighbours `None` where `wanted(position)` says no search is needed.
    fn visit_task(
        &self,
        task: Range<usize>,
        search: &Search<'_>,
        query_self: QuerySelf,
        wanted: impl Fn(usize) -> bool,
        mut visit: impl FnMut(usize, Option<&[Neighbor]>),
    ) {
        let mut scratch = Scratch::default();
        let mut found = Vec::new();
        for position in task {
            if !wanted(position) {
                visit(position, None);
                continue;
            }
            let query = self.grid_point(position);
            let skip = (query_self == QuerySelf::Excluded).then(|| self.grid.ids()[position]);
            found.clear();
            match *search {
                Search::Nearest(k) => {
                    let own_cell = self.grid.cell_of(query);
                    if !self.k_nearest_in_blocks(query, own_cell, (skip, true), k, &mut scratch, &mut found) {
                        self.k_nearest_of_isolated(query, skip, k, &mut scratch, &mut found);
                    }
                }
                Search::Within {
                    layer,
                    radius,
                    max_neighbors,
                } => {
                    let settled = max_neighbors.is_some_and(|max| {
                        self.hybrid_in_blocks(query, skip, radius, max, &mut scratch, &mut found)
                    });
                    if !settled {
                        self.within_radius_of(
                            layer,
                            query,
                            skip,
                            radius,
                            max_neighbors,
                            &mut scratch,
                            &mut found,
                        );
                    }
                }
            }
            visit(position, Some(&found));
        }
    }
}
