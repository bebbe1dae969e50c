//! Run-time choice of vector instructions for the hot loops.
//!
//! A [`Kernel`] is plain scalar Rust written so that it vectorises (fixed-size
//! blocks, no early exits). [`dispatch`] runs it inside a function compiled for
//! the widest instruction set this CPU has (AVX-512 or AVX2 + FMA on x86-64,
//! NEON on aarch64, the baseline elsewhere), chosen once per call by `pulp`.
//! Rust never fuses a multiply and an add on its own, so every version rounds
//! exactly as the scalar code says: the bytes do not depend on the CPU.

/// Work to run with the best vector instructions available. Implementations
/// mark [`Kernel::run`] `#[inline(always)]` so that its loops are compiled
/// inside the dispatched function.
pub(crate) trait Kernel {
    /// What the work returns.
    type Output;

    /// Does the work.
    fn run(self) -> Self::Output;
}

/// Adapts a [`Kernel`] to `pulp`'s dispatcher.
struct Dispatched<K>(K);

impl<K: Kernel> pulp::WithSimd for Dispatched<K> {
    type Output = K::Output;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> K::Output {
        self.0.run()
    }
}

/// Runs `kernel` compiled for the widest vector instructions this CPU has.
pub(crate) fn dispatch<K: Kernel>(kernel: K) -> K::Output {
    pulp::Arch::new().dispatch(Dispatched(kernel))
}

/// `value.floor() as u32` for `0 <= value < 2^32`, in operations that
/// vectorise (Rust's saturating `as` compiles to a scalar conversion per
/// lane): adding 2^52 to a whole number below 2^52 is exact and leaves it in
/// the low bits of the mantissa.
#[inline(always)]
pub(crate) fn floor_to_u32(value: f64) -> u32 {
    const TWO_POW_52: f64 = 4_503_599_627_370_496.0;
    (value.floor() + TWO_POW_52).to_bits() as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_to_u32_is_the_floor_over_the_whole_range() {
        for value in [
            0.0,
            0.25,
            0.999_999_999,
            1.0,
            7.5,
            65_535.9,
            2_147_483_648.0,
            4_294_967_295.999,
        ] {
            assert_eq!(floor_to_u32(value), value.floor() as u32, "{value}");
        }
    }

    struct Sum<'a>(&'a [f64]);

    impl Kernel for Sum<'_> {
        type Output = f64;

        #[inline(always)]
        fn run(self) -> f64 {
            self.0.iter().sum()
        }
    }

    #[test]
    fn dispatched_kernel_rounds_as_the_scalar_code() {
        let values: Vec<f64> = (0..1000).map(|i| 1.0 / f64::from(i + 1)).collect();
        let serial: f64 = values.iter().sum();
        assert_eq!(dispatch(Sum(&values)).to_bits(), serial.to_bits());
    }
}
