//! Every point's mean neighbour distance, written by the parallel search
//! tasks as each finishes: each point's slot is written by exactly one task,
//! so relaxed atomic stores (plain stores on x86-64) need no ordering, and
//! no serial pass has to scatter the answers into place afterwards.

use std::sync::atomic::{AtomicU64, Ordering};

/// One f64 slot per point, NaN until its mean is found.
pub(crate) struct MeanSlots {
    bits: Vec<AtomicU64>,
}

impl MeanSlots {
    /// `len` slots, all NaN.
    pub(crate) fn new(len: usize) -> Self {
        MeanSlots {
            bits: (0..len).map(|_| AtomicU64::new(f64::NAN.to_bits())).collect(),
        }
    }

    /// Records the mean of the point of slot `slot`.
    #[inline(always)]
    pub(crate) fn set(&self, slot: u32, mean: f64) {
        self.bits[slot as usize].store(mean.to_bits(), Ordering::Relaxed);
    }

    /// The means, in slot order (in the slots' own allocation).
    pub(crate) fn into_means(self) -> Vec<f64> {
        self.bits
            .into_iter()
            .map(|bits| f64::from_bits(bits.into_inner()))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unset_slots_stay_nan_and_set_ones_keep_their_bits() {
        let slots = MeanSlots::new(3);
        slots.set(2, -0.0);
        slots.set(0, 1.5);
        let means = slots.into_means();
        assert_eq!(means[0], 1.5);
        assert!(means[1].is_nan());
        assert_eq!(means[2].to_bits(), (-0.0f64).to_bits());
    }
}
