//! What neighbour queries return: [`Neighbor`]s, the [`NeighborLists`] of
//! every point of a cloud, and whether a query point counts as its own
//! neighbour ([`QuerySelf`]).

/// Whether a point of the cloud that is itself the query counts among its
/// own neighbours. Only the query's own index is concerned: its exact
/// duplicates are other points, and count at distance 0 either way.
///
/// ```
/// use vitreous::{NeighborIndex, PointCloud, QuerySelf};
///
/// let cloud = PointCloud::from(vec![[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [3.0, 0.0, 0.0]]);
/// let index = NeighborIndex::new(&cloud)?;
/// let with = index.k_nearest_of_each(1, QuerySelf::Included)?;
/// let without = index.k_nearest_of_each(1, QuerySelf::Excluded)?;
/// assert_eq!(with.of(2)[0].index, 2);
/// assert_eq!(without.of(2)[0].index, 1);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QuerySelf {
    /// The query point is its own nearest neighbour, at distance 0 (as
    /// Open3D's and scipy's searches count it).
    Included,
    /// The query point is left out of its own neighbours (as PCL's
    /// statistical outlier removal and the SDK's neighbour counts).
    Excluded,
}

/// One neighbour of a query: its index in the cloud and its squared
/// distance to the query.
///
/// Distances are measured in f32 between coordinates centred on the cloud's
/// f64 centroid, as `(dx² + dy²) + dz²`; neighbours are ordered by that
/// value, nearest first, and equal distances by index, so every answer is
/// the same whatever the thread count or the path that found it.
///
/// ```
/// let neighbor = vitreous::Neighbor { index: 3, squared_distance: 0.25 };
/// assert_eq!(neighbor.squared_distance.sqrt(), 0.5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Neighbor {
    /// The neighbour's index in the cloud.
    pub index: u32,
    /// Its squared distance to the query.
    pub squared_distance: f32,
}

/// The neighbours of every point of a cloud, point by point in input order.
///
/// The lists stay where the parallel search wrote them, a block of
/// neighbouring points per task, with where each point's list is: putting
/// them in input order would copy every neighbour once more (a hundred and
/// sixty megabytes for the 20 nearest of a million points) to no gain for
/// [`NeighborLists::of`] or [`NeighborLists::iter`].
///
/// ```
/// use vitreous::{NeighborIndex, PointCloud, QuerySelf};
///
/// let cloud = PointCloud::from(vec![[0.0f32, 0.0, 0.0], [0.5, 0.0, 0.0], [9.0, 0.0, 0.0]]);
/// let lists = NeighborIndex::new(&cloud)?.within_radius_of_each(1.0, None, QuerySelf::Excluded)?;
/// assert_eq!(lists.len(), 3);
/// assert_eq!(lists.of(0).len(), 1);
/// assert!(lists.of(2).is_empty());
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Clone)]
pub struct NeighborLists {
    /// Where each point's list is: its task and its place among the task's.
    places: Vec<(u32, u32)>,
    tasks: Vec<TaskLists>,
}

impl NeighborLists {
    /// How many points have a list.
    ///
    /// ```
    /// use vitreous::{NeighborIndex, PointCloud, QuerySelf};
    /// let cloud = PointCloud::from(vec![[0.0f32; 3], [1.0, 0.0, 0.0]]);
    /// assert_eq!(NeighborIndex::new(&cloud)?.k_nearest_of_each(1, QuerySelf::Excluded)?.len(), 2);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn len(&self) -> usize {
        self.places.len()
    }

    /// Whether there are no lists (the cloud was empty).
    ///
    /// ```
    /// use vitreous::{NeighborIndex, PointCloud, QuerySelf};
    /// let cloud = PointCloud::from(vec![[0.0f32; 3]]);
    /// assert!(!NeighborIndex::new(&cloud)?.k_nearest_of_each(1, QuerySelf::Included)?.is_empty());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The neighbours of point `index`, nearest first.
    ///
    /// # Panics
    /// When `index >= self.len()`, as slice indexing does.
    ///
    /// ```
    /// use vitreous::{NeighborIndex, PointCloud, QuerySelf};
    /// let cloud = PointCloud::from(vec![[0.0f32; 3], [2.0, 0.0, 0.0]]);
    /// let lists = NeighborIndex::new(&cloud)?.k_nearest_of_each(1, QuerySelf::Excluded)?;
    /// assert_eq!(lists.of(1)[0].squared_distance, 4.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn of(&self, index: usize) -> &[Neighbor] {
        let (task, at) = self.places[index];
        self.tasks[task as usize].list(at as usize)
    }

    /// Every point's list, in input order.
    ///
    /// ```
    /// use vitreous::{NeighborIndex, PointCloud, QuerySelf};
    /// let cloud = PointCloud::from(vec![[0.0f32; 3], [2.0, 0.0, 0.0], [2.0, 1.0, 0.0]]);
    /// let lists = NeighborIndex::new(&cloud)?.k_nearest_of_each(2, QuerySelf::Excluded)?;
    /// assert_eq!(lists.iter().map(<[_]>::len).sum::<usize>(), 6);
    /// assert_eq!(lists.iter().nth(1), Some(lists.of(1)));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn iter(&self) -> impl ExactSizeIterator<Item = &[Neighbor]> + '_ {
        (0..self.len()).map(|index| self.of(index))
    }
}

/// Lists are equal when every point's is, wherever the search kept them.
impl PartialEq for NeighborLists {
    fn eq(&self, other: &Self) -> bool {
        self.len() == other.len() && self.iter().eq(other.iter())
    }
}

/// The lists in input order, as a list of lists.
impl std::fmt::Debug for NeighborLists {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter.debug_list().entries(self.iter()).finish()
    }
}

impl NeighborLists {
    /// The lists the tasks `found`, each task's in grid order (the grid's
    /// points have input indices `ids`), kept where they are, with where
    /// each input index's list is.
    pub(crate) fn from_tasks(ids: &[u32], found: Vec<TaskLists>) -> NeighborLists {
        let mut places = vec![(0u32, 0u32); ids.len()];
        let mut position = 0;
        for (task, lists) in found.iter().enumerate() {
            for at in 0..lists.len() {
                places[ids[position] as usize] = (task as u32, at as u32);
                position += 1;
            }
        }
        NeighborLists { places, tasks: found }
    }
}

/// The lists one task found, in its grid order.
#[derive(Clone)]
pub(crate) struct TaskLists {
    ends: Vec<usize>,
    neighbors: Vec<Neighbor>,
    /// How many lists the task will push.
    expected_lists: usize,
}

impl TaskLists {
    /// No lists yet, with room for `lists` of them holding `neighbors` in
    /// all: a k-nearest task knows how many it will find, and growing the
    /// buffer by doubling copied it again and again.
    pub(crate) fn with_capacity(lists: usize, neighbors: usize) -> Self {
        TaskLists {
            ends: Vec::with_capacity(lists),
            neighbors: Vec::with_capacity(neighbors),
            expected_lists: lists,
        }
    }

    /// Adds the next query's list. When the buffer is full, it grows to
    /// what the lists so far foretell for all of them (a radius search
    /// does not know how many it will find), so that it is copied once or
    /// twice rather than at every doubling.
    pub(crate) fn push(&mut self, list: &[Neighbor]) {
        let needed = self.neighbors.len() + list.len();
        if needed > self.neighbors.capacity() {
            let pushed = self.ends.len() + 1;
            let foretold = needed * self.expected_lists.max(pushed) / pushed;
            self.neighbors
                .reserve(foretold + foretold / 8 - self.neighbors.len());
        }
        self.neighbors.extend_from_slice(list);
        self.ends.push(self.neighbors.len());
    }

    /// How many lists there are.
    fn len(&self) -> usize {
        self.ends.len()
    }

    /// The list of the `at`-th query.
    fn list(&self, at: usize) -> &[Neighbor] {
        let start = if at == 0 { 0 } else { self.ends[at - 1] };
        &self.neighbors[start..self.ends[at]]
    }
}
