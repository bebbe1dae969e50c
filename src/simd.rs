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

#[cfg(test)]
mod tests {
    use super::*;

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
