//! Crate-private machinery shared by the skills: parallel work units,
//! run-time SIMD dispatch, filling large outputs in place (the crate's one
//! `unsafe` file), sharding, bounding boxes and finiteness tests. It knows
//! no skill and no cloud: everything else may build on it.
//!
//! # The determinism contract
//! Every skill gives the same bytes for the same inputs and seed whatever the
//! thread count, with the `rayon` feature on or off, and on every instruction
//! set. What makes it so:
//! - Work is split into units of fixed length ([`parallel::CHUNK_LEN`], or a
//!   length a kernel fixes for its cache), never by the number of threads.
//! - Results of units are joined in unit order; floating-point sums are
//!   taken per unit, then across units in order (or exactly, in fixed point).
//! - Vectorised kernels are plain scalar Rust: Rust never fuses a multiply
//!   and an add on its own, so AVX-512, AVX2 and the baseline round alike.
//! - Seeded randomness draws unit *k* (or hypothesis *k*) from ChaCha8
//!   stream *k* of the seed.
//!
//! # Glossary
//! Each word means one thing throughout the crate:
//! - **chunk**: a run of [`parallel::CHUNK_LEN`] consecutive items, the
//!   default work unit of a parallel pass and of the noise streams.
//! - **unit**: a work unit of another fixed length, chosen for a cache (the
//!   shards' scatter uses [`shards::UNIT_LEN`]); chunks are units too.
//! - **block**: a few items (16) processed together in one vectorised step;
//!   in the neighbour search, the cells around a query's cell.
//! - **piece**: one unit's part of an output assembled from parts of known
//!   length ([`fill::fill_pieces`]).
//! - **shard**: one of the groups items are scattered into by a key, each
//!   worked on alone ([`shards`]).
//! - **run**: a contiguous range of records or cells that one unit holds
//!   for one shard, or one row of a block's cells.
//! - **part**: a coarser split of a list into a few ranges for parallel
//!   work whose result does not depend on the split.

pub(crate) mod bounds;
pub(crate) mod fill;
pub(crate) mod finite;
pub(crate) mod parallel;
pub(crate) mod shards;
pub(crate) mod simd;
