//! Counter-based random numbers: the n-th number of a stream is a pure function of the stream's
//! key and n, so a value never depends on what was drawn before it or on which thread draws it.
//!
//! A stream is a 64-bit key; its n-th word is SplitMix64's output at position n:
//! ```text
//! word(key, n) = mix(key + (n + 1)·γ),   γ = 0x9E3779B97F4A7C15 (2⁶⁴/φ, odd)
//! mix(z) = z ⊕ (z ≫ 31) after z ← (z ⊕ (z ≫ 30))·0xBF58476D1CE4E5B9, z ← (z ⊕ (z ≫ 27))·0x94D049BB133111EB
//! ```
//! (Steele, Lea and Flood, *Fast splittable pseudorandom number generators*, OOPSLA 2014; the
//! finaliser is Stafford's "Mix13"). Keys of sub-streams are derived by [`Key::child`], which
//! mixes the parent key with a label, so (seed, case k, purpose) each name an independent stream.
//! SplitMix64 passes BigCrush; its streams are independent in practice, not by proof.
//!
//! Conversions: [`Key::uniform`] gives U[0, 1) with 53 random bits; [`Key::normal`] a standard
//! normal by Box–Muller from the words 2n and 2n+1 (`ln`, `sqrt`, `cos` of the platform's libm:
//! bit-identical for a given build and machine type, which is what sharding a campaign needs).

const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// Stafford's Mix13 finaliser (module docs).
#[inline]
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The key of one random stream (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub struct Key(pub u64);

impl Key {
    /// The root stream of a seed.
    pub fn from_seed(seed: u64) -> Self {
        Key(mix(seed ^ 0x6A09_E667_F3BC_C908))
    }

    /// An independent sub-stream labelled `label` (a case number, a purpose).
    pub fn child(self, label: u64) -> Self {
        Key(mix(self.0 ^ mix(label.wrapping_add(GAMMA))))
    }

    /// The n-th 64-bit word.
    #[inline]
    pub fn word(self, n: u64) -> u64 {
        mix(self.0.wrapping_add(n.wrapping_add(1).wrapping_mul(GAMMA)))
    }

    /// The n-th uniform number in [0, 1) (the word's top 53 bits).
    #[inline]
    pub fn uniform(self, n: u64) -> f64 {
        (self.word(n) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// The n-th standard normal number (Box–Muller on words 2n and 2n + 1).
    #[inline]
    pub fn normal(self, n: u64) -> f64 {
        // u1 in (0, 1]: ln is finite.
        let u1 = 1.0 - self.uniform(n.wrapping_mul(2));
        let u2 = self.uniform(n.wrapping_mul(2).wrapping_add(1));
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_reference_values() {
        // SplitMix64 seeded with 1234567 (state advanced before mixing) gives these first words
        // (the reference C implementation of Vigna's splitmix64.c).
        let k = Key(1234567);
        assert_eq!(k.word(0), 6457827717110365317);
        assert_eq!(k.word(1), 3203168211198807973);
        assert_eq!(k.word(2), 9817491932198370423);
    }

    #[test]
    fn moments_of_uniform_and_normal() {
        let k = Key::from_seed(42).child(3);
        let n = 200_000u64;
        let (mut su, mut sn, mut sn2) = (0.0, 0.0, 0.0);
        for i in 0..n {
            su += k.uniform(i);
            let z = k.normal(i);
            sn += z;
            sn2 += z * z;
        }
        let nf = n as f64;
        // Standard errors: 0.29/√n ≈ 6.5e-4 for the uniform mean, 1/√n ≈ 2.2e-3 for the normal
        // mean, √2/√n ≈ 3.2e-3 for its variance; bounds at about 5 standard errors.
        assert!((su / nf - 0.5).abs() < 3.5e-3);
        assert!((sn / nf).abs() < 1.2e-2);
        assert!((sn2 / nf - 1.0).abs() < 1.6e-2);
    }

    #[test]
    fn children_differ() {
        let k = Key::from_seed(1);
        assert_ne!(k.child(0).word(0), k.child(1).word(0));
        assert_ne!(k.child(0).word(0), k.word(0));
        assert_ne!(Key::from_seed(1).word(0), Key::from_seed(2).word(0));
    }
}
