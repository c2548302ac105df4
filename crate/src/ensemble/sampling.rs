//! Draws for the Monte Carlo: a counter-based generator, so that the draw of dispersion `d` in
//! run `i` depends only on (seed, i, d), never on which thread, worker or shard runs it or in
//! what order (docs/model.md section 12).

use crate::numerics::math;

/// SplitMix64's finaliser (Steele, Lea and Flood 2014): a bijection of 64-bit words whose
/// outputs pass BigCrush when fed a counter.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The stream of uniform numbers for one (seed, run, dispersion), each in (0, 1).
pub struct Stream {
    key: u64,
    counter: u64,
}

impl Stream {
    pub fn new(seed: u64, run: usize, dispersion: usize) -> Stream {
        let key =
            mix(mix(mix(seed) ^ run as u64)
                ^ (dispersion as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15));
        Stream { key, counter: 0 }
    }

    /// A uniform number in (0, 1): 53 random bits, never exactly 0 or 1.
    pub fn uniform(&mut self) -> f64 {
        self.counter += 1;
        let bits = mix(self
            .key
            .wrapping_add(self.counter.wrapping_mul(0x9e37_79b9_7f4a_7c15)))
            >> 11;
        (bits as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard normal number (Box-Muller; the second value of the pair is not kept, so that
    /// each draw uses a fixed count of uniforms).
    pub fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * math::ln(u1)).sqrt() * math::cos(2.0 * std::f64::consts::PI * u2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_depend_on_seed_run_and_dispersion_only() {
        let draw = |seed, run, d| Stream::new(seed, run, d).uniform();
        assert_eq!(draw(1, 5, 0), draw(1, 5, 0));
        assert_ne!(draw(1, 5, 0), draw(1, 6, 0));
        assert_ne!(draw(1, 5, 0), draw(1, 5, 1));
        assert_ne!(draw(1, 5, 0), draw(2, 5, 0));
    }

    #[test]
    fn the_normal_stream_has_the_moments_of_a_standard_normal() {
        // 200 000 draws: the mean's standard error is 0.0022, the variance's 0.0032; five of
        // each bound a wrong generator, not the sampling noise.
        let mut s = Stream::new(42, 0, 0);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| s.normal()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        let within_1sd = xs.iter().filter(|x| x.abs() < 1.0).count() as f64 / n as f64;
        assert!(mean.abs() < 0.011, "{mean}");
        assert!((var - 1.0).abs() < 0.016, "{var}");
        // P(|X| < 1) = 0.682689; its standard error is 0.00104.
        assert!((within_1sd - 0.682_689).abs() < 0.0052, "{within_1sd}");
    }
}
