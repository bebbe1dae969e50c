//! Every point's mean neighbour distance, written by the parallel search
//! tasks as each finishes: each point's slot is written by exactly one task,
//! so relaxed atomic stores (plain stores on x86-64) need no ordering, and
//! no serial pass has to scatter the answers into place afterwards.

use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};

/// One f64 slot per point, NaN until its mean is found, and when asked for,
/// one f32 slot per point for the squared distance of the farthest of its
/// k + 1 nearest (its reach).
pub(crate) struct MeanSlots {
    bits: Vec<AtomicU64>,
    reaches: Option<Vec<AtomicU32>>,
}

impl MeanSlots {
    /// `len` slots, all NaN.
    pub(crate) fn new(len: usize) -> Self {
        MeanSlots {
            bits: (0..len).map(|_| AtomicU64::new(f64::NAN.to_bits())).collect(),
            reaches: None,
        }
    }

    /// `len` slots, all NaN, each with a reach.
    pub(crate) fn with_reaches(len: usize) -> Self {
        MeanSlots {
            reaches: Some((0..len).map(|_| AtomicU32::new(f32::NAN.to_bits())).collect()),
            ..MeanSlots::new(len)
        }
    }

    /// Records the mean of the point of slot `slot`, and its reach when the
    /// slots keep reaches.
    #[inline(always)]
    pub(crate) fn set(&self, slot: u32, mean: f64, reach: f32) {
        self.bits[slot as usize].store(mean.to_bits(), Ordering::Relaxed);
        if let Some(reaches) = &self.reaches {
            reaches[slot as usize].store(reach.to_bits(), Ordering::Relaxed);
        }
    }

    /// The means, in slot order (in the slots' own allocation).
    pub(crate) fn into_means(self) -> Vec<f64> {
        self.into_means_and_reaches().0
    }

    /// The means and, when kept, the reaches, in slot order.
    pub(crate) fn into_means_and_reaches(self) -> (Vec<f64>, Option<Vec<f32>>) {
        let means = self
            .bits
            .into_iter()
            .map(|bits| f64::from_bits(bits.into_inner()))
            .collect();
        let reaches = self.reaches.map(|reaches| {
            reaches
                .into_iter()
                .map(|bits| f32::from_bits(bits.into_inner()))
                .collect()
        });
        (means, reaches)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unset_slots_stay_nan_and_set_ones_keep_their_bits() {
        let slots = MeanSlots::with_reaches(3);
        slots.set(2, -0.0, 4.0);
        slots.set(0, 1.5, 0.25);
        let (means, reaches) = slots.into_means_and_reaches();
        assert_eq!(means[0], 1.5);
        assert!(means[1].is_nan());
        assert_eq!(means[2].to_bits(), (-0.0f64).to_bits());
        let reaches = reaches.expect("kept");
        assert_eq!(reaches[0], 0.25);
        assert!(reaches[1].is_nan());
        assert_eq!(reaches[2], 4.0);
        assert_eq!(MeanSlots::new(1).into_means_and_reaches().1, None);
    }
}
