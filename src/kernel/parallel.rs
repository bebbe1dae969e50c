//! Chunked iteration that runs on rayon when the `rayon` feature is on and
//! serially otherwise. Chunk boundaries are fixed by [`CHUNK_LEN`], never by
//! the thread count, so every kernel gives the same bytes either way.

/// Points per work unit. Also the unit of the seeded noise streams.
pub(crate) const CHUNK_LEN: usize = 1 << 16;

#[cfg(feature = "rayon")]
use rayon::prelude::*;

/// `f(chunk_index, chunk)` over consecutive chunks of `items`, results in chunk order.
pub(crate) fn map_chunks<T, R, F>(items: &[T], f: F) -> Vec<R>
where
    T: Sync,
    R: Send,
    F: Fn(usize, &[T]) -> R + Sync + Send,
{
    #[cfg(feature = "rayon")]
    {
        items
            .par_chunks(CHUNK_LEN)
            .enumerate()
            .map(|(index, chunk)| f(index, chunk))
            .collect()
    }
    #[cfg(not(feature = "rayon"))]
    {
        items
            .chunks(CHUNK_LEN)
            .enumerate()
            .map(|(index, chunk)| f(index, chunk))
            .collect()
    }
}

/// `f(chunk_index, chunk)` over consecutive mutable chunks of `items`, results in chunk order.
pub(crate) fn map_chunks_mut<T, R, F>(items: &mut [T], f: F) -> Vec<R>
where
    T: Send,
    R: Send,
    F: Fn(usize, &mut [T]) -> R + Sync + Send,
{
    map_units_mut(items, CHUNK_LEN, f)
}

/// `f(unit_index, unit)` over consecutive mutable units of `unit_len` (> 0)
/// items, the last one shorter, results in unit order: [`map_chunks_mut`]
/// for work whose units are sized for a cache rather than for the pool.
pub(crate) fn map_units_mut<T, R, F>(items: &mut [T], unit_len: usize, f: F) -> Vec<R>
where
    T: Send,
    R: Send,
    F: Fn(usize, &mut [T]) -> R + Sync + Send,
{
    #[cfg(feature = "rayon")]
    {
        items
            .par_chunks_mut(unit_len)
            .enumerate()
            .map(|(index, unit)| f(index, unit))
            .collect()
    }
    #[cfg(not(feature = "rayon"))]
    {
        items
            .chunks_mut(unit_len)
            .enumerate()
            .map(|(index, unit)| f(index, unit))
            .collect()
    }
}

/// `0..len` in consecutive ranges of `step` (> 0) items, the last one
/// shorter: parts of work over positions that are not a slice of their own.
pub(crate) fn ranges(len: usize, step: usize) -> Vec<std::ops::Range<usize>> {
    (0..len)
        .step_by(step)
        .map(|start| start..(start + step).min(len))
        .collect()
}

/// `f(part_index, part)` for each of `parts` (disjoint pieces of work, such as
/// output slices), results in part order.
pub(crate) fn map_parts<P, R, F>(parts: Vec<P>, f: F) -> Vec<R>
where
    P: Send,
    R: Send,
    F: Fn(usize, P) -> R + Sync + Send,
{
    #[cfg(feature = "rayon")]
    {
        parts
            .into_par_iter()
            .enumerate()
            .map(|(index, part)| f(index, part))
            .collect()
    }
    #[cfg(not(feature = "rayon"))]
    {
        parts
            .into_iter()
            .enumerate()
            .map(|(index, part)| f(index, part))
            .collect()
    }
}

/// `items.map(f)` collected into a vector, in order, for items that are
/// each a sizeable piece of work (a slab of a grid, a candidate box):
/// every item may run on its own thread, where [`map_collect`] keeps
/// thousands of cheap items together.
pub(crate) fn map_each<T, R, F>(items: &[T], f: F) -> Vec<R>
where
    T: Sync,
    R: Send,
    F: Fn(&T) -> R + Sync + Send,
{
    #[cfg(feature = "rayon")]
    {
        let mut out = Vec::new();
        items.par_iter().map(f).collect_into_vec(&mut out);
        out
    }
    #[cfg(not(feature = "rayon"))]
    {
        items.iter().map(f).collect()
    }
}

/// `items.map(f)` collected into a vector, in order, written in place.
pub(crate) fn map_collect<T, R, F>(items: &[T], f: F) -> Vec<R>
where
    T: Sync,
    R: Send,
    F: Fn(&T) -> R + Sync + Send,
{
    map_collect_enumerated(items, |_, item| f(item))
}

/// `items.enumerate().map(f)` collected into a vector, in order.
pub(crate) fn map_collect_enumerated<T, R, F>(items: &[T], f: F) -> Vec<R>
where
    T: Sync,
    R: Send,
    F: Fn(usize, &T) -> R + Sync + Send,
{
    #[cfg(feature = "rayon")]
    {
        let mut out = Vec::new();
        items
            .par_iter()
            .enumerate()
            .with_min_len(CHUNK_LEN / 4)
            .map(|(index, item)| f(index, item))
            .collect_into_vec(&mut out);
        out
    }
    #[cfg(not(feature = "rayon"))]
    {
        items
            .iter()
            .enumerate()
            .map(|(index, item)| f(index, item))
            .collect()
    }
}

/// Sorts `items` by `key`, a merge sort that takes runs already in order
/// as they are: for items nearly in order, as registration's queries are
/// after the pass before. Stable.
pub(crate) fn sort_by_key<T, K, F>(items: &mut [T], key: F)
where
    T: Send,
    K: Ord,
    F: Fn(&T) -> K + Sync,
{
    #[cfg(feature = "rayon")]
    items.par_sort_by_key(key);
    #[cfg(not(feature = "rayon"))]
    items.sort_by_key(key);
}

/// Sorts `items` by `key`, which no two items share (so the result is unique).
pub(crate) fn sort_unstable_by_key<T, K, F>(items: &mut [T], key: F)
where
    T: Send,
    K: Ord,
    F: Fn(&T) -> K + Sync,
{
    #[cfg(feature = "rayon")]
    items.par_sort_unstable_by_key(key);
    #[cfg(not(feature = "rayon"))]
    items.sort_unstable_by_key(key);
}
