//! Chunked iteration that runs on rayon when the `rayon` feature is on and
//! serially otherwise. Chunk boundaries are fixed by [`CHUNK_LEN`], never by
//! the thread count, so every kernel gives the same bytes either way.

/// Points per work unit. Also the unit of the seeded noise streams.
pub(crate) const CHUNK_LEN: usize = 1 << 14;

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
    #[cfg(feature = "rayon")]
    {
        items
            .par_chunks_mut(CHUNK_LEN)
            .enumerate()
            .map(|(index, chunk)| f(index, chunk))
            .collect()
    }
    #[cfg(not(feature = "rayon"))]
    {
        items
            .chunks_mut(CHUNK_LEN)
            .enumerate()
            .map(|(index, chunk)| f(index, chunk))
            .collect()
    }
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

/// `indices.map(f)` collected into a vector, in order.
pub(crate) fn map_collect<T, R, F>(items: &[T], f: F) -> Vec<R>
where
    T: Sync,
    R: Send,
    F: Fn(&T) -> R + Sync + Send,
{
    #[cfg(feature = "rayon")]
    {
        items.par_iter().map(f).collect()
    }
    #[cfg(not(feature = "rayon"))]
    {
        items.iter().map(f).collect()
    }
}

/// Splits `out` into consecutive parts of the given lengths.
pub(crate) fn split_by_lengths<'a, T>(mut out: &'a mut [T], lengths: &[usize]) -> Vec<&'a mut [T]> {
    let mut parts = Vec::with_capacity(lengths.len());
    for &length in lengths {
        let (head, tail) = out.split_at_mut(length);
        parts.push(head);
        out = tail;
    }
    parts
}
